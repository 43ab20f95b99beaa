// `sarpd camera ...`: convert and inspect calibration files.
//   sarpd camera convert --opencv FILE [--unit mm|m] --out DIR   -> DIR/left.yaml, DIR/right.yaml
//   sarpd camera show FILE [--unit mm|m] [--json]
// Option values are read from the CLI11 options (owned by the App) inside the callbacks, so no
// storage outlives the parse.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <sarpd/camera/camera_info_yaml.hpp>
#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/error.hpp>

#include "commands.hpp"

namespace sarpd::apps {

namespace {

namespace fs = std::filesystem;
using camera::CameraInfo;
using camera::CameraModel;
using camera::StereoRig;

constexpr const char* kUnitHelp =
    "length unit of T in an OpenCV stereo file: mm (the da Vinci data) or m";

double metresPerUnit(const std::string& unit) {
  return unit == "m" ? 1.0 : 1e-3;
}

enum class FileFormat { kRosCameraInfo, kOpenCvStereo };

// .xml is OpenCV; a .yml/.yaml is OpenCV when it starts with OpenCV's "%YAML:1.0" header and a
// ROS camera_info otherwise (camera_calibration writes no header).
FileFormat detectFormat(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".xml") return FileFormat::kOpenCvStereo;
  if (ext != ".yaml" && ext != ".yml")
    throw Error::inFile(path.string(), "",
                        "unknown format: expected a ROS camera_info .yaml or an OpenCV stereo "
                        "calibration .xml/.yml");
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  return first.rfind("%YAML", 0) == 0 ? FileFormat::kOpenCvStereo : FileFormat::kRosCameraInfo;
}

std::vector<double> coefficients(const camera::Distortion& D) {
  const auto n = static_cast<std::size_t>(camera::distortionCoefficientCount(D.model));
  return {D.k.begin(), D.k.begin() + static_cast<std::ptrdiff_t>(n)};
}

std::string cameraText(const CameraModel& c, const std::string& indent) {
  static constexpr const char* kNames[] = {"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"};
  std::string d;
  const std::vector<double> k = coefficients(c.D);
  for (std::size_t i = 0; i < k.size(); ++i)
    d += fmt::format(" {} {:.10g}", kNames[i], k[i]);
  return fmt::format(
      "{}size: {} x {}\n{}K: fx {:.10g} fy {:.10g} cx {:.10g} cy {:.10g}\n{}D: {}{}\n", indent,
      c.width, c.height, indent, c.K.fx, c.K.fy, c.K.cx, c.K.cy, indent,
      camera::distortionModelName(c.D.model), d);
}

std::string matrixText(const Eigen::MatrixXd& M, const std::string& indent) {
  std::string out;
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    out += indent + "[";
    for (Eigen::Index c = 0; c < M.cols(); ++c)
      out += fmt::format("{}{:>14.8g}", c == 0 ? "" : " ", M(r, c));
    out += "]\n";
  }
  return out;
}

nlohmann::json cameraJson(const CameraModel& c) {
  return {{"width", c.width},
          {"height", c.height},
          {"K", {{"fx", c.K.fx}, {"fy", c.K.fy}, {"cx", c.K.cx}, {"cy", c.K.cy}}},
          {"distortion_model", std::string(camera::distortionModelName(c.D.model))},
          {"D", coefficients(c.D)}};
}

nlohmann::json matrixJson(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < M.cols(); ++c)
      row.push_back(M(r, c));
    rows.push_back(row);
  }
  return rows;
}

