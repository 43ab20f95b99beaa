#include <cmath>
#include <fstream>
#include <optional>
#include <string>
#include <system_error>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <sarpd/camera/camera_info_yaml.hpp>
#include <sarpd/common/error.hpp>

#include "calibration_checks.hpp"

namespace sarpd::camera {

namespace {

// One reader per file: knows the file's name for every message.
class InfoReader {
 public:
  InfoReader(const std::filesystem::path& path, const YAML::Node& root)
      : file_(path.string()), error_at_(detail::errorInFile(file_)), root_(root) {}

  int positiveInt(const char* key) const {
    const YAML::Node node = required(key);
    const std::string text = scalarText(node, key);
    int value = 0;
    try {
      value = node.as<int>();
    } catch (const YAML::Exception&) {
      throw error_at_(key, fmt::format("expected an integer, got '{}'", text));
    }
    if (value <= 0) throw error_at_(key, fmt::format("must be positive, got {}", value));
    return value;
  }

  std::optional<std::string> optionalString(const char* key) const {
    const YAML::Node node = root_[key];
    if (!node.IsDefined() || node.IsNull()) return std::nullopt;
    return scalarText(node, key);
  }

  /// A {rows, cols, data} matrix. rows/cols < 0: any; a vector accepts 1xN and Nx1.
  Eigen::MatrixXd matrix(const char* key, Eigen::Index rows, Eigen::Index cols) const {
    const YAML::Node node = required(key);
    if (!node.IsMap()) throw error_at_(key, "expected a mapping with rows, cols and data");
    const std::string rows_field = fmt::format("{}.rows", key);
    const std::string cols_field = fmt::format("{}.cols", key);
    const std::string data_field = fmt::format("{}.data", key);
    const Eigen::Index file_rows = dimension(node, "rows", rows_field);
    const Eigen::Index file_cols = dimension(node, "cols", cols_field);
    if (rows >= 0 && file_rows != rows)
      throw error_at_(rows_field, fmt::format("expected {}, got {}", rows, file_rows));
    if (cols >= 0 && file_cols != cols)
      throw error_at_(cols_field, fmt::format("expected {}, got {}", cols, file_cols));
    const YAML::Node data = node["data"];
    if (!data.IsDefined()) throw error_at_(data_field, "missing");
    if (!data.IsSequence()) throw error_at_(data_field, "expected a list of numbers");
    const Eigen::Index n = file_rows * file_cols;
    if (static_cast<Eigen::Index>(data.size()) != n)
      throw error_at_(data_field, fmt::format("expected {} numbers, got {} (rows: {}, cols: {})", n,
                                              data.size(), file_rows, file_cols));
    Eigen::MatrixXd M(file_rows, file_cols);
    for (Eigen::Index i = 0; i < n; ++i) {
      const YAML::Node element = data[static_cast<std::size_t>(i)];
      const std::string field = fmt::format("{}[{}]", data_field, i);
      const std::string text = scalarText(element, field);
      double value = 0.0;
      try {
        value = element.as<double>();
      } catch (const YAML::Exception&) {
        throw error_at_(field, fmt::format("expected a number, got '{}'", text));
      }
      if (!std::isfinite(value))
        throw error_at_(field, fmt::format("expected a finite number, got '{}'", text));
      M(i / file_cols, i % file_cols) = value;
    }
    return M;
  }

  const detail::ErrorAt& errorAt() const { return error_at_; }

 private:
  YAML::Node required(const char* key) const {
    const YAML::Node node = root_[key];
    if (!node.IsDefined()) throw error_at_(key, "missing");
    return node;
  }

  std::string scalarText(const YAML::Node& node, std::string_view field) const {
    if (!node.IsScalar()) throw error_at_(field, "expected a single value");
    return node.Scalar();
  }

  Eigen::Index dimension(const YAML::Node& parent, const char* key, std::string_view field) const {
    const YAML::Node node = parent[key];
    if (!node.IsDefined()) throw error_at_(field, "missing");
    const std::string text = scalarText(node, field);
    int value = 0;
    try {
      value = node.as<int>();
    } catch (const YAML::Exception&) {
      throw error_at_(field, fmt::format("expected an integer, got '{}'", text));
    }
    if (value < 0) throw error_at_(field, fmt::format("must not be negative, got {}", value));
    return value;
  }

