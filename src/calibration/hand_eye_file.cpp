// The hand-eye file and dVRK's registration JSON (hand_eye_file.hpp).

#include <cmath>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <sarpd/calibration/hand_eye_file.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/common/json_fields.hpp>
#include <sarpd/geometry/so3.hpp>

namespace sarpd::calibration {

namespace {

geometry::Pose poseFromYaml(const YAML::Node& node, const std::string& file,
                            const std::string& field) {
  if (!node || !node.IsSequence() || node.size() != 4)
    throw Error::inFile(file, field, "expected 4 rows of 4 numbers");
  Eigen::Matrix4d M;
  for (std::size_t r = 0; r < 4; ++r) {
    const YAML::Node row = node[r];
    if (!row.IsSequence() || row.size() != 4)
      throw Error::inFile(file, fmt::format("{}[{}]", field, r), "expected 4 numbers");
    for (std::size_t c = 0; c < 4; ++c) {
      double v = 0.0;
      try {
        v = row[c].as<double>();
      } catch (const YAML::Exception&) {
        throw Error::inFile(file, fmt::format("{}[{}][{}]", field, r, c), "not a number");
      }
      if (!std::isfinite(v))
        throw Error::inFile(file, fmt::format("{}[{}][{}]", field, r, c), "not finite");
      M(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = v;
    }
  }
  if (M(3, 0) != 0.0 || M(3, 1) != 0.0 || M(3, 2) != 0.0 || M(3, 3) != 1.0)
    throw Error::inFile(file, field, "the last row must be 0 0 0 1");
  if (!geometry::isRotation(M.topLeftCorner<3, 3>(), 1e-6))
    throw Error::inFile(file, field, "not a rotation (R^T R != I or det R < 0)");
  geometry::Pose T = geometry::Pose::Identity();
  T.matrix() = M;
  return T;
}

void emitPose(YAML::Emitter& out, const geometry::Pose& T) {
  out << YAML::Flow << YAML::BeginSeq;
  for (int r = 0; r < 4; ++r) {
    out << YAML::Flow << YAML::BeginSeq;
    for (int c = 0; c < 4; ++c)
      out << T.matrix()(r, c);
    out << YAML::EndSeq;
  }
  out << YAML::EndSeq;
}

}  // namespace

HandEyeFile readHandEyeYaml(const std::filesystem::path& path) {
  const std::string file = path.string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw Error::inFile(file, "", "cannot be opened");
  } catch (const YAML::Exception& e) {
    throw Error::inFile(file, "", fmt::format("not valid YAML ({})", e.what()));
  }
  if (!root.IsMap()) throw Error::inFile(file, "", "expected a mapping");
  HandEyeFile out;
  const YAML::Node arm = root["arm"];
  if (!arm || !arm.IsScalar() || arm.as<std::string>().empty())
    throw Error::inFile(file, "arm", "missing (the arm's name, e.g. PSM1)");
  out.arm = arm.as<std::string>();
  out.T_cam_base = poseFromYaml(root["T_cam_base"], file, "T_cam_base");
  if (const YAML::Node link = root["board_link"]) {
    if (!link.IsScalar())
      throw Error::inFile(file, "board_link", "must be a link's name, e.g. tool_wrist_link");
    out.board_link = link.as<std::string>();
  }
  if (root["T_link_board"])
    out.T_link_board = poseFromYaml(root["T_link_board"], file, "T_link_board");
  try {
    if (root["square_m"]) out.square_m = root["square_m"].as<double>();
    if (root["rms_px"]) out.rms_px = root["rms_px"].as<double>();
    if (root["images_used"]) out.images_used = root["images_used"].as<int>();
  } catch (const YAML::Exception&) {
    throw Error::inFile(file, "", "square_m, rms_px and images_used must be numbers");
  }
  return out;
}

void writeHandEyeYaml(const std::filesystem::path& path, const HandEyeFile& file) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment(
             "sarpd hand-eye: T_cam_base maps the arm's base frame into the left camera's (OpenCV "
             "axes), metres")
      << YAML::Newline;
  out << YAML::BeginMap;
  out << YAML::Key << "arm" << YAML::Value << file.arm;
  out << YAML::Key << "T_cam_base" << YAML::Value;
  emitPose(out, file.T_cam_base);
  if (file.board_link) out << YAML::Key << "board_link" << YAML::Value << *file.board_link;
  if (file.T_link_board) {
    out << YAML::Key << "T_link_board" << YAML::Value;
    emitPose(out, *file.T_link_board);
  }
  if (file.square_m) out << YAML::Key << "square_m" << YAML::Value << *file.square_m;
  if (file.rms_px) out << YAML::Key << "rms_px" << YAML::Value << *file.rms_px;
  if (file.images_used) out << YAML::Key << "images_used" << YAML::Value << *file.images_used;
  out << YAML::EndMap;
  std::ofstream f(path);
  f << out.c_str() << '\n';
  if (!f) throw Error::inFile(path.string(), "", "cannot be written");
}

void writeDvrkRegistrationJson(const std::filesystem::path& path, const geometry::Pose& T_cam_base,
                               const std::string& reference_frame, bool dvrk_axes) {
  geometry::Pose T = T_cam_base;
  if (dvrk_axes) T.matrix().topRows<2>() *= -1.0;  // diag(-1, -1, 1, 1) * T: still a rotation
  const nlohmann::json j = {
      {"base-frame",
       {{"reference-frame", reference_frame}, {"transform", json_fields::fromPose(T)}}}};
  std::ofstream f(path);
  f << j.dump(2) << '\n';
  if (!f) throw Error::inFile(path.string(), "", "cannot be written");
}

namespace {

/// The member spelled one way or the other (dVRK changed '-' to '_' in its 2.4 files).
const nlohmann::json& eitherMember(const nlohmann::json& object, const char* dashed,
                                   const char* underscored, const json_fields::Place& at) {
  if (!object.is_object()) json_fields::fail(at, "expected an object");
  if (object.contains(dashed)) return object[dashed];
  if (object.contains(underscored)) return object[underscored];
  json_fields::fail(at, fmt::format("no '{}' (or '{}')", dashed, underscored));
}

}  // namespace

HandEyeFile readDvrkRegistrationJson(const std::filesystem::path& path, const std::string& arm,
                                     RegistrationAxes axes) {
  const std::string file = path.string();
  std::ifstream in(path);
  if (!in) throw Error::inFile(file, "", "cannot be opened");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error::inFile(file, "", fmt::format("not JSON ({})", e.what()));
  }
  const json_fields::Place top{file, ""};
  const nlohmann::json& base = eitherMember(j, "base-frame", "base_frame", top);
  const json_fields::Place base_at{file, j.contains("base-frame") ? "base-frame" : "base_frame"};
  const nlohmann::json& reference =
      eitherMember(base, "reference-frame", "reference_frame", base_at);
  (void)json_fields::string(reference, base_at / "reference-frame");
  HandEyeFile out;
  out.arm = arm;
  out.T_cam_base =
      json_fields::pose(json_fields::member(base, "transform", base_at), base_at / "transform");
  // diag(-1, -1, 1, 1) * T from dVRK's camera axes to OpenCV's (its own inverse).
  if (axes == RegistrationAxes::kDvrk) out.T_cam_base.matrix().topRows<2>() *= -1.0;
  return out;
}

HandEyeFile readHandEyeFile(const std::filesystem::path& path, const std::string& arm,
                            RegistrationAxes axes) {
  if (path.extension() == ".json") return readDvrkRegistrationJson(path, arm, axes);
  return readHandEyeYaml(path);
}

}  // namespace sarpd::calibration
