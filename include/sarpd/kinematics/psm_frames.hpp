#pragma once

// The named frames of a PSM with its tool, as forward kinematics returns them. Rendering draws each
// part at its link's frame; the tracker projects keypoints through them.

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include <sarpd/kinematics/dh.hpp>

namespace sarpd::kinematics {

/// Frames 1-6 are the DH frames of joints 1-6 (link i turns about z_i). kTip is frame 6 times the
/// tool-tip offset (dVRK's reported pose, on the wrist-yaw axis). The jaws are the tip frame turned
/// about its x axis (the wrist-yaw axis, about which the jaws open) by -jaw/2 (jaw_1, opening
/// towards +y_tip) and +jaw/2 (jaw_2, towards -y_tip).
enum class PsmLink : std::size_t {
  kOuterYaw,
  kOuterPitch,
  kInsertion,
  kRoll,
  kWristPitch,
  kWristYaw,
  kTip,
  kJaw1,
  kJaw2,
};
inline constexpr std::size_t kPsmLinkCount = 9;

/// "outer_yaw", "outer_pitch", "insertion", "roll", "wrist_pitch", "wrist_yaw", "tip", "jaw_1",
/// "jaw_2".
[[nodiscard]] std::string_view psmLinkName(PsmLink link);
[[nodiscard]] std::optional<PsmLink> psmLinkFromName(std::string_view name);
[[nodiscard]] constexpr PsmLink psmLinkAt(std::size_t i) {
  return static_cast<PsmLink>(i);
}

/// Forward kinematics of a PSM with its jaw.
struct PsmFk {
  std::array<Pose, kPsmLinkCount> T_base_link;  ///< indexed by PsmLink
  double jaw = 0.0;                             ///< opening angle used (rad)
  Vec3 p_jaw_1_tip_base = Vec3::Zero();         ///< jaw tips: jaw_length along each jaw's z
  Vec3 p_jaw_2_tip_base = Vec3::Zero();

  [[nodiscard]] const Pose& link(PsmLink l) const {
    return T_base_link[static_cast<std::size_t>(l)];
  }
  [[nodiscard]] const Pose& T_base_tip() const { return link(PsmLink::kTip); }
};

}  // namespace sarpd::kinematics