  std::string file_;
  detail::ErrorAt error_at_;
  YAML::Node root_;
};

// A camera name as a YAML scalar: plain when safe, double-quoted otherwise.
std::string yamlString(const std::string& s) {
  const bool plain = !s.empty() &&
                     s.find_first_not_of(
                         "abcdefghijklmnopqrstuvwxyz"
                         "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                         "0123456789_/.-") == std::string::npos &&
                     s.front() != '-' && s.front() != '.';
  if (plain) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// Row-major numbers in the shortest form that reads back as the same double, one matrix row per
// line like camera_calibration's files.
std::string yamlData(const Eigen::MatrixXd& M) {
  std::string out = "[";
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    for (Eigen::Index c = 0; c < M.cols(); ++c) {
      out += fmt::format("{}", M(r, c));
      if (c + 1 < M.cols()) out += ", ";
    }
    if (r + 1 < M.rows()) out += ",\n         ";
  }
  return out + "]";
}

std::string yamlMatrix(const char* key, const Eigen::MatrixXd& M) {
  return fmt::format("{}:\n  rows: {}\n  cols: {}\n  data: {}\n", key, M.rows(), M.cols(),
                     yamlData(M));
}

}  // namespace

CameraInfo readCameraInfoYaml(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error::inFile(file, "", "cannot open file (no such file)");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw Error::inFile(file, "", "cannot open file");
  } catch (const YAML::ParserException& e) {
    throw Error::inFile(file, "",
                        fmt::format("malformed YAML at line {}: {}", e.mark.line + 1, e.msg));
  }
  if (!root.IsMap()) throw Error::inFile(file, "", "expected a YAML mapping of camera_info fields");

  const InfoReader reader(path, root);
  CameraInfo info;
  info.image_width = reader.positiveInt("image_width");
  info.image_height = reader.positiveInt("image_height");
  info.camera_name = reader.optionalString("camera_name").value_or("");

  info.camera_matrix = reader.matrix("camera_matrix", 3, 3);
  (void)detail::intrinsicsFromMatrix(info.camera_matrix, "camera_matrix.data", reader.errorAt());

  Eigen::MatrixXd D = reader.matrix("distortion_coefficients", -1, -1);
  if (D.rows() > 1 && D.cols() > 1)
    throw reader.errorAt()("distortion_coefficients",
                           fmt::format("expected 1xN, got {}x{}", D.rows(), D.cols()));
  info.distortion_coefficients = D.reshaped();
  // Older camera_calibration files have no distortion_model: plumb_bob then, as ROS reads them.
  const std::optional<std::string> model_name = reader.optionalString("distortion_model");
  if (model_name) {
    const std::optional<DistortionModel> model = distortionModelFromName(*model_name);
    if (!model)
      throw reader.errorAt()("distortion_model",
                             fmt::format("unsupported model '{}' (expected plumb_bob, "
                                         "rational_polynomial or none)",
                                         *model_name));
    info.distortion_model = *model;
  } else {
    info.distortion_model =
        info.distortion_coefficients.size() == 0
            ? DistortionModel::kNone
            : detail::distortionModelForCount(info.distortion_coefficients.size(),
                                              "distortion_coefficients.data", reader.errorAt());
  }
  (void)detail::distortionFromCoefficients(info.distortion_model, info.distortion_coefficients,
                                           "distortion_coefficients.data", reader.errorAt());

  info.rectification_matrix = reader.matrix("rectification_matrix", 3, 3);
  (void)detail::rotationFromMatrix(info.rectification_matrix, "rectification_matrix.data",
                                   reader.errorAt());
  info.projection_matrix = reader.matrix("projection_matrix", 3, 4);
  return info;
}

void writeCameraInfoYaml(const std::filesystem::path& path, const CameraInfo& info) {
  const detail::ErrorAt error_at = detail::errorInOptions("CameraInfo");
  detail::requireFinite(info.camera_matrix, "camera_matrix", error_at);
  detail::requireFinite(info.distortion_coefficients, "distortion_coefficients", error_at);
  detail::requireFinite(info.rectification_matrix, "rectification_matrix", error_at);
  detail::requireFinite(info.projection_matrix, "projection_matrix", error_at);

  std::string text;
  text += fmt::format("image_width: {}\n", info.image_width);
  text += fmt::format("image_height: {}\n", info.image_height);
  text += fmt::format("camera_name: {}\n", yamlString(info.camera_name));
  text += yamlMatrix("camera_matrix", info.camera_matrix);
  text += fmt::format("distortion_model: {}\n", distortionModelName(info.distortion_model));
  text += yamlMatrix("distortion_coefficients", info.distortion_coefficients.transpose());
  text += yamlMatrix("rectification_matrix", info.rectification_matrix);
  text += yamlMatrix("projection_matrix", info.projection_matrix);

  std::ofstream out(path);
  if (!out) throw Error::inFile(path.string(), "", "cannot open file for writing");
  out << text;
  out.close();
  if (!out) throw Error::inFile(path.string(), "", "write failed");
}

}  // namespace sarpd::camera
