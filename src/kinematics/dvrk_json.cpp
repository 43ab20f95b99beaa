#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/so3.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/dvrk_json.hpp>

namespace sarpd::kinematics {

namespace {

using nlohmann::json;
constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kMmToM = 1e-3;

// Every read goes through this, so each problem names the file and the field.
class Reader {
 public:
  explicit Reader(const std::filesystem::path& file) : file_(file.string()) {
    std::ifstream in(file);
    if (!in) fail("", "cannot open file");
    std::stringstream text;
    text << in.rdbuf();
    try {
      root_ = json::parse(text.str(), nullptr, /*allow_exceptions=*/true,
                          /*ignore_comments=*/true);
    } catch (const json::exception& e) {
      fail("", fmt::format("malformed JSON: {}", e.what()));
    }
    if (!root_.is_object()) fail("", "expected a JSON object at the top level");
  }

  [[noreturn]] void fail(std::string_view field, std::string_view problem) const {
    throw Error::inFile(file_, field, problem);
  }

  [[nodiscard]] const json& root() const { return root_; }
  [[nodiscard]] const std::string& file() const { return file_; }

  static std::string join(std::string_view path, std::string_view key) {
    return path.empty() ? std::string(key) : fmt::format("{}.{}", path, key);
  }

  [[nodiscard]] const json* find(const json& obj, std::string_view key) const {
    const auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }

  [[nodiscard]] const json& require(const json& obj, std::string_view key,
                                    std::string_view path) const {
    const json* j = find(obj, key);
    if (j == nullptr) fail(join(path, key), "missing");
    return *j;
  }

  [[nodiscard]] const json& requireObject(const json& obj, std::string_view key,
                                          std::string_view path) const {
    const json& j = require(obj, key, path);
    if (!j.is_object())
      fail(join(path, key), fmt::format("expected an object, got {}", j.type_name()));
    return j;
  }

  double asNumber(const json& j, std::string_view field) const {
    if (!j.is_number()) fail(field, fmt::format("expected a number, got {}", describe(j)));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(field, fmt::format("expected a finite number, got {}", v));
    return v;
  }

  double number(const json& obj, std::string_view key, std::string_view path) const {
    return asNumber(require(obj, key, path), join(path, key));
  }

  std::string string(const json& obj, std::string_view key, std::string_view path) const {
    const json& j = require(obj, key, path);
    if (!j.is_string())
      fail(join(path, key), fmt::format("expected a string, got {}", describe(j)));
    return j.get<std::string>();
  }

  /// A 4x4 homogeneous transform given as 4 rows of 4 numbers.
  Pose transform(const json& j, std::string_view field) const {
    const auto size_problem = [&](const std::string& got) {
      fail(field, fmt::format("expected a 4x4 matrix (4 rows of 4 numbers), got {}", got));
    };
    if (!j.is_array()) size_problem(describe(j));
    if (j.size() != 4) size_problem(fmt::format("{} rows", j.size()));
    Eigen::Matrix4d M;
    for (std::size_t r = 0; r < 4; ++r) {
      const json& row = j[r];
      if (!row.is_array()) size_problem(fmt::format("row {} is {}", r, describe(row)));
      if (row.size() != 4) size_problem(fmt::format("{} numbers in row {}", row.size(), r));
      for (std::size_t c = 0; c < 4; ++c) {
        M(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
            asNumber(row[c], fmt::format("{}[{}][{}]", field, r, c));
      }
    }
    if (!M.row(3).isApprox(Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0), 1e-9)) {
      fail(field, "the last row must be [0, 0, 0, 1]");
    }
    // dVRK files round rotations to 4 digits (0.7071): accept those, then project onto SO(3).
    const Mat3 R = M.topLeftCorner<3, 3>();
    if (!geometry::isRotation(R, 1e-3)) {
      fail(field, "the upper-left 3x3 block is not a rotation (R^T R = I, det R = 1)");
    }
    Pose T = Pose::Identity();
    T.linear() = geometry::isRotation(R, 1e-12) ? R : geometry::so3Orthonormalize(R);
    T.translation() = M.topRightCorner<3, 1>();
    return T;
  }

  static std::string describe(const json& j) {
    if (j.is_string()) return fmt::format("\"{}\"", j.get<std::string>());
    return std::string(j.type_name());
  }

