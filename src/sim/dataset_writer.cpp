#include <algorithm>
#include <cmath>
#include <fstream>
#include <system_error>
#include <utility>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/common/json_fields.hpp>
#include <sarpd/sim/dataset.hpp>
#include <sarpd/sim/kinematic_errors_json.hpp>
#include <sarpd/sim/report.hpp>
#include <sarpd/sim/world_look_json.hpp>

namespace sarpd::sim {

namespace {

namespace fs = std::filesystem;
using namespace json_fields;

fs::path partialFolder(const fs::path& out) {
  fs::path p = out;
  p += ".partial";
  return p;
}

void writeImage(const fs::path& file, const cv::Mat& image, const std::vector<int>& params) {
  bool ok = false;
  try {
    ok = cv::imwrite(file.string(), image, params);
  } catch (const cv::Exception& e) {
    throw Error::inFile(file.string(), "", fmt::format("cannot write the image: {}", e.what()));
  }
  if (!ok) throw Error::inFile(file.string(), "", "cannot write the image");
}

std::uintmax_t sizeOf(const fs::path& file) {
  std::error_code ec;
  const std::uintmax_t n = fs::file_size(file, ec);
  return ec ? 0 : n;
}

json robotEntry(const DatasetFrame& f, const fs::path& dir) {
  json j;
  j["stamp_ns"] = f.stamp;
  j["index"] = f.index;
  j["left"] = f.left.lexically_relative(dir).generic_string();
  j["right"] = f.right.lexically_relative(dir).generic_string();
  j["q"] = json::array();
  for (const auto& q : f.q)
    j["q"].push_back(fromJoints(q));
  j["jaw"] = f.jaw;
  if (!f.q_setpoint.empty()) {
    j["q_setpoint"] = json::array();
    for (const auto& q : f.q_setpoint)
      j["q_setpoint"].push_back(fromJoints(q));
  }
  return j;
}

json truthEntry(const DatasetFrame& f, const fs::path& dir) {
  json j;
  j["stamp_ns"] = f.stamp;
  j["q"] = json::array();
  for (const auto& q : f.q_true)
    j["q"].push_back(fromJoints(q));
  j["jaw"] = f.jaw_true;
  j["T_cam_ring"] = json::array();
  for (const Pose& T : f.T_cam_ring)
    j["T_cam_ring"].push_back(fromPose(T));
  j["tool_masks"] = f.tool_masks.lexically_relative(dir).generic_string();
  return j;
}

}  // namespace

void DatasetWriterOptions::validate() const {
  if (image_format != "png" && image_format != "jpg")
    throw Error::inOptions("DatasetWriterOptions", "image_format",
                           fmt::format("must be png or jpg, got '{}'", image_format));
  if (jpeg_quality < 1 || jpeg_quality > 100)
    throw Error::inOptions("DatasetWriterOptions", "jpeg_quality",
                           fmt::format("must be in [1, 100], got {}", jpeg_quality));
  if (png_compression < 0 || png_compression > 9)
    throw Error::inOptions("DatasetWriterOptions", "png_compression",
                           fmt::format("must be in [0, 9], got {}", png_compression));
}

DatasetWriter::DatasetWriter(fs::path out, DatasetInfo info, const WorldSetup& world,
                             DatasetWriterOptions options)
    : out_(std::move(out)),
      partial_(partialFolder(out_)),
      info_(std::move(info)),
      world_(world),
      options_(std::move(options)) {
  options_.validate();
  if (!info_.ground_truth && info_.scenario != kRecordedScenario)
    throw Error(fmt::format(
        "DatasetWriter: only a \"{}\" dataset may have no ground truth, this one is \"{}\"",
        kRecordedScenario, info_.scenario));
  if (world_.arms.empty() || world_.arms.size() > 8)
    throw Error(fmt::format("DatasetWriter: {} arms; a dataset has 1 to 8", world_.arms.size()));
  std::error_code ec;
  if (fs::exists(out_, ec) && !(fs::is_directory(out_, ec) && fs::is_empty(out_, ec)))
    throw Error::inFile(out_.string(), "",
                        "already exists and is not an empty folder; choose another --out");
  fs::remove_all(partial_, ec);  // a partial folder is an earlier run that did not finish
  fs::create_directories(partial_ / "frames", ec);
  if (!ec && info_.ground_truth) fs::create_directories(partial_ / "truth", ec);
  if (ec)
    throw Error::inFile(partial_.string(), "",
                        fmt::format("cannot create the folder: {}", ec.message()));
  // What the console knows of the endoscope; the camera's own, when it differs, is ground truth.
  camera::writeOpenCvStereoCalibration(partial_ / "rig.xml", world_.rig_calibrated, 1e-3);
  if (info_.ground_truth && !(world_.rig == world_.rig_calibrated))
    camera::writeOpenCvStereoCalibration(partial_ / "truth" / "rig_true.xml", world_.rig, 1e-3);
}

DatasetWriter::~DatasetWriter() {
  if (finished_) return;
  std::error_code ignored;
  fs::remove_all(partial_, ignored);
}

void DatasetWriter::addCommand(const ConsoleCommand& command) {
  commands_.push_back(command);
}

DatasetFrame DatasetWriter::writeFrame(const RobotFrame& frame, const std::string& name) {
  const std::size_t arms = world_.arms.size();
  if (frame.q.size() != arms || frame.jaw.size() != arms ||
      (!frame.q_setpoint.empty() && frame.q_setpoint.size() != arms) ||
      (info_.ground_truth &&
       (frame.truth.tool_masks_left.size() != arms || frame.truth.scene.tools.size() != arms)))
    throw Error(fmt::format("DatasetWriter: frame {} does not have {} arms", frame.index, arms));
  DatasetFrame f;
  f.stamp = frame.stamp;
  f.index = frame.index;
  f.q = frame.q;
  f.jaw = frame.jaw;
  f.q_setpoint = frame.q_setpoint;
  const std::string ext = options_.image_format == "jpg" ? ".jpg" : ".png";
  f.left = partial_ / "frames" / (name + "_left" + ext);
  f.right = partial_ / "frames" / (name + "_right" + ext);
  const std::vector<int> params =
      options_.image_format == "jpg"
          ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, options_.jpeg_quality}
          : std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, options_.png_compression};
  writeImage(f.left, frame.left, params);
  writeImage(f.right, frame.right, params);
  image_bytes_ += sizeOf(f.left) + sizeOf(f.right);
  if (!info_.ground_truth) return f;
  // One grey PNG for all silhouettes: bit a set where arm a is visible (lossless, small).
  cv::Mat bits(frame.left.size(), CV_8UC1, cv::Scalar(0));
  for (std::size_t a = 0; a < arms; ++a) {
    cv::Mat bit;
    cv::bitwise_and(frame.truth.tool_masks_left[a], cv::Scalar(1 << a), bit);
    cv::bitwise_or(bits, bit, bits);
  }
  f.tool_masks = partial_ / "truth" / (name + "_tools.png");
  writeImage(f.tool_masks, bits, {cv::IMWRITE_PNG_COMPRESSION, 3});
  image_bytes_ += sizeOf(f.tool_masks);
  f.q_true = frame.truth.q;
  f.jaw_true = frame.truth.jaw;
  f.T_cam_ring = frame.truth.scene.T_cam_ring;
  return f;
}

