#pragma once

// Master -> slave mapping with dVRK semantics (paper eq. 1-2, docs/architecture.md):
//   at engage:   m0 = master pose, s0 = slave target, R_align = (R_base_display R_m0)^T R_s0
//   following:   p_sm = p_s0 + scale * R_base_display (p_m - p_m0)              (eq. 1)
//                R_sm = R_base_display R_m R_align                               (eq. 2)
// with R_base_display = R_base_cam * R_cam_display. Relative translation and the alignment offset
// make engaging and releasing the clutch jump-free. The paper's eq. 1 adds increments to the
// previous *target*, which is the same thing without a clutch.

#include <string_view>

#include <sarpd/teleop/messages.hpp>

namespace sarpd::teleop {

using geometry::Mat3;

struct TeleopMappingOptions {
  double scale = 0.2;  ///< master -> slave translation scale (dVRK default, paper §III-C)
  /// Registration rotation from the master's display frame to the camera frame.
  Mat3 R_cam_display = Mat3::Identity();
  /// Rotation of the camera in the slave arm's base frame (from the hand-eye calibration).
  Mat3 R_base_cam = Mat3::Identity();
  /// Gripper -> jaw: jaw = gripper_to_jaw_scale * gripper + gripper_to_jaw_offset, then clamped.
  double gripper_to_jaw_scale = 1.0;
  double gripper_to_jaw_offset = 0.0;
  double jaw_min = -0.698132;  ///< LND 400006 limits by default
  double jaw_max = 1.39626;

  /// Throws sarpd::Error naming the field ("TeleopMappingOptions.<field>: ...").
  void validate() const;
};

enum class MappingStatus {
  kFollowing,            ///< the target follows the master
  kEngaged,              ///< following started at this sample (clutch released / operator back)
  kClutched,             ///< clutch pressed: the target holds
  kOperatorAbsent,       ///< nobody at the console: the target holds
  kRejectedNonFinite,    ///< NaN/Inf in the sample: ignored, target holds
  kRejectedNotRotation,  ///< the master pose's rotation is not orthonormal: ignored
  kRejectedStampNotMonotonic,  ///< stamp not after the previous accepted one: ignored
};

[[nodiscard]] std::string_view mappingStatusName(MappingStatus status);
[[nodiscard]] constexpr bool isRejected(MappingStatus s) {
  return s == MappingStatus::kRejectedNonFinite || s == MappingStatus::kRejectedNotRotation ||
         s == MappingStatus::kRejectedStampNotMonotonic;
}

class TeleopMapping {
 public:
  /// `initial` is the slave target to start from (usually the slave's measured pose).
  TeleopMapping(TeleopMappingOptions options, SlaveTarget initial);

  /// Feeds one master sample; the target (always finite) is target().
  MappingStatus update(const MasterSample& sample);

  [[nodiscard]] const SlaveTarget& target() const { return target_; }
  [[nodiscard]] bool following() const { return following_; }
  [[nodiscard]] const TeleopMappingOptions& options() const { return options_; }

  /// The hand-eye changed (e.g. a new calibration): re-engage from the current poses so the
  /// target does not jump.
  void setBaseCameraRotation(const Mat3& R_base_cam);

 private:
  void engage(const MasterSample& sample);

  TeleopMappingOptions options_;
  Mat3 R_base_display_;
  SlaveTarget target_;
  bool following_ = false;
  bool have_stamp_ = false;
  TimeNs last_stamp_ = 0;
  MasterSample last_sample_;
  // Captured at engage.
  Pose T_display_master0_ = Pose::Identity();
  Pose T_base_tip0_ = Pose::Identity();
  Mat3 R_align_ = Mat3::Identity();
};

}  // namespace sarpd::teleop