 private:
  std::string file_;
  json root_;
};

struct DhList {
  std::vector<DhJoint> joints;
  std::string path;  // "DH.joints" or "DH.links"
};

bool isModified(const std::string& convention) {
  return convention == "modified";
}

DhList readDh(const Reader& r) {
  const json& dh = r.requireObject(r.root(), "DH", "");
  std::string list_key;
  if (r.find(dh, "joints") != nullptr) {
    list_key = "joints";
  } else if (r.find(dh, "links") != nullptr) {
    list_key = "links";
  } else {
    r.fail("DH.joints", "missing (older files call it \"links\")");
  }
  bool top_convention = false;
  if (r.find(dh, "convention") != nullptr) {
    const std::string c = r.string(dh, "convention", "DH");
    if (!isModified(c)) {
      r.fail("DH.convention",
             fmt::format("expected \"modified\" (the PSM's DH convention), got \"{}\"", c));
    }
    top_convention = true;
  }
  DhList out;
  out.path = fmt::format("DH.{}", list_key);
  const json& list = dh[list_key];
  if (!list.is_array())
    r.fail(out.path, fmt::format("expected an array, got {}", Reader::describe(list)));
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = fmt::format("{}[{}]", out.path, i);
    const json& j = list[i];
    if (!j.is_object())
      r.fail(path, fmt::format("expected an object, got {}", Reader::describe(j)));
    if (r.find(j, "convention") != nullptr) {
      const std::string c = r.string(j, "convention", path);
      if (!isModified(c)) {
        r.fail(path + ".convention", fmt::format("expected \"modified\", got \"{}\"", c));
      }
    } else if (!top_convention) {
      r.fail(path + ".convention", "missing (expected \"modified\" here or in DH.convention)");
    }
    DhJoint joint;
    if (r.find(j, "name") != nullptr) joint.name = r.string(j, "name", path);
    const std::string type = r.string(j, "type", path);
    if (type == "revolute") {
      joint.type = JointType::kRevolute;
    } else if (type == "prismatic") {
      joint.type = JointType::kPrismatic;
    } else {
      r.fail(path + ".type",
             fmt::format("expected \"revolute\" or \"prismatic\", got \"{}\"", type));
    }
    joint.alpha = snapToQuarterPi(r.number(j, "alpha", path));
    joint.a = r.number(j, "A", path);
    joint.theta = snapToQuarterPi(r.number(j, "theta", path));
    joint.d = r.number(j, "D", path);
    joint.offset = r.number(j, "offset", path);
    // A prismatic offset is a length: 0.7854 m is not pi/4.
    if (joint.type == JointType::kRevolute) joint.offset = snapToQuarterPi(joint.offset);
    const bool has_min = r.find(j, "qmin") != nullptr;
    const bool has_max = r.find(j, "qmax") != nullptr;
    if (has_min != has_max) {
      r.fail(path + (has_min ? ".qmax" : ".qmin"),
             fmt::format("missing (\"{}\" is given: give both limits or neither)",
                         has_min ? "qmin" : "qmax"));
    }
    if (has_min) {
      joint.q_min = r.number(j, "qmin", path);
      joint.q_max = r.number(j, "qmax", path);
      if (joint.q_min > joint.q_max) {
        r.fail(path + ".qmax", fmt::format("qmax {} is below qmin {}", joint.q_max, joint.q_min));
      }
    }
    out.joints.push_back(joint);
  }
  return out;
}

void requireCount(const Reader& r, const DhList& dh, std::size_t lo, std::size_t hi,
                  std::string_view what) {
  if (dh.joints.size() < lo || dh.joints.size() > hi) {
    const std::string expected = lo == hi ? fmt::format("{}", lo) : fmt::format("{} or {}", lo, hi);
    r.fail(dh.path,
           fmt::format("expected {} joints ({}), got {}", expected, what, dh.joints.size()));
  }
}

constexpr std::array<std::string_view, 6> kDefaultNames = {"outer_yaw", "outer_pitch", "insertion",
                                                           "roll",      "wrist_pitch", "wrist_yaw"};

// Joints first..first+2; unnamed ones (older files) get the names of PSM joints
// named_as..named_as+2.
std::array<DhJoint, 3> takeThree(const std::vector<DhJoint>& joints, std::size_t first,
                                 std::size_t named_as) {
  std::array<DhJoint, 3> out;
  for (std::size_t i = 0; i < 3; ++i) {
    out[i] = joints[first + i];
    if (out[i].name.empty()) out[i].name = std::string(kDefaultNames[named_as + i]);
  }
  return out;
}

std::string stemOf(const std::filesystem::path& file) {
  return file.stem().string();
}

Pose readTooltip(const Reader& r) {
  for (const char* key : {"tooltip-offset", "tooltip_offset"}) {
    if (const json* j = r.find(r.root(), key)) return r.transform(*j, key);
  }
  return Pose::Identity();  // dVRK's default too
}

void readJaw(const Reader& r, ToolDefinition& tool) {
  const json& jaw = r.requireObject(r.root(), "jaw", "");
  tool.jaw_min = r.number(jaw, "qmin", "jaw");
  tool.jaw_max = r.number(jaw, "qmax", "jaw");
  if (tool.jaw_min > tool.jaw_max) {
    r.fail("jaw.qmax", fmt::format("qmax {} is below qmin {}", tool.jaw_max, tool.jaw_min));
  }
}

// A tool read from a file takes the look of the built-in tool of that name, if any.
void setGeometry(ToolDefinition& tool) {
  const std::string builtin = builtinToolShortName(tool.name);
  if (!builtin.empty()) {
    const ToolDefinition b = builtinTool(builtin);
    tool.jaw_length = b.jaw_length;
    tool.geometry = b.geometry;
    return;
  }
  tool.geometry = parametricToolGeometry(ParametricToolDims{tool.joints[2].a, tool.jaw_length});
}

}  // namespace

