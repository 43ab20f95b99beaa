#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
#include <string>
#include <system_error>

#include <Eigen/Core>  // before opencv2/core/eigen.hpp, which needs it
#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/common/file_storage.hpp>

#include "calibration_checks.hpp"

namespace sarpd::camera {

namespace {

void requireUnit(double metres_per_unit) {
  if (!std::isfinite(metres_per_unit) || metres_per_unit <= 0.0)
    throw Error(
        fmt::format("OpenCV stereo calibration: metres_per_unit must be finite and "
                    "positive, got {}",
                    metres_per_unit));
}

class StorageReader {
 public:
  StorageReader(const cv::FileStorage& fs, std::string file)
      : fs_(fs), error_at_(detail::errorInFile(std::move(file))) {}

  int positiveInt(const char* key) const {
    const cv::FileNode node = fs_[key];
    if (node.empty()) throw error_at_(key, "missing");
    const std::optional<double> value = number(node);
    if (!value || *value != std::floor(*value))
      throw error_at_(key, fmt::format("expected an integer, got {}", describe(node)));
    if (*value <= 0.0 || *value > 1e9)
      throw error_at_(key, fmt::format("must be a positive image size, got {}", *value));
    return static_cast<int>(*value);
  }

  /// An opencv-matrix node {rows, cols, dt, data}; rows/cols < 0: any.
  Eigen::MatrixXd matrix(const char* key, int rows, int cols) const {
    const cv::FileNode node = fs_[key];
    if (node.empty()) throw error_at_(key, "missing");
    if (!node.isMap())
      throw error_at_(key, "expected an opencv-matrix with rows, cols, dt and data");
    const std::string rows_field = fmt::format("{}.rows", key);
    const std::string cols_field = fmt::format("{}.cols", key);
    const std::string data_field = fmt::format("{}.data", key);
    const int file_rows = dimension(node["rows"], rows_field);
    const int file_cols = dimension(node["cols"], cols_field);
    if (rows >= 0 && file_rows != rows)
      throw error_at_(rows_field, fmt::format("expected {}, got {}", rows, file_rows));
    if (cols >= 0 && file_cols != cols)
      throw error_at_(cols_field, fmt::format("expected {}, got {}", cols, file_cols));
    const cv::FileNode data = node["data"];
    if (data.empty()) throw error_at_(data_field, "missing");
    const std::size_t n = static_cast<std::size_t>(file_rows) * static_cast<std::size_t>(file_cols);
    const std::size_t got = data.isSeq() ? data.size() : 1;
    if (got != n)
      throw error_at_(data_field, fmt::format("expected {} numbers, got {} (rows: {}, cols: {})", n,
                                              got, file_rows, file_cols));
    Eigen::MatrixXd M(file_rows, file_cols);
    for (std::size_t i = 0; i < n; ++i) {
      const cv::FileNode element = data.isSeq() ? data[static_cast<int>(i)] : data;
      const std::string field = fmt::format("{}[{}]", data_field, i);
      const std::optional<double> value = number(element);
      if (!value)
        throw error_at_(field, fmt::format("expected a number, got {}", describe(element)));
      if (!std::isfinite(*value))
        throw error_at_(
            field, fmt::format("expected a finite number, got {}", detail::formatNumber(*value)));
      M(static_cast<Eigen::Index>(i) / file_cols, static_cast<Eigen::Index>(i) % file_cols) =
          *value;
    }
    return M;
  }

  /// A vector given as Nx1 or 1xN.
  Eigen::VectorXd vector(const char* key) const {
    const Eigen::MatrixXd M = matrix(key, -1, -1);
    if (M.rows() != 1 && M.cols() != 1)
      throw error_at_(key,
                      fmt::format("expected a vector (Nx1 or 1xN), got {}x{}", M.rows(), M.cols()));
    return M.reshaped();
  }

  const detail::ErrorAt& errorAt() const { return error_at_; }

 private:
  static std::optional<double> number(const cv::FileNode& node) {
    if (node.isInt()) return static_cast<double>(static_cast<int>(node));
    if (node.isReal()) return static_cast<double>(node);
    return std::nullopt;
  }

