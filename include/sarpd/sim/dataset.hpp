#pragma once

// Datasets (docs/datasets.md): what the robot side of a run produced, with the ground truth, so
// that `sarpd replay` can run the console side on it later. A dataset is a folder:
//
//   index.json          format name and version, the run's settings, the arms, the other files
//   rig.xml             the stereo rig (OpenCV FileStorage, T in mm: what sarpd reads elsewhere)
//   robot.json          per camera frame: stamp, image files, measured joints and jaws
//   commands.json       per master sample: the slave targets sent, the master samples (if any)
//   ground_truth.json   true hand-eyes, per frame true joints and jaws, ring poses, mask files
//                       (absent from a "recorded" dataset: a real robot's, e.g. a converted bag)
//   frames/             stereo images, frames/<index>_left.png ... (or .jpg)
//   truth/              visible tool silhouettes, one PNG per frame, bit i = tool i
//
// The robot side is recorded WITHOUT delay: the frame stamped t shows every command stamped up
// to t executed. `sarpd replay` applies the delay: the frame recorded at t is what the robot
// shows at t + d/2. The "rest" frame is the robot before any command arrived (shown during the
// first d/2).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/sim/command_source.hpp>
#include <sarpd/sim/robot_side.hpp>
#include <sarpd/sim/world_setup.hpp>

namespace sarpd::sim {

inline constexpr const char* kDatasetFormat = "sarpd-dataset";
inline constexpr int kDatasetVersion = 1;
/// The scenario of a dataset recorded on a real robot (or converted from a ROS bag, docs/ros.md):
/// no scene meshes and no ground truth; replay computes no accuracy metric on it.
inline constexpr const char* kRecordedScenario = "recorded";

/// One recorded camera frame; file paths are absolute (resolved inside the dataset folder).
struct DatasetFrame {
  TimeNs stamp = 0;
  std::uint64_t index = 0;
  std::filesystem::path left, right, tool_masks;
  std::vector<kinematics::PsmJoints> q;  ///< measured, per arm
  std::vector<double> jaw;
  /// The joints the controllers drove to (dVRK's setpoint_js), per arm; empty when not recorded.
  std::vector<kinematics::PsmJoints> q_setpoint;
  std::vector<kinematics::PsmJoints> q_true;  ///< ground truth, per arm
  std::vector<double> jaw_true;
  std::vector<Pose> T_cam_ring;  ///< ground truth, per ring
};

struct Dataset {
  std::filesystem::path dir;
  std::string scenario;
  std::uint64_t seed = 0;
  double frame_rate_hz = 30.0;
  double control_rate_hz = 100.0;
  TimeNs duration = 0;
  double handeye_error_mm = 0.0;
  double handeye_error_deg = 0.0;
  std::string image_format = "png";
  /// false for a kRecordedScenario dataset without ground_truth.json: the frames' truth fields
  /// are empty, each arm's T_cam_base_true is its calibrated one, and loadFrame leaves
  /// RobotFrame::truth empty.
  bool ground_truth = true;
  WorldSetup world;  ///< arms with both hand-eyes, the rig, the scenario's scene
  DatasetFrame rest;
  std::vector<DatasetFrame> frames;  ///< by stamp
  std::vector<ConsoleCommand> commands;
};

/// Reads and checks a dataset: the format and version, every number finite, every pose a rigid
/// transform, counts that agree (arms, frames, rings), stamps increasing, every file named inside
/// the folder and present. Throws sarpd::Error naming the file (and the field) otherwise.
/// The images are read later, frame by frame (loadFrame).
[[nodiscard]] Dataset readDataset(const std::filesystem::path& dir);

/// The frame's images and ground truth as the robot side gives them (sarpd::Error naming the
/// file when an image is missing, unreadable or of the wrong size).
[[nodiscard]] RobotFrame loadFrame(const Dataset& dataset, const DatasetFrame& frame);

struct DatasetWriterOptions {
  std::string image_format = "png";  ///< "png" (lossless, default) or "jpg"
  int jpeg_quality = 95;             ///< 1..100, for "jpg"
  int png_compression = 1;           ///< 0..9: 1 is fast and the noise does not compress anyway

  void validate() const;
};

/// Header values of the dataset (index.json).
struct DatasetInfo {
  std::string scenario;
  std::uint64_t seed = 0;
  double frame_rate_hz = 30.0;
  double control_rate_hz = 100.0;
  double handeye_error_mm = 0.0;
  double handeye_error_deg = 0.0;
  /// false: no ground_truth.json and no truth/ folder (scenario must be kRecordedScenario); the
  /// frames' FrameTruth is not read.
  bool ground_truth = true;
};

/// Writes a dataset into "<out>.partial/" and renames it to `out` in finish(), so that a folder
/// named `out` is always complete; the partial folder is removed when finish() is not reached.
/// `out` must not exist or be an empty folder (sarpd::Error otherwise, before anything is written).
class DatasetWriter {
 public:
  DatasetWriter(std::filesystem::path out, DatasetInfo info, const WorldSetup& world,
                DatasetWriterOptions options = {});
  ~DatasetWriter();
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  void addCommand(const ConsoleCommand& command);
  /// The robot before any command (exactly once, before the first addFrame).
  void addRestFrame(const RobotFrame& frame);
  void addFrame(const RobotFrame& frame);
  /// Writes the JSON files (index.json last) and renames the folder; returns `out`.
  std::filesystem::path finish(TimeNs duration);

  /// Bytes of image data written so far.
  [[nodiscard]] std::uintmax_t imageBytes() const { return image_bytes_; }

 private:
  std::filesystem::path out_;
  std::filesystem::path partial_;
  DatasetInfo info_;
  WorldSetup world_;
  DatasetWriterOptions options_;
  std::vector<ConsoleCommand> commands_;
  std::vector<DatasetFrame> frames_;
  std::optional<DatasetFrame> rest_;
  std::uintmax_t image_bytes_ = 0;
  bool finished_ = false;

  DatasetFrame writeFrame(const RobotFrame& frame, const std::string& name);
};

}  // namespace sarpd::sim
