#include <cmath>
#include <optional>
#include <string>
#include <system_error>

#include <Eigen/Core>
#include <fmt/format.h>
#include <opencv2/core.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/common/file_storage.hpp>
#include <sarpd/geometry/so3.hpp>
#include <sarpd/sim/davinci_recording.hpp>

namespace sarpd::sim {
namespace {

constexpr double kMetresPerMm = 1e-3;

std::optional<double> number(const cv::FileNode& node) {
  if (node.isInt()) return static_cast<double>(static_cast<int>(node));
  if (node.isReal()) return static_cast<double>(node);
  return std::nullopt;
}

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[nodiscard]] Error error(const std::string& field, const std::string& problem) const {
    return Error::inFile(file_, field, problem);
  }

  /// A 4x4 opencv-matrix in millimetres -> a pose in metres.
  [[nodiscard]] Pose pose(const cv::FileNode& node, const std::string& field) const {
    if (node.empty()) throw error(field, "missing");
    if (!node.isMap()) throw error(field, "expected an opencv-matrix with rows, cols, dt and data");
    const int rows = dimension(node["rows"], field + ".rows");
    const int cols = dimension(node["cols"], field + ".cols");
    if (rows != 4 || cols != 4)
      throw error(field, fmt::format("expected a 4x4 matrix, got {}x{}", rows, cols));
    const cv::FileNode data = node["data"];
    const std::string data_field = field + ".data";
    if (data.empty()) throw error(data_field, "missing");
    if (!data.isSeq() || data.size() != 16)
      throw error(data_field,
                  fmt::format("expected 16 numbers, got {}", data.isSeq() ? data.size() : 1));
    Eigen::Matrix4d M;
    for (int i = 0; i < 16; ++i) {
      const std::optional<double> v = number(data[i]);
      if (!v || !std::isfinite(*v))
        throw error(fmt::format("{}[{}]", data_field, i), "expected a finite number");
      M(i / 4, i % 4) = *v;
    }
    if (!M.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-9))
      throw error(data_field, "the last row must be 0 0 0 1");
    const geometry::Mat3 R = M.topLeftCorner<3, 3>();
    // The files print 17 digits; 1e-6 leaves room for the recording's own rounding.
    if (!geometry::isRotation(R, 1e-6))
      throw error(data_field, "the upper-left 3x3 block is not a rotation matrix");
    Pose T = Pose::Identity();
    T.linear() = geometry::so3Orthonormalize(R);
    T.translation() = kMetresPerMm * M.topRightCorner<3, 1>();
    return T;
  }

  [[nodiscard]] std::vector<Pose> poses(const cv::FileStorage& fs, const char* key) const {
    const cv::FileNode node = fs[key];
    if (node.empty()) throw error(key, "missing");
    if (!node.isSeq()) throw error(key, "expected a sequence of 4x4 opencv-matrix poses");
    std::vector<Pose> out;
    out.reserve(node.size());
    for (int i = 0; i < static_cast<int>(node.size()); ++i)
      out.push_back(pose(node[i], fmt::format("{}[{}]", key, i)));
    return out;
  }

  [[nodiscard]] std::vector<double> numbers(const cv::FileStorage& fs, const char* key) const {
    const cv::FileNode node = fs[key];
    if (node.empty()) throw error(key, "missing");
    if (!node.isSeq()) throw error(key, "expected a sequence of numbers");
    std::vector<double> out;
    out.reserve(node.size());
    for (int i = 0; i < static_cast<int>(node.size()); ++i) {
      const std::optional<double> v = number(node[i]);
      if (!v || !std::isfinite(*v))
        throw error(fmt::format("{}[{}]", key, i), "expected a finite number");
      out.push_back(*v);
    }
    return out;
  }

  [[nodiscard]] int count(const cv::FileStorage& fs, const char* key) const {
    const cv::FileNode node = fs[key];
    if (node.empty()) throw error(key, "missing");
    if (!node.isInt() || static_cast<int>(node) <= 0)
      throw error(key, "expected a positive integer");
    return static_cast<int>(node);
  }

 private:
  [[nodiscard]] int dimension(const cv::FileNode& node, const std::string& field) const {
    if (node.empty()) throw error(field, "missing");
    if (!node.isInt()) throw error(field, "expected an integer");
    return static_cast<int>(node);
  }

  std::string file_;
};

}  // namespace

DavinciRecording readDavinciRecording(const std::filesystem::path& kinematics_file,
                                      const std::filesystem::path& handeye_file,
                                      std::string_view arm_key) {
  if (arm_key != "psm1" && arm_key != "psm2")
    throw Error::inFile(handeye_file.string(), fmt::format("bHc_{}", arm_key),
                        "unknown arm key: expected psm1 or psm2");
  DavinciRecording rec;
  rec.arm_key = std::string(arm_key);
  {
    const cv::FileStorage fs = openFileStorageForReading(kinematics_file);
    const Reader reader(kinematics_file.string());
    try {
      const int frames = reader.count(fs, "frame_count");
      rec.T_base_tip = reader.poses(fs, "bHe_poses");
      rec.T_base_J4 = reader.poses(fs, "J4_poses");
      rec.T_base_J5 = reader.poses(fs, "J5_poses");
      rec.jaw = reader.numbers(fs, "jaws");
      const auto frame_count = static_cast<std::size_t>(frames);
      for (const auto& [key, n] :
           {std::pair{"bHe_poses", rec.T_base_tip.size()},
            std::pair{"J4_poses", rec.T_base_J4.size()},
            std::pair{"J5_poses", rec.T_base_J5.size()}, std::pair{"jaws", rec.jaw.size()}})
        if (n != frame_count)
          throw reader.error(
              key, fmt::format("expected frame_count = {} entries, got {}", frame_count, n));
    } catch (const cv::Exception& e) {
      throw reader.error("", fmt::format("unreadable content: {}", oneLine(e.err)));
    }
  }
  const cv::FileStorage fs = openFileStorageForReading(handeye_file);
  const Reader reader(handeye_file.string());
  const std::string key = fmt::format("bHc_{}", arm_key);
  try {
    // bHc is the left camera in the arm base (T_base_cam); the paper's hand-eye is its inverse.
    rec.T_cam_base = reader.pose(fs[key], key).inverse();
  } catch (const cv::Exception& e) {
    throw reader.error(key, fmt::format("unreadable content: {}", oneLine(e.err)));
  }
  return rec;
}

}  // namespace sarpd::sim