  static std::string describe(const cv::FileNode& node) {
    if (node.isString()) return fmt::format("'{}'", node.string());
    if (node.isReal()) return fmt::format("{}", static_cast<double>(node));
    if (node.isSeq()) return "a list";
    if (node.isMap()) return "a mapping";
    if (node.isNone()) return "nothing";
    return "a non-number";
  }

  int dimension(const cv::FileNode& node, std::string_view field) const {
    if (node.empty()) throw error_at_(field, "missing");
    if (!node.isInt())
      throw error_at_(field, fmt::format("expected an integer, got {}", describe(node)));
    const int value = static_cast<int>(node);
    if (value <= 0) throw error_at_(field, fmt::format("must be positive, got {}", value));
    return value;
  }

  const cv::FileStorage& fs_;
  detail::ErrorAt error_at_;
};

CameraModel readCamera(const StorageReader& reader, const char* M_key, const char* D_key, int width,
                       int height) {
  CameraModel camera;
  camera.width = width;
  camera.height = height;
  camera.K = detail::intrinsicsFromMatrix(reader.matrix(M_key, 3, 3), fmt::format("{}.data", M_key),
                                          reader.errorAt());
  const Eigen::VectorXd k = reader.vector(D_key);
  const std::string D_field = fmt::format("{}.data", D_key);
  const DistortionModel model =
      detail::distortionModelForCount(k.size(), D_field, reader.errorAt());
  camera.D = detail::distortionFromCoefficients(model, k, D_field, reader.errorAt());
  return camera;
}

std::string lowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

StereoRig readOpenCvStereoCalibration(const std::filesystem::path& path, double metres_per_unit) {
  requireUnit(metres_per_unit);
  const std::string file = path.string();
  cv::FileStorage fs = openFileStorageForReading(path);

  // FileNode accessors may throw on odd content too; everything a reader throws is about this file.
  try {
    const StorageReader reader(fs, file);
    const int width = reader.positiveInt("image_Width");
    const int height = reader.positiveInt("image_Height");
    StereoRig rig;
    rig.left = readCamera(reader, "M1", "D1", width, height);
    rig.right = readCamera(reader, "M2", "D2", width, height);
    const Eigen::Matrix3d R =
        detail::rotationFromMatrix(reader.matrix("R", 3, 3), "R.data", reader.errorAt());
    const Eigen::VectorXd T = reader.vector("T");
    if (T.size() != 3)
      throw reader.errorAt()("T", fmt::format("expected 3 numbers, got {}", T.size()));
    if (!(T.norm() > 0.0)) throw reader.errorAt()("T", "baseline is 0");
    rig.T_right_left.linear() = R;
    rig.T_right_left.translation() = T * metres_per_unit;
    rig.validate();
    return rig;
  } catch (const cv::Exception& e) {
    throw Error::inFile(file, "", fmt::format("unreadable content: {}", describeCvError(e, file)));
  }
}

void writeOpenCvStereoCalibration(const std::filesystem::path& path, const StereoRig& rig,
                                  double metres_per_unit) {
  requireUnit(metres_per_unit);
  rig.validate();
  rig.requireSameImageSize("an OpenCV stereo file");
  const std::string file = path.string();
  const std::string ext = lowerExtension(path);
  if (ext != ".xml" && ext != ".yml" && ext != ".yaml")
    throw Error::inFile(file, "", "unknown extension: use .xml, .yml or .yaml");

  const auto toCv = [](const Eigen::MatrixXd& M) {
    cv::Mat m;
    cv::eigen2cv(M, m);
    return m;
  };
  try {
    cv::FileStorage fs(file, cv::FileStorage::WRITE);
    if (!fs.isOpened()) throw Error::inFile(file, "", "cannot open file for writing");
    fs << "image_Width" << rig.left.width;
    fs << "image_Height" << rig.left.height;
    fs << "M1" << toCv(rig.left.K.matrix());
    fs << "D1" << toCv(detail::coefficientsToWrite(rig.left.D));
    fs << "M2" << toCv(rig.right.K.matrix());
    fs << "D2" << toCv(detail::coefficientsToWrite(rig.right.D));
    fs << "R" << toCv(rig.T_right_left.linear());
    fs << "T" << toCv(rig.T_right_left.translation() / metres_per_unit);
    fs.release();
  } catch (const cv::Exception& e) {
    throw Error::inFile(file, "", fmt::format("cannot write: {}", describeCvError(e, file)));
  }
}

}  // namespace sarpd::camera