void showOpenCvStereo(const fs::path& path, const std::string& unit, bool json) {
  const StereoRig rig = camera::readOpenCvStereoCalibration(path, metresPerUnit(unit));
  if (json) {
    const nlohmann::json j = {{"file", path.string()},
                              {"format", "opencv_stereo"},
                              {"unit", unit},
                              {"left", cameraJson(rig.left)},
                              {"right", cameraJson(rig.right)},
                              {"baseline_m", rig.baseline()},
                              {"T_right_left", matrixJson(rig.T_right_left.matrix())}};
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("OpenCV stereo calibration {} (T read in {})\n", path.string(), unit);
  fmt::print("left camera:\n{}", cameraText(rig.left, "  "));
  fmt::print("right camera:\n{}", cameraText(rig.right, "  "));
  fmt::print("baseline: {:.9g} m\n", rig.baseline());
  fmt::print("T_right_left (p_right = T_right_left * p_left, metres):\n{}",
             matrixText(rig.T_right_left.matrix(), "  "));
}

void showCameraInfo(const fs::path& path, bool json) {
  const CameraInfo info = camera::readCameraInfoYaml(path);
  const CameraModel model = camera::cameraModelFromInfo(info);
  if (json) {
    const nlohmann::json j = {{"file", path.string()},
                              {"format", "ros_camera_info"},
                              {"camera_name", info.camera_name},
                              {"camera", cameraJson(model)},
                              {"rectification_matrix", matrixJson(info.rectification_matrix)},
                              {"projection_matrix", matrixJson(info.projection_matrix)}};
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("ROS camera_info {}\n", path.string());
  fmt::print("camera_name: {}\n", info.camera_name);
  fmt::print("{}", cameraText(model, ""));
  fmt::print("rectification_matrix:\n{}", matrixText(info.rectification_matrix, "  "));
  fmt::print("projection_matrix:\n{}", matrixText(info.projection_matrix, "  "));
}

void convertOpenCvToRos(const fs::path& opencv, const std::string& unit, const fs::path& out,
                        const std::string& left_name, const std::string& right_name) {
  const StereoRig rig = camera::readOpenCvStereoCalibration(opencv, metresPerUnit(unit));
  const auto [left, right] = camera::cameraInfosFromStereoRig(rig, left_name, right_name);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out))
    throw Error::inFile(out.string(), "",
                        fmt::format("cannot create the output directory ({})",
                                    ec ? ec.message() : "a file is in the way"));
  writeCameraInfoYaml(out / "left.yaml", left);
  writeCameraInfoYaml(out / "right.yaml", right);
  fmt::print("wrote {} and {} (baseline {:.9g} m)\n", (out / "left.yaml").string(),
             (out / "right.yaml").string(), rig.baseline());
}

}  // namespace

void addCameraCommands(CLI::App& app) {
  CLI::App* cam = app.add_subcommand("camera", "Camera calibration files: convert and inspect");
  cam->require_subcommand(1);

  CLI::App* convert = cam->add_subcommand(
      "convert", "Convert an OpenCV stereo calibration into ROS camera_info left.yaml/right.yaml");
  CLI::Option* opencv =
      convert->add_option("--opencv", "OpenCV FileStorage stereo calibration (.xml, .yml)")
          ->required();
  CLI::Option* convert_unit = convert->add_option("--unit", kUnitHelp)
                                  ->check(CLI::IsMember({"mm", "m"}))
                                  ->default_val("mm");
  CLI::Option* out =
      convert->add_option("--out", "output directory for left.yaml and right.yaml")->required();
  CLI::Option* left_name =
      convert->add_option("--left-name", "camera_name of the left camera")->default_val("left");
  CLI::Option* right_name =
      convert->add_option("--right-name", "camera_name of the right camera")->default_val("right");
  convert->callback([=] {
    convertOpenCvToRos(opencv->as<std::string>(), convert_unit->as<std::string>(),
                       out->as<std::string>(), left_name->as<std::string>(),
                       right_name->as<std::string>());
  });

  CLI::App* show = cam->add_subcommand(
      "show", "Print a calibration: a ROS camera_info .yaml or an OpenCV stereo .xml/.yml");
  CLI::Option* file = show->add_option("file", "calibration file")->required();
  CLI::Option* show_unit =
      show->add_option("--unit", kUnitHelp)->check(CLI::IsMember({"mm", "m"}))->default_val("mm");
  const std::string json_help = "print JSON instead of text";
  CLI::Option* json = show->add_flag("--json", json_help);
  show->callback([=] {
    const fs::path path = file->as<std::string>();
    if (detectFormat(path) == FileFormat::kOpenCvStereo)
      showOpenCvStereo(path, show_unit->as<std::string>(), json->count() > 0);
    else
      showCameraInfo(path, json->count() > 0);
  });
}

}  // namespace sarpd::apps
