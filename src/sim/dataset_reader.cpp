#include <algorithm>
#include <fstream>
#include <sstream>
#include <system_error>
#include <utility>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/common/inside_folder.hpp>
#include <sarpd/common/json_fields.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/sim/dataset.hpp>
#include <sarpd/sim/dvrk_instrument.hpp>
#include <sarpd/sim/kinematic_errors_json.hpp>
#include <sarpd/sim/peg_transfer_setup.hpp>
#include <sarpd/sim/scenario.hpp>
#include <sarpd/sim/world_look_json.hpp>

namespace sarpd::sim {

namespace {

namespace fs = std::filesystem;
using namespace json_fields;

json readJson(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error::inFile(file.string(), "", "cannot open (missing or unreadable)");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return json::parse(text.str());
  } catch (const json::exception& e) {
    throw Error::inFile(file.string(), "", fmt::format("not valid JSON: {}", e.what()));
  }
}

/// A file the index names: relative, inside the dataset folder (relativePathInside), present.
fs::path fileInside(const fs::path& dir, const json& j, const Place& at) {
  const fs::path file = dir / relativePathInside(dir, string(j, at), at.file, at.field);
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw Error::inFile(file.string(), "",
                        fmt::format("missing (named by {} in {})", at.field,
                                    fs::path(at.file).filename().string()));
  return file;
}

std::vector<kinematics::PsmJoints> jointsPerArm(const json& j, const Place& at, std::size_t arms) {
  std::vector<kinematics::PsmJoints> out;
  (void)array(j, at, arms);
  for (std::size_t a = 0; a < arms; ++a)
    out.push_back(joints(j[a], at[a]));
  return out;
}

std::vector<double> numbersPerArm(const json& j, const Place& at, std::size_t arms) {
  std::vector<double> out;
  (void)array(j, at, arms);
  for (std::size_t a = 0; a < arms; ++a)
    out.push_back(finiteNumber(j[a], at[a]));
  return out;
}

/// robot.json's entry of one frame.
DatasetFrame robotFrame(const fs::path& dir, const json& j, const Place& at, std::size_t arms) {
  DatasetFrame f;
  f.stamp = stamp(member(j, "stamp_ns", at), at / "stamp_ns");
  f.index = unsignedInteger(member(j, "index", at), at / "index");
  f.left = fileInside(dir, member(j, "left", at), at / "left");
  f.right = fileInside(dir, member(j, "right", at), at / "right");
  f.q = jointsPerArm(member(j, "q", at), at / "q", arms);
  f.jaw = numbersPerArm(member(j, "jaw", at), at / "jaw", arms);
  if (j.contains("q_setpoint"))
    f.q_setpoint = jointsPerArm(j["q_setpoint"], at / "q_setpoint", arms);
  return f;
}

/// ground_truth.json's entry of the same frame.
void truthFrame(const fs::path& dir, const json& j, const Place& at, std::size_t arms,
                std::size_t rings, DatasetFrame& f) {
  const TimeNs t = stamp(member(j, "stamp_ns", at), at / "stamp_ns");
  if (t != f.stamp)
    throw Error::inFile(
        at.file, at.field + ".stamp_ns",
        fmt::format("{} differs from robot.json's stamp {} of the same frame", t, f.stamp));
  f.q_true = jointsPerArm(member(j, "q", at), at / "q", arms);
  f.jaw_true = numbersPerArm(member(j, "jaw", at), at / "jaw", arms);
  const json& ring_poses = array(member(j, "T_cam_ring", at), at / "T_cam_ring", rings);
  for (std::size_t r = 0; r < rings; ++r)
    f.T_cam_ring.push_back(pose(ring_poses[r], (at / "T_cam_ring")[r]));
  f.tool_masks = fileInside(dir, member(j, "tool_masks", at), at / "tool_masks");
}

teleop::SlaveTarget target(const json& j, const Place& at, TimeNs t) {
  teleop::SlaveTarget out;
  out.stamp = t;
  out.T_base_tip = pose(member(j, "T_base_tip", at), at / "T_base_tip");
  out.jaw = finiteNumber(member(j, "jaw", at), at / "jaw");
  return out;
}

teleop::MasterSample masterSample(const json& j, const Place& at, TimeNs t) {
  teleop::MasterSample out;
  out.stamp = t;
  out.T_display_master = pose(member(j, "T_display_master", at), at / "T_display_master");
  out.gripper = finiteNumber(member(j, "gripper", at), at / "gripper");
  out.clutch_pressed = boolean(member(j, "clutch_pressed", at), at / "clutch_pressed");
  out.operator_present = boolean(member(j, "operator_present", at), at / "operator_present");
  return out;
}

cv::Mat readImage(const fs::path& file, int flags, const cv::Size& size) {
  cv::Mat image;
  try {
    image = cv::imread(file.string(), flags);
  } catch (const cv::Exception& e) {
    throw Error::inFile(file.string(), "", fmt::format("unreadable image: {}", e.what()));
  }
  if (image.empty()) throw Error::inFile(file.string(), "", "missing or not a readable image");
  if (image.size() != size)
    throw Error::inFile(file.string(), "",
                        fmt::format("image is {}x{}, the rig's is {}x{}", image.cols, image.rows,
                                    size.width, size.height));
  return image;
}

/// A camera image as it was recorded: 8-bit BGR, or 8-bit grey (a mono camera's) kept grey.
cv::Mat readCameraImage(const fs::path& file, const cv::Size& size) {
  cv::Mat image = readImage(file, cv::IMREAD_ANYCOLOR, size);
  if (image.depth() != CV_8U) throw Error::inFile(file.string(), "", "image is not 8-bit");
  return image;
}

}  // namespace