double snapToQuarterPi(double v) {
  const double quarter = kPi / 4.0;
  const double k = std::round(v / quarter);
  return std::abs(v - k * quarter) <= 1e-4 ? k * quarter : v;
}

ArmDefinition readDvrkArmJson(const std::filesystem::path& file) {
  const Reader r(file);
  const DhList dh = readDh(r);
  requireCount(r, dh, 3, 3, "outer yaw, outer pitch, insertion");
  ArmDefinition arm;
  arm.name = stemOf(file);
  arm.source = r.file();
  arm.joints = takeThree(dh.joints, 0, 0);
  return arm;
}

ToolDefinition readDvrkToolJson(const std::filesystem::path& file) {
  const Reader r(file);
  const DhList dh = readDh(r);
  requireCount(r, dh, 3, 3, "roll, wrist pitch, wrist yaw");
  ToolDefinition tool;
  tool.name = stemOf(file);
  tool.source = r.file();
  tool.joints = takeThree(dh.joints, 0, 3);
  tool.T_wristyaw_tip = readTooltip(r);
  readJaw(r, tool);
  setGeometry(tool);
  return tool;
}

EcmDefinition readDvrkEcmJson(const std::filesystem::path& file) {
  const Reader r(file);
  const DhList dh = readDh(r);
  requireCount(r, dh, 4, 4, "yaw, pitch, insertion, roll");
  EcmDefinition ecm;
  ecm.name = stemOf(file);
  ecm.source = r.file();
  for (std::size_t i = 0; i < 4; ++i) {
    ecm.joints[i] = dh.joints[i];
    if (ecm.joints[i].name.empty()) ecm.joints[i].name = std::string(kEcmJointNames[i]);
  }
  return ecm;
}

DvrkPsmDefinition readDvrkPsmJson(const std::filesystem::path& file) {
  const Reader r(file);
  const DhList dh = readDh(r);
  requireCount(r, dh, 6, 7, "3 arm joints, 3 tool joints and optionally the jaw");
  DvrkPsmDefinition out;
  out.arm.name = stemOf(file);
  out.arm.source = r.file();
  out.arm.joints = takeThree(dh.joints, 0, 0);
  ToolDefinition& tool = out.tool;
  tool.name = stemOf(file);
  tool.source = r.file();
  tool.joints = takeThree(dh.joints, 3, 3);
  tool.T_wristyaw_tip = readTooltip(r);
  tool.jaw_min = -std::numeric_limits<double>::infinity();
  tool.jaw_max = std::numeric_limits<double>::infinity();
  if (dh.joints.size() == 7) {  // the jaw's link: only its limits matter
    tool.jaw_min = dh.joints[6].q_min;
    tool.jaw_max = dh.joints[6].q_max;
  }
  if (r.find(r.root(), "jaw") != nullptr) readJaw(r, tool);
  // "tool-joint-limit": {"lower": [7], "upper": [7]} in degrees and mm (insertion), jaw last.
  if (const json* limits = r.find(r.root(), "tool-joint-limit")) {
    if (!limits->is_object()) {
      r.fail("tool-joint-limit",
             fmt::format("expected an object, got {}", Reader::describe(*limits)));
    }
    std::array<std::array<double, 7>, 2> values{};
    const std::array<std::string_view, 2> keys = {"lower", "upper"};
    for (std::size_t k = 0; k < 2; ++k) {
      const std::string field = fmt::format("tool-joint-limit.{}", keys[k]);
      const json& list = r.require(*limits, keys[k], "tool-joint-limit");
      if (!list.is_array() || list.size() != 7) {
        r.fail(field, fmt::format("expected 7 numbers (degrees, mm for the insertion), got {}",
                                  list.is_array() ? fmt::format("{}", list.size())
                                                  : Reader::describe(list)));
      }
      for (std::size_t i = 0; i < 7; ++i) {
        const double scale = i == 2 ? kMmToM : kDegToRad;
        values[k][i] = scale * r.asNumber(list[i], fmt::format("{}[{}]", field, i));
      }
    }
    for (std::size_t i = 0; i < 7; ++i) {
      if (values[0][i] > values[1][i]) {
        r.fail(fmt::format("tool-joint-limit.upper[{}]", i),
               fmt::format("upper {} is below lower {}", values[1][i], values[0][i]));
      }
    }
    for (std::size_t i = 0; i < 3; ++i) {
      out.arm.joints[i].q_min = values[0][i];
      out.arm.joints[i].q_max = values[1][i];
      tool.joints[i].q_min = values[0][i + 3];
      tool.joints[i].q_max = values[1][i + 3];
    }
    tool.jaw_min = values[0][6];
    tool.jaw_max = values[1][6];
  }
  setGeometry(tool);
  return out;
}

}  // namespace sarpd::kinematics
