#include <sarpd/kinematics/psm_frames.hpp>

namespace sarpd::kinematics {

namespace {
constexpr std::array<std::string_view, kPsmLinkCount> kLinkNames = {
    "outer_yaw", "outer_pitch", "insertion", "roll",  "wrist_pitch",
    "wrist_yaw", "tip",         "jaw_1",     "jaw_2",
};
}  // namespace

std::string_view psmLinkName(PsmLink link) {
  return kLinkNames[static_cast<std::size_t>(link)];
}

std::optional<PsmLink> psmLinkFromName(std::string_view name) {
  for (std::size_t i = 0; i < kLinkNames.size(); ++i) {
    if (kLinkNames[i] == name) return psmLinkAt(i);
  }
  return std::nullopt;
}

}  // namespace sarpd::kinematics
