#include <array>
#include <numbers>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/builtin.hpp>

// Values of dVRK's share/kinematic/psm.json, PSM_Si.json and share/tool/*.json, with the joint
// limits of docs/kinematics.md for the arms.

namespace sarpd::kinematics {

namespace {

constexpr double kPi = std::numbers::pi;

DhJoint revolute(std::string name, double alpha, double a, double d, double offset, double lo,
                 double hi) {
  return DhJoint{std::move(name), JointType::kRevolute, alpha, a, 0.0, d, offset, lo, hi};
}

ArmDefinition arm(std::string name, double yaw_lo, double yaw_hi, double pitch_lo, double pitch_hi,
                  double insertion_offset, double insertion_max) {
  ArmDefinition a;
  a.name = std::move(name);
  a.source = "built-in";
  a.joints[0] = revolute("outer_yaw", kPi / 2, 0.0, 0.0, kPi / 2, yaw_lo, yaw_hi);
  a.joints[1] = revolute("outer_pitch", -kPi / 2, 0.0, 0.0, -kPi / 2, pitch_lo, pitch_hi);
  a.joints[2] = DhJoint{"insertion", JointType::kPrismatic, kPi / 2, 0.0,          0.0,
                        0.0,         insertion_offset,      0.0,     insertion_max};
  return a;
}

// tool_config.xml keypoints (mm, tracker part frames) in the order of toolTrackKeypointNames().
using TrackerKeypoints = std::array<Vec3, 16>;

const TrackerKeypoints& lndKeypoints() {
  static const TrackerKeypoints k = {
      Vec3(8.814, 0.0, 0.0),         Vec3(0.0, 0.0, -3.93),           Vec3(0.0, 0.0, 4.14),
      Vec3(-0.27, -2.69, 3.04),      Vec3(0.27, -2.69, -3.04),        Vec3(3.12, -3.66, 1.47),
      Vec3(-3.12, -3.66, -1.47),     Vec3(-0.317, -5.841, 2.998),     Vec3(0.317, -5.841, -2.998),
      Vec3(0.5725, -7.6198, 2.8264), Vec3(-0.5725, -7.6198, -2.8264), Vec3(0.0, -8.99, 2.65),
      Vec3(0.0, -8.99, -2.81),       Vec3(0.0, 0.635, 9.652),         Vec3(0.0, -0.635, 9.652),
      Vec3(0.0, 0.0, 9.652)};
  return k;
}

// ProGrasp and Maryland bipolar forceps share the body; their tips differ.
TrackerKeypoints forcepsKeypoints(const Vec3& tip_flat, const Vec3& tip_deep, const Vec3& tip) {
  return {Vec3(8.814, 0.0, 0.0),
          Vec3(0.0, 0.0, -3.93),
          Vec3(0.0, 0.0, 4.14),
          Vec3(-0.27, -2.85, 3.97),
          Vec3(0.27, -2.85, -3.97),
          Vec3(3.12, -3.58, 2.04),
          Vec3(-3.12, -3.58, -2.04),
          Vec3(-0.261, -6.583, 4.11),
          Vec3(0.261, -6.583, -4.11),
          Vec3(0.66, -8.23, 4.08),
          Vec3(-0.66, -8.23, -4.08),
          Vec3(0.0, -10.67, 4.15),
          Vec3(0.0, -10.67, -4.05),
          tip_flat,
          tip_deep,
          tip};
}

struct ToolSpec {
  std::string_view short_name;
  std::string_view dvrk_name;  // "LARGE_NEEDLE_DRIVER", joined to the number by '_' or ':'
  std::string_view number;
  double d4;
  double a6;
  double roll_limit;
  double pitch_limit;
  double yaw_limit;
  double jaw_min;
  double jaw_max;
  double jaw_length;
};

constexpr std::array<ToolSpec, 4> kTools = {{
    // Large needle driver (Classic): dVRK's URDF puts the jaw tip 10.2 mm beyond the yaw axis.
    {"LND400006", "LARGE_NEEDLE_DRIVER", "400006", 0.4162, 0.0091, 4.53786, 1.39626, 1.39626,
     -0.698132, 1.39626, 0.0102},
    // Large needle driver (S/Si): the longer shaft.
    {"LND420006", "LARGE_NEEDLE_DRIVER", "420006", 0.4670, 0.0091, 4.53786, 1.39626, 1.39626,
     -0.349066, 1.39626, 0.0102},
    // ProGrasp forceps: jaw length from tool_config.xml's pgrasp_tip (27.68 mm).
    {"PGF400093", "PROGRASP_FORCEPS", "400093", 0.4162, 0.0107, 4.53786, 1.39626, 1.39626,
     -0.349066, 1.39626, 0.02768},
    // Maryland bipolar forceps: jaw length from tool_config.xml's mbf_tip (19.89 mm).
    {"MBF400172", "MARYLAND_BIPOLAR_FORCEPS", "400172", 0.4162, 0.0107, 4.4506, 1.2217, 1.5708,
     -0.349066, 1.39626, 0.01989},
}};

const ToolSpec* findTool(std::string_view name) {
  for (const ToolSpec& t : kTools) {
    if (name == t.short_name) return &t;
    for (const char sep : {'_', ':'}) {
      if (name == fmt::format("{}{}{}", t.dvrk_name, sep, t.number)) return &t;
    }
  }
  return nullptr;
}

ToolGeometry geometryFor(const ToolSpec& t) {
  ToolGeometry g = parametricToolGeometry(ParametricToolDims{t.a6, t.jaw_length});
  TrackerKeypoints k;
  if (t.short_name.starts_with("LND")) {
    k = lndKeypoints();
  } else if (t.short_name == "PGF400093") {
    k = forcepsKeypoints(Vec3(0.0, 1.155, 27.13), Vec3(0.0, -1.16, 27.06), Vec3(0.0, 0.227, 27.68));
  } else {
    k = forcepsKeypoints(Vec3(1.36, 0.2, 19.89), Vec3(1.36, -0.2, 19.89), Vec3(1.36, 0.0, 19.89));
  }
  const auto names = toolTrackKeypointNames();
  for (std::size_t i = 0; i < names.size(); ++i) {
    g.keypoints.push_back(*keypointFromToolTrack(names[i], k[i]));
  }
  return g;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v)
    out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

std::vector<std::string> builtinArmNames() {
  return {"PSM-Classic", "PSM-Si"};
}

std::vector<std::string> builtinToolNames() {
  std::vector<std::string> out;
  for (const ToolSpec& t : kTools)
    out.emplace_back(t.short_name);
  return out;
}

std::vector<std::string> builtinToolAliases(std::string_view short_name) {
  for (const ToolSpec& t : kTools) {
    if (t.short_name == short_name) {
      return {fmt::format("{}_{}", t.dvrk_name, t.number),
              fmt::format("{}:{}", t.dvrk_name, t.number)};
    }
  }
  return {};
}

ArmDefinition builtinArm(std::string_view name) {
  if (name == "PSM-Classic")
    return arm("PSM-Classic", -1.588, 1.588, -0.925025, 0.925025, -0.4318, 0.24);
  if (name == "PSM-Si") return arm("PSM-Si", -2.964, 2.964, -1.265, 1.301, -0.4826, 0.29);
  throw Error(
      fmt::format("unknown arm \"{}\": the built-in arms are {}", name, join(builtinArmNames())));
}

ToolDefinition builtinTool(std::string_view name) {
  const ToolSpec* t = findTool(name);
  if (t == nullptr) {
    std::vector<std::string> names;
    for (const ToolSpec& s : kTools) {
      names.push_back(fmt::format("{} ({}_{})", s.short_name, s.dvrk_name, s.number));
    }
    throw Error(fmt::format("unknown tool \"{}\": the built-in tools are {}", name, join(names)));
  }
  ToolDefinition tool;
  tool.name = std::string(t->short_name);
  tool.source = "built-in";
  tool.joints[0] = revolute("roll", 0.0, 0.0, t->d4, 0.0, -t->roll_limit, t->roll_limit);
  tool.joints[1] =
      revolute("wrist_pitch", -kPi / 2, 0.0, 0.0, -kPi / 2, -t->pitch_limit, t->pitch_limit);
  tool.joints[2] =
      revolute("wrist_yaw", -kPi / 2, t->a6, 0.0, -kPi / 2, -t->yaw_limit, t->yaw_limit);
  // dVRK's tooltip offset: the ISI tip convention, no translation.
  tool.T_wristyaw_tip.linear() << 0.0, -1.0, 0.0, 0.0, 0.0, 1.0, -1.0, 0.0, 0.0;
  tool.jaw_min = t->jaw_min;
  tool.jaw_max = t->jaw_max;
  tool.jaw_length = t->jaw_length;
  tool.geometry = geometryFor(*t);
  return tool;
}

std::string defaultToolFor(std::string_view arm_name) {
  return arm_name == "PSM-Si" ? "LND420006" : "LND400006";
}

std::string builtinToolShortName(std::string_view name) {
  const ToolSpec* t = findTool(name);
  return t == nullptr ? std::string() : std::string(t->short_name);
}

}  // namespace sarpd::kinematics
