#pragma once

// The delayed robot side as a node receives it (sarpd_console, sarpd_tracker): each arm's
// measured_js and jaw/measured_js (and setpoint_js, optional: the dynamic predictor learns from
// it) and the stereo images /<rig>/left|right/image_raw under a
// namespace, each message checked (conversions.hpp: a bad one is logged once and dropped) and put
// into a FrameAssembler. The callbacks run on whichever thread spins the node handle's queue; so
// must take().

#include <ros/ros.h>
#include <string>
#include <vector>

#include <sarpd/ros/frame_assembler.hpp>
#include <sarpd/ros/problem_log.hpp>

namespace sarpd::ros1 {

class RobotSideInputs {
 public:
  /// `node`: the node's name for its log lines; width x height: the rig's image size;
  /// `image_queue`: images each eye's subscriber keeps waiting (a display wants the newest only,
  /// a recorder every one).
  RobotSideInputs(::ros::NodeHandle& nh, const std::string& feedback_ns, const std::string& rig,
                  const std::vector<std::string>& arms, int width, int height, const char* node,
                  std::uint32_t image_queue = 4);
  RobotSideInputs(const RobotSideInputs&) = delete;
  RobotSideInputs& operator=(const RobotSideInputs&) = delete;

  /// The newest complete frame, if one is (a dropped pair's reason logged once).
  [[nodiscard]] std::optional<AssembledFrame> take();
  [[nodiscard]] std::uint64_t framesSkipped() const { return assembler_.framesDropped(); }
  [[nodiscard]] const ProblemLog& problems() const { return problems_; }

 private:
  const char* node_;
  int width_;
  int height_;
  FrameAssembler assembler_;
  ProblemLog problems_;
  std::vector<::ros::Subscriber> subscribers_;
};

}  // namespace sarpd::ros1
