#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/so3.hpp>
#include <sarpd/teleop/teleop_mapping.hpp>

namespace sarpd::teleop {
namespace {

constexpr const char* kOptions = "TeleopMappingOptions";

void requireRotation(const Mat3& R, const char* field) {
  if (!geometry::isRotation(R, 1e-6)) {
    throw Error::inOptions(kOptions, field, "must be a rotation matrix (orthonormal, det +1)");
  }
}

bool finiteSample(const MasterSample& s) {
  return s.T_display_master.matrix().allFinite() && std::isfinite(s.gripper);
}

}  // namespace

void TeleopMappingOptions::validate() const {
  if (!std::isfinite(scale) || scale <= 0.0) {
    throw Error::inOptions(kOptions, "scale", fmt::format("must be finite and > 0, got {}", scale));
  }
  requireRotation(R_cam_display, "R_cam_display");
  requireRotation(R_base_cam, "R_base_cam");
  if (!std::isfinite(gripper_to_jaw_scale)) {
    throw Error::inOptions(kOptions, "gripper_to_jaw_scale", "must be finite");
  }
  if (!std::isfinite(gripper_to_jaw_offset)) {
    throw Error::inOptions(kOptions, "gripper_to_jaw_offset", "must be finite");
  }
  if (!std::isfinite(jaw_min) || !std::isfinite(jaw_max) || jaw_min > jaw_max) {
    throw Error::inOptions(kOptions, "jaw_min",
                           fmt::format("jaw limits must be finite with jaw_min <= jaw_max, got "
                                       "[{}, {}]",
                                       jaw_min, jaw_max));
  }
}

std::string_view mappingStatusName(MappingStatus status) {
  switch (status) {
    case MappingStatus::kFollowing:
      return "following";
    case MappingStatus::kEngaged:
      return "engaged";
    case MappingStatus::kClutched:
      return "clutched";
    case MappingStatus::kOperatorAbsent:
      return "operator-absent";
    case MappingStatus::kRejectedNonFinite:
      return "rejected-non-finite";
    case MappingStatus::kRejectedNotRotation:
      return "rejected-not-rotation";
    case MappingStatus::kRejectedStampNotMonotonic:
      return "rejected-stamp-not-monotonic";
  }
  return "unknown";
}

TeleopMapping::TeleopMapping(TeleopMappingOptions options, SlaveTarget initial)
    : options_(std::move(options)), target_(initial) {
  options_.validate();
  if (!initial.T_base_tip.matrix().allFinite() || !std::isfinite(initial.jaw) ||
      !geometry::isRotation(initial.T_base_tip.linear(), 1e-6)) {
    throw Error("TeleopMapping: the initial slave target must be a finite rigid pose");
  }
  R_base_display_ = options_.R_base_cam * options_.R_cam_display;
}

void TeleopMapping::engage(const MasterSample& sample) {
  T_display_master0_ = sample.T_display_master;
  T_base_tip0_ = target_.T_base_tip;
  // The alignment offset that makes R_sm equal the current target at this instant (eq. 2).
  R_align_ = (R_base_display_ * sample.T_display_master.linear()).transpose() *
             target_.T_base_tip.linear();
}

MappingStatus TeleopMapping::update(const MasterSample& sample) {
  if (!finiteSample(sample)) return MappingStatus::kRejectedNonFinite;
  if (!geometry::isRotation(sample.T_display_master.linear(), 1e-6)) {
    return MappingStatus::kRejectedNotRotation;
  }
  if (have_stamp_ && sample.stamp <= last_stamp_) return MappingStatus::kRejectedStampNotMonotonic;
  have_stamp_ = true;
  last_stamp_ = sample.stamp;
  last_sample_ = sample;

  if (!sample.operator_present || sample.clutch_pressed) {
    following_ = false;
    return sample.operator_present ? MappingStatus::kClutched : MappingStatus::kOperatorAbsent;
  }

  MappingStatus status = MappingStatus::kFollowing;
  if (!following_) {
    engage(sample);
    following_ = true;
    status = MappingStatus::kEngaged;
  }

  const Mat3 R_m = sample.T_display_master.linear();
  const geometry::Vec3 dp_display =
      sample.T_display_master.translation() - T_display_master0_.translation();
  target_.stamp = sample.stamp;
  target_.T_base_tip.translation() =
      T_base_tip0_.translation() + options_.scale * (R_base_display_ * dp_display);  // eq. 1
  // eq. 2; re-orthonormalised so rounding never accumulates into a non-rotation.
  target_.T_base_tip.linear() = geometry::so3Orthonormalize(R_base_display_ * R_m * R_align_);
  target_.jaw =
      std::clamp(options_.gripper_to_jaw_scale * sample.gripper + options_.gripper_to_jaw_offset,
                 options_.jaw_min, options_.jaw_max);
  return status;
}

void TeleopMapping::setBaseCameraRotation(const Mat3& R_base_cam) {
  TeleopMappingOptions changed = options_;
  changed.R_base_cam = R_base_cam;
  changed.validate();
  options_ = changed;
  R_base_display_ = options_.R_base_cam * options_.R_cam_display;
  if (following_) engage(last_sample_);
}

}  // namespace sarpd::teleop