Dataset readDataset(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error::inFile(dir.string(), "", "not a dataset folder (no such folder)");
  const fs::path index_file = dir / "index.json";
  const std::string index_name = index_file.string();
  if (!fs::is_regular_file(index_file, ec))
    throw Error::inFile(index_name, "", "missing: not a sarpd dataset (docs/datasets.md)");
  const json index = readJson(index_file);
  const Place top{index_name, ""};
  if (!index.is_object() || !index.contains("format") || index["format"] != kDatasetFormat)
    throw Error::inFile(index_name, "format",
                        fmt::format("expected \"{}\" (docs/datasets.md)", kDatasetFormat));
  const std::uint64_t version = unsignedInteger(member(index, "version", top), top / "version");
  if (version != static_cast<std::uint64_t>(kDatasetVersion))
    throw Error::inFile(index_name, "version",
                        fmt::format("version {} is not supported; this sarpd reads version {}",
                                    version, kDatasetVersion));

  Dataset d;
  d.dir = dir;
  d.scenario = string(member(index, "scenario", top), top / "scenario");
  const auto& names = scenarioNames();
  if (d.scenario != kRecordedScenario &&
      std::find(names.begin(), names.end(), d.scenario) == names.end())
    throw Error::inFile(index_name, "scenario", fmt::format("unknown scenario '{}'", d.scenario));
  d.seed = unsignedInteger(member(index, "seed", top), top / "seed");
  d.frame_rate_hz = finiteNumber(member(index, "frame_rate_hz", top), top / "frame_rate_hz");
  d.control_rate_hz = finiteNumber(member(index, "control_rate_hz", top), top / "control_rate_hz");
  if (d.frame_rate_hz <= 0.0 || d.frame_rate_hz > 240.0)
    throw Error::inFile(index_name, "frame_rate_hz", "must be in (0, 240]");
  if (d.control_rate_hz < 100.0 || d.control_rate_hz > 10000.0)
    throw Error::inFile(index_name, "control_rate_hz", "must be in [100, 10000]");
  d.duration = stamp(member(index, "duration_ns", top), top / "duration_ns");
  d.handeye_error_mm =
      finiteNumber(member(index, "handeye_error_mm", top), top / "handeye_error_mm");
  d.handeye_error_deg =
      finiteNumber(member(index, "handeye_error_deg", top), top / "handeye_error_deg");
  d.image_format = string(member(index, "image_format", top), top / "image_format");

  // The world: the rig, the arms, the scenario's scene.
  d.world.scenario = d.scenario;
  const fs::path rig_file = fileInside(dir, member(index, "rig", top), top / "rig");
  d.world.rig_calibrated = camera::readOpenCvStereoCalibration(rig_file, 1e-3);
  d.world.rig = d.world.rig_calibrated;  // the camera's own, unless the ground truth has it
  const json& tools = anyArray(member(index, "tools", top), top / "tools");
  if (tools.empty()) throw Error::inFile(index_name, "tools", "no arm");
  for (std::size_t a = 0; a < tools.size(); ++a) {
    const Place at = (top / "tools")[a];
    ArmSetup arm;
    arm.name = string(member(tools[a], "name", at), at / "name");
    arm.arm_model = string(member(tools[a], "arm_model", at), at / "arm_model");
    arm.tool_model = string(member(tools[a], "tool_model", at), at / "tool_model");
    try {
      (void)arm.psm();
    } catch (const Error& e) {
      throw Error::inFile(index_name, at.field, e.what());
    }
    arm.T_cam_base_calibrated =
        pose(member(tools[a], "T_cam_base_calibrated", at), at / "T_cam_base_calibrated");
    arm.q0 = joints(member(tools[a], "q0", at), at / "q0");
    arm.jaw0 = finiteNumber(member(tools[a], "jaw0", at), at / "jaw0");
    d.world.arms.push_back(arm);
  }
  const std::size_t arms = d.world.arms.size();
  if (arms > 8) throw Error::inFile(index_name, "tools", "at most 8 arms (one mask bit each)");
  if (d.scenario == "peg-transfer") {
    const PegTransferLayout layout = defaultPegTransferSetup().layout;
    d.world.scene_meshes = sceneMeshesForLayout(layout);
  }

  // Ground truth: the true hand-eyes and the static scene. A recording of a real robot (a ROS
  // bag converted, docs/ros.md) has none: index.json then names no ground_truth file, and the
  // accuracy metrics are not computed on replay.
  d.ground_truth = index.contains("ground_truth");
  const fs::path truth_file =
      d.ground_truth ? fileInside(dir, member(index, "ground_truth", top), top / "ground_truth")
                     : fs::path();
  const Place gt{truth_file.string(), ""};
  json truth;
  std::size_t ring_count = 0;
  if (d.ground_truth) {
    truth = readJson(truth_file);
    const json& true_handeyes =
        array(member(truth, "T_cam_base_true", gt), gt / "T_cam_base_true", arms);
    for (std::size_t a = 0; a < arms; ++a)
      d.world.arms[a].T_cam_base_true = pose(true_handeyes[a], (gt / "T_cam_base_true")[a]);
    if (truth.contains("rig_true"))
      d.world.rig = camera::readOpenCvStereoCalibration(
          fileInside(dir, truth["rig_true"], gt / "rig_true"), 1e-3);
    if (truth.contains("world")) {
      const Place w = gt / "world";
      d.world.kind = worldKindFromName(string(member(truth["world"], "kind", w), w / "kind"),
                                       fmt::format("{}: world.kind", truth_file.string()));
      const json& errors =
          array(member(truth["world"], "kinematic_errors", w), w / "kinematic_errors", arms);
      for (std::size_t a = 0; a < arms; ++a)
        if (!errors[a].is_null())
          d.world.arms[a].kinematic_errors =
              readKinematicErrors(errors[a], (w / "kinematic_errors")[a]);
      if (truth["world"].contains("look"))
        d.world.look = readWorldLook(truth["world"]["look"], w / "look");
      // The images are drawn already; the drawn tool only says what drew them (world.instruments).
      if (truth["world"].contains("instruments") &&
          instrumentsFromName(string(truth["world"]["instruments"], w / "instruments"),
                              fmt::format("{}: world.instruments", truth_file.string())) ==
              Instruments::kDvrkMeshes)
        for (ArmSetup& arm : d.world.arms)
          arm.drawn_tool =
              dvrkInstrumentGeometry(arm.psm().tool(), shippedDataDir() / "dvrk-model");
    }
    const json& scene = member(truth, "scene", gt);
    d.world.scene.T_cam_board =
        pose(member(scene, "T_cam_board", gt / "scene"), gt / "scene.T_cam_board");
    const json& pegs = anyArray(member(scene, "T_cam_peg", gt / "scene"), gt / "scene.T_cam_peg");
    for (std::size_t p = 0; p < pegs.size(); ++p)
      d.world.scene.T_cam_peg.push_back(pose(pegs[p], (gt / "scene.T_cam_peg")[p]));
    const json& rings =
        anyArray(member(scene, "T_cam_ring", gt / "scene"), gt / "scene.T_cam_ring");
    for (std::size_t r = 0; r < rings.size(); ++r)
      d.world.scene.T_cam_ring.push_back(pose(rings[r], (gt / "scene.T_cam_ring")[r]));
    ring_count = d.world.scene.T_cam_ring.size();
    if (scene.contains("tissue_fold")) {
      // A fold of tissue over the board (tissue_fold.hpp): its shape, on the board.
      const json& fold = scene["tissue_fold"];
      const Place f = gt / "scene.tissue_fold";
      TissueFoldShape shape;
      shape.centre_x_m = finiteNumber(member(fold, "centre_x_m", f), f / "centre_x_m");
      shape.centre_y_m = finiteNumber(member(fold, "centre_y_m", f), f / "centre_y_m");
      shape.width_m = finiteNumber(member(fold, "width_m", f), f / "width_m");
      shape.length_m = finiteNumber(member(fold, "length_m", f), f / "length_m");
      shape.height_m = finiteNumber(member(fold, "height_m", f), f / "height_m");
      shape.yaw_rad = finiteNumber(member(fold, "yaw_rad", f), f / "yaw_rad");
      shape.segments = static_cast<int>(finiteNumber(member(fold, "segments", f), f / "segments"));
      try {
        d.world.scene_meshes.fold = tissueFoldMesh(shape);
      } catch (const Error& e) {
        throw Error::inFile(truth_file.string(), "scene.tissue_fold", e.what());
      }
      d.world.tissue_fold = shape;
      d.world.scene.T_cam_fold = {d.world.scene.T_cam_board * boardFromFold(shape)};
    }
  } else {
    if (d.scenario != kRecordedScenario)
      throw Error::inFile(index_name, "ground_truth",
                          fmt::format("missing: only a \"{}\" dataset may have no ground truth, "
                                      "this one is \"{}\"",
                                      kRecordedScenario, d.scenario));
    // Not known. Nothing reads it: no frame has a truth to compare with.
    for (ArmSetup& arm : d.world.arms)
      arm.T_cam_base_true = arm.T_cam_base_calibrated;
  }

  // The frames: robot.json and ground_truth.json side by side.
  const fs::path robot_file = fileInside(dir, member(index, "robot", top), top / "robot");
  const json robot = readJson(robot_file);
  const Place rb{robot_file.string(), ""};
  d.rest = robotFrame(dir, member(robot, "rest", rb), rb / "rest", arms);
  if (d.ground_truth)
    truthFrame(dir, member(truth, "rest", gt), gt / "rest", arms, ring_count, d.rest);
  const json& frames = anyArray(member(robot, "frames", rb), rb / "frames");
  if (frames.empty()) throw Error::inFile(robot_file.string(), "frames", "no frame");
  const json no_frames = json::array();
  const json& truth_frames =
      d.ground_truth ? anyArray(member(truth, "frames", gt), gt / "frames") : no_frames;
  if (d.ground_truth && truth_frames.size() != frames.size())
    throw Error::inFile(
        truth_file.string(), "frames",
        fmt::format("{} frames, robot.json has {}", truth_frames.size(), frames.size()));
  const std::uint64_t frame_count =
      unsignedInteger(member(index, "frame_count", top), top / "frame_count");
  if (frame_count != frames.size())
    throw Error::inFile(
        index_name, "frame_count",
        fmt::format("{}, but robot.json has {} frames", frame_count, frames.size()));
  for (std::size_t i = 0; i < frames.size(); ++i) {
    DatasetFrame f = robotFrame(dir, frames[i], (rb / "frames")[i], arms);
    if (d.ground_truth) truthFrame(dir, truth_frames[i], (gt / "frames")[i], arms, ring_count, f);
    if (!d.frames.empty() && f.stamp <= d.frames.back().stamp)
      throw Error::inFile(robot_file.string(), fmt::format("frames[{}].stamp_ns", i),
                          "stamps must increase");
    d.frames.push_back(std::move(f));
  }

  // The commands.
  const fs::path commands_file = fileInside(dir, member(index, "commands", top), top / "commands");
  const json commands = readJson(commands_file);
  const Place cm{commands_file.string(), ""};
  const json& list = anyArray(member(commands, "commands", cm), cm / "commands");
  if (list.empty()) throw Error::inFile(commands_file.string(), "commands", "no command");
  const std::uint64_t command_count =
      unsignedInteger(member(index, "command_count", top), top / "command_count");
  if (command_count != list.size())
    throw Error::inFile(index_name, "command_count",
                        fmt::format("{}, but commands.json has {}", command_count, list.size()));
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Place at = (cm / "commands")[i];
    ConsoleCommand c;
    c.stamp = stamp(member(list[i], "stamp_ns", at), at / "stamp_ns");
    if (!d.commands.empty() && c.stamp <= d.commands.back().stamp)
      throw Error::inFile(at.file, at.field + ".stamp_ns", "stamps must increase");
    const json& targets = array(member(list[i], "targets", at), at / "targets", arms);
    for (std::size_t a = 0; a < arms; ++a)
      c.targets.push_back(target(targets[a], (at / "targets")[a], c.stamp));
    const json& master = anyArray(member(list[i], "master", at), at / "master");
    if (!master.empty()) {
      (void)array(master, at / "master", arms);
      for (std::size_t a = 0; a < arms; ++a)
        c.master.push_back(masterSample(master[a], (at / "master")[a], c.stamp));
    }
    d.commands.push_back(std::move(c));
  }
  return d;
}