void DatasetWriter::addRestFrame(const RobotFrame& frame) {
  if (rest_ || !frames_.empty())
    throw Error("DatasetWriter: the rest frame comes once, before the first frame");
  rest_ = writeFrame(frame, "rest");
}

void DatasetWriter::addFrame(const RobotFrame& frame) {
  if (!rest_) throw Error("DatasetWriter: the rest frame must come first");
  frames_.push_back(writeFrame(frame, fmt::format("{:06d}", frames_.size())));
}

fs::path DatasetWriter::finish(TimeNs duration) {
  if (finished_) throw Error("DatasetWriter: finish() called twice");
  if (!rest_ || frames_.empty() || commands_.empty())
    throw Error("DatasetWriter: a dataset needs the rest frame, frames and commands");
  const std::size_t arms = world_.arms.size();

  json robot;
  robot["rest"] = robotEntry(*rest_, partial_);
  robot["frames"] = json::array();
  for (const DatasetFrame& f : frames_)
    robot["frames"].push_back(robotEntry(f, partial_));

  json truth;  // ground_truth.json, when the dataset has one
  if (info_.ground_truth) {
    truth["T_cam_base_true"] = json::array();
    for (const ArmSetup& arm : world_.arms)
      truth["T_cam_base_true"].push_back(fromPose(arm.T_cam_base_true));
    if (!(world_.rig == world_.rig_calibrated)) truth["rig_true"] = "truth/rig_true.xml";
    // The realistic world's robot: its kind, and each arm's kinematic errors (null: none).
    if (world_.kind != WorldKind::kNominal) {
      truth["world"]["kind"] = std::string(toString(world_.kind));
      truth["world"]["kinematic_errors"] = json::array();
      for (const ArmSetup& arm : world_.arms)
        truth["world"]["kinematic_errors"].push_back(
            arm.kinematic_errors ? kinematicErrorsJson(*arm.kinematic_errors) : json(nullptr));
      if (world_.look) truth["world"]["look"] = worldLookJson(*world_.look);
      truth["world"]["instruments"] = std::string(toString(world_.instruments()));
    }
    truth["scene"]["T_cam_board"] = fromPose(world_.scene.T_cam_board);
    truth["scene"]["T_cam_peg"] = json::array();
    for (const Pose& T : world_.scene.T_cam_peg)
      truth["scene"]["T_cam_peg"].push_back(fromPose(T));
    if (world_.tissue_fold) {
      const TissueFoldShape& f = *world_.tissue_fold;
      truth["scene"]["tissue_fold"] = {{"centre_x_m", f.centre_x_m}, {"centre_y_m", f.centre_y_m},
                                       {"width_m", f.width_m},       {"length_m", f.length_m},
                                       {"height_m", f.height_m},     {"yaw_rad", f.yaw_rad},
                                       {"segments", f.segments}};
    }
    truth["scene"]["T_cam_ring"] = json::array();
    for (const Pose& T : world_.scene.T_cam_ring)
      truth["scene"]["T_cam_ring"].push_back(fromPose(T));
    truth["rest"] = truthEntry(*rest_, partial_);
    truth["frames"] = json::array();
    for (const DatasetFrame& f : frames_)
      truth["frames"].push_back(truthEntry(f, partial_));
  }

  json commands;
  commands["commands"] = json::array();
  for (const ConsoleCommand& c : commands_) {
    if (c.targets.size() != arms || (!c.master.empty() && c.master.size() != arms))
      throw Error(
          fmt::format("DatasetWriter: the command at {} ns does not have {} arms", c.stamp, arms));
    json j;
    j["stamp_ns"] = c.stamp;
    j["targets"] = json::array();
    for (const teleop::SlaveTarget& t : c.targets)
      j["targets"].push_back({{"T_base_tip", fromPose(t.T_base_tip)}, {"jaw", t.jaw}});
    j["master"] = json::array();
    for (const teleop::MasterSample& m : c.master)
      j["master"].push_back({{"T_display_master", fromPose(m.T_display_master)},
                             {"gripper", m.gripper},
                             {"clutch_pressed", m.clutch_pressed},
                             {"operator_present", m.operator_present}});
    commands["commands"].push_back(std::move(j));
  }

  json index;
  index["format"] = kDatasetFormat;
  index["version"] = kDatasetVersion;
  index["scenario"] = info_.scenario;
  index["seed"] = info_.seed;
  index["frame_rate_hz"] = info_.frame_rate_hz;
  index["control_rate_hz"] = info_.control_rate_hz;
  index["duration_ns"] = duration;
  index["handeye_error_mm"] = info_.handeye_error_mm;
  index["handeye_error_deg"] = info_.handeye_error_deg;
  index["image_format"] = options_.image_format;
  index["rig"] = "rig.xml";
  index["robot"] = "robot.json";
  index["commands"] = "commands.json";
  if (info_.ground_truth) index["ground_truth"] = "ground_truth.json";
  index["frame_count"] = frames_.size();
  index["command_count"] = commands_.size();
  index["tools"] = json::array();
  for (const ArmSetup& arm : world_.arms)
    index["tools"].push_back({{"name", arm.name},
                              {"arm_model", arm.arm_model},
                              {"tool_model", arm.tool_model},
                              {"T_cam_base_calibrated", fromPose(arm.T_cam_base_calibrated)},
                              {"q0", fromJoints(arm.q0)},
                              {"jaw0", arm.jaw0}});

  // The index last: a folder without it is not a dataset. Then the folder takes its name.
  writeTextFileAtomically(partial_ / "robot.json", robot.dump() + "\n");
  if (info_.ground_truth)
    writeTextFileAtomically(partial_ / "ground_truth.json", truth.dump() + "\n");
  writeTextFileAtomically(partial_ / "commands.json", commands.dump() + "\n");
  writeTextFileAtomically(partial_ / "index.json", index.dump(2) + "\n");
  std::error_code ec;
  if (fs::is_directory(out_, ec)) fs::remove(out_, ec);  // empty (checked at construction)
  fs::rename(partial_, out_, ec);
  if (ec)
    throw Error::inFile(
        out_.string(), "",
        fmt::format("cannot rename {} into place: {}", partial_.string(), ec.message()));
  finished_ = true;
  return out_;
}

}  // namespace sarpd::sim
