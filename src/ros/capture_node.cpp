// sarpd_capture: the hand-eye captures of docs/calibration.md on a real robot. With a checkerboard
// mounted on the tool, each press of a pedal (~pedal, dVRK's /console/camera by default: pressed
// or clicked) or of Enter in the node's terminal saves the newest frame of the robot side: the
// left and right images and the arm's measured_js and jaw/measured_js taken with them. The set
// (captures.json, joints.csv, rig.xml, images/) is rewritten after each capture, so a session cut
// short still leaves a set that `sarpd calibrate handeye SET --out PSM1.yaml` reads.
//
// Parameters: ~out (a folder that does not exist or is empty), ~arm (PSM1), ~arm_model,
// ~tool_model, the rig (~stereo_calibration, or ~left_camera_info and ~right_camera_info), the
// board (~board: inner corners "COLSxROWS", ~square_m, ~board_link: the link it is mounted on,
// ~board_mount: [x, y, z, qx, qy, qz, qw] of the board in that link, as designed), ~rig (the
// video topics' prefix), ~feedback_ns, ~pedal, ~max_age_s (a frame older than this when the
// pedal is pressed is not saved: the robot side has stopped).

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <thread>
#include <unistd.h>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include <sarpd/calibration/capture_set.hpp>
#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/ros/conversions.hpp>
#include <sarpd/ros/messages.hpp>
#include <sarpd/ros/node_main.hpp>
#include <sarpd/ros/params.hpp>
#include <sarpd/ros/robot_side_inputs.hpp>

#include "console_world.hpp"

namespace {

using namespace sarpd;
using namespace sarpd::ros1;
namespace fs = std::filesystem;

constexpr const char* kNode = "sarpd_capture";

/// The set's header from the parameters: arm, models, board and its mounting.
calibration::CaptureSet captureSet(const ::ros::NodeHandle& pnh, const fs::path& out) {
  calibration::CaptureSet set;
  set.dir = out;
  set.arm_name = param<std::string>(pnh, "arm", "PSM1");
  set.arm_model = param<std::string>(pnh, "arm_model", set.arm_model);
  set.tool_model = param<std::string>(pnh, "tool_model", set.tool_model);
  (void)kinematics::Psm(kinematics::builtinArm(set.arm_model),
                        kinematics::builtinTool(set.tool_model));  // unknown models: now
  const std::string board = param<std::string>(pnh, "board", "");
  if (board.empty())
    throw Error("parameter ~board: the checkerboard's inner corners, COLSxROWS (e.g. 8x5)");
  const auto [cols, rows] = calibration::parseBoardSize(board, "parameter ~board");
  set.mount.board = {.cols = cols, .rows = rows, .square_m = param<double>(pnh, "square_m", 0.0)};
  try {
    set.mount.board.validate();
  } catch (const Error& e) {
    throw Error(fmt::format("parameters ~board, ~square_m: {}", e.what()));
  }
  const std::string link = param<std::string>(pnh, "board_link", "roll");
  const auto l = kinematics::psmLinkFromName(link);
  if (!l) throw Error(fmt::format("parameter ~board_link: no link '{}'", link));
  set.mount.link = *l;
  set.mount.T_link_board = poseParam(pnh, "board_mount").value_or(Pose::Identity());
  return set;
}

/// A folder for the set: created, or an empty one (a set already there is never overwritten).
void prepare(const fs::path& out) {
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_empty(out, ec))
    throw Error(fmt::format("parameter ~out: {} exists and is not empty", out.string()));
  fs::create_directories(out / "images", ec);
  if (ec)
    throw Error(fmt::format("parameter ~out: cannot create {} ({})", out.string(), ec.message()));
}