RobotFrame loadFrame(const Dataset& dataset, const DatasetFrame& frame) {
  const cv::Size size(dataset.world.rig.left.width, dataset.world.rig.left.height);
  RobotFrame out;
  out.index = frame.index;
  out.stamp = frame.stamp;
  out.left = readCameraImage(frame.left, size);
  out.right = readCameraImage(
      frame.right, cv::Size(dataset.world.rig.right.width, dataset.world.rig.right.height));
  if (out.left.type() != out.right.type())
    throw Error::inFile(frame.right.string(), "",
                        "the right image is not of the left one's type (grey and colour mixed)");
  out.q = frame.q;
  out.jaw = frame.jaw;
  out.q_setpoint = frame.q_setpoint;
  if (!dataset.ground_truth) return out;  // FrameTruth stays empty: nothing is scored
  // Ground truth: the silhouettes (bit a of the mask = arm a), the tips and the scene.
  const cv::Mat bits = readImage(frame.tool_masks, cv::IMREAD_UNCHANGED, size);
  if (bits.type() != CV_8UC1)
    throw Error::inFile(frame.tool_masks.string(), "", "expected an 8-bit grey PNG");
  out.truth.q = frame.q_true;
  out.truth.jaw = frame.jaw_true;
  out.truth.scene = dataset.world.scene;
  out.truth.scene.frame_index = frame.index;
  out.truth.scene.T_cam_ring = frame.T_cam_ring;
  for (std::size_t a = 0; a < dataset.world.arms.size(); ++a) {
    const ArmSetup& arm = dataset.world.arms[a];
    cv::Mat mask;
    cv::compare(bits & cv::Scalar(1 << a), 0, mask, cv::CMP_NE);  // 255 where the bit is set
    out.truth.tool_masks_left.push_back(mask);
    ToolSceneState tool;
    tool.fk = arm.truePsm().fk(frame.q_true[a], frame.jaw_true[a]);
    tool.T_cam_base = arm.T_cam_base_true;
    out.truth.p_tip_cam.push_back((arm.T_cam_base_true * tool.fk.T_base_tip()).translation());
    out.truth.scene.tools.push_back(tool);
  }
  return out;
}

}  // namespace sarpd::sim