int run() {
  ::ros::NodeHandle nh;
  ::ros::NodeHandle pnh("~");
  const std::string out_param = param<std::string>(pnh, "out", "");
  if (out_param.empty()) throw Error("parameter ~out: the capture set's folder is required");
  const fs::path out = out_param;
  calibration::CaptureSet set = captureSet(pnh, out);
  const camera::StereoRig rig = rigFromParams(pnh);
  rig.validate();
  const std::string rig_ns = param<std::string>(pnh, "rig", "endoscope");
  const std::string feedback_ns = param<std::string>(pnh, "feedback_ns", "");
  const std::string pedal_topic = param<std::string>(pnh, "pedal", "console/camera");
  const double max_age_s = param<double>(pnh, "max_age_s", 0.5);
  prepare(out);
  camera::writeOpenCvStereoCalibration(out / set.rig_file, rig, 1e-3);
  calibration::writeCaptureSet(set);

  RobotSideInputs inputs(nh, feedback_ns, rig_ns, {set.arm_name}, rig.left.width, rig.left.height,
                         kNode);
  std::atomic<int> requests{0};
  ProblemLog problems;
  bool pedal_down = false;
  const ::ros::Subscriber pedal =
      nh.subscribe<JoyMsg>(pedal_topic, 10, [&](const JoyMsg::ConstPtr& msg) {
        const Checked<Pedal> p = fromPedal(*msg);
        if (!p) return warnOnce(problems, kNode, pedal_topic, p.problem);
        // A press, or a click (a tap already released): one capture each.
        if ((*p.value == Pedal::kPressed && !pedal_down) || *p.value == Pedal::kClicked) ++requests;
        pedal_down = *p.value == Pedal::kPressed;
      });
  // Enter in the node's terminal, when it has one.
  std::atomic<bool> stop{false};
  std::thread keys;
  if (isatty(STDIN_FILENO) != 0) {
    keys = std::thread([&] {
      while (!stop) {
        const int c = std::getchar();
        if (c == EOF) return;
        if (c == '\n') ++requests;
      }
    });
    keys.detach();  // getchar() blocks: the thread ends with the process
  }
  ROS_INFO("sarpd_capture: %s's captures into %s: press %s or Enter to save the newest frame",
           set.arm_name.c_str(), out.string().c_str(), pedal_topic.c_str());

  std::optional<AssembledFrame> latest;
  std::chrono::steady_clock::time_point latest_at;
  while (::ros::ok()) {
    ::ros::getGlobalCallbackQueue()->callAvailable(::ros::WallDuration(0.01));
    if (std::optional<AssembledFrame> f = inputs.take()) {
      latest = std::move(f);
      latest_at = std::chrono::steady_clock::now();
    }
    if (requests.load() == 0) continue;
    --requests;
    const double age =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - latest_at).count();
    if (!latest || age > max_age_s) {
      ROS_WARN("sarpd_capture: no frame from the robot side in the last %.1f s: nothing saved",
               max_age_s);
      continue;
    }
    const std::size_t n = set.images.size() + 1;
    calibration::CaptureImages images{fs::path("images") / fmt::format("{:03d}_left.png", n),
                                      fs::path("images") / fmt::format("{:03d}_right.png", n)};
    if (!cv::imwrite((out / images.left).string(), latest->left) ||
        !cv::imwrite((out / images.right).string(), latest->right))
      throw Error(fmt::format("{}: cannot write capture {}'s images", out.string(), n));
    set.images.push_back(images);
    set.joints.push_back(latest->q[0]);
    set.jaws.push_back(latest->jaw[0]);
    calibration::writeCaptureSet(set);
    ROS_INFO("sarpd_capture: capture %zu saved (frame stamped %.3f s)", n,
             teleop::nsToSeconds(latest->stamp));
  }
  stop = true;
  sayAfterShutdown(fmt::format("sarpd_capture: {} captures in {}, {} malformed messages dropped",
                               set.images.size(), out.string(),
                               inputs.problems().total() + problems.total()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return sarpd::ros1::runNode(argc, argv, kNode, run);
}
