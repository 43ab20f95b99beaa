#include <array>

#include <sarpd/kinematics/tool_geometry.hpp>

namespace sarpd::kinematics {

namespace {

// tool_config.xml's part frames to ours (tool_geometry.hpp): p_roll = M p_J4, p_wristpitch = M
// p_J5, M = [0 -1 0; 0 0 1; -1 0 0], i.e. (x, y, z) -> (-y, z, -x).
Vec3 fromTrackerWristFrame(const Vec3& p) {
  return Vec3(-p.y(), p.z(), -p.x());
}

constexpr std::array<std::string_view, 16> kToolTrackNames = {
    "shaft_centre",    "shaft_pivot_flat", "shaft_pivot_deep", "logo_pin_flat",
    "logo_pin_deep",   "logo_wheel_flat",  "logo_wheel_deep",  "logo_s_flat",
    "logo_s_deep",     "logo_idot_flat",   "logo_idot_deep",   "logo_pivot_flat",
    "logo_pivot_deep", "tip_flat",         "tip_deep",         "tip",
};

constexpr double kMetresPerMm = 1e-3;

}  // namespace

const ToolPart* ToolGeometry::part(std::string_view name) const {
  for (const ToolPart& p : parts) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

std::vector<ToolKeypoint> ToolGeometry::keypointsOn(PsmLink link) const {
  std::vector<ToolKeypoint> out;
  for (const ToolKeypoint& k : keypoints) {
    if (k.link == link) out.push_back(k);
  }
  return out;
}

ToolGeometry parametricToolGeometry(const ParametricToolDims& dims) {
  ToolGeometry g;
  g.parts.push_back(ToolPart{"shaft", PsmLink::kRoll, ShaftShape{}, std::nullopt});
  ClevisShape clevis;
  clevis.x_end = dims.a6 + 0.0015;  // just past the yaw pins
  g.parts.push_back(ToolPart{"clevis", PsmLink::kWristPitch, clevis, std::nullopt});
  for (const PsmLink link : {PsmLink::kJaw1, PsmLink::kJaw2}) {
    JawShape jaw;
    jaw.length = dims.jaw_length;
    jaw.side = link == PsmLink::kJaw1 ? 1.0 : -1.0;  // jaw_1 opens towards +y_tip
    g.parts.push_back(ToolPart{std::string(psmLinkName(link)), link, jaw, std::nullopt});
    g.keypoints.push_back(ToolKeypoint{std::string(psmLinkName(link)) + "_tip", link,
                                       Vec3(0.0, 0.0, dims.jaw_length)});
  }
  return g;
}

std::span<const std::string_view> toolTrackKeypointNames() {
  return kToolTrackNames;
}

std::optional<ToolKeypoint> keypointFromToolTrack(std::string_view name, const Vec3& p_part_mm) {
  const Vec3 p = kMetresPerMm * p_part_mm;
  const std::string n(name);
  if (name.starts_with("shaft_")) return ToolKeypoint{n, PsmLink::kRoll, fromTrackerWristFrame(p)};
  if (name.starts_with("logo_")) {
    return ToolKeypoint{n, PsmLink::kWristPitch, fromTrackerWristFrame(p)};
  }
  // The tracker's E frame is our tip frame; its two jaw points ride on our jaws (equal at jaw 0),
  // "flat" on the +y side (jaw_1), "deep" on the -y side (jaw_2).
  if (name == "tip_flat") return ToolKeypoint{n, PsmLink::kJaw1, p};
  if (name == "tip_deep") return ToolKeypoint{n, PsmLink::kJaw2, p};
  if (name == "tip") return ToolKeypoint{n, PsmLink::kTip, p};
  return std::nullopt;
}

std::vector<BaseKeypoint> keypointsInBase(const ToolGeometry& geometry, const PsmFk& fk) {
  std::vector<BaseKeypoint> out;
  out.reserve(geometry.keypoints.size());
  for (const ToolKeypoint& k : geometry.keypoints) {
    out.push_back(BaseKeypoint{k.name, k.link, fk.link(k.link) * k.p_link});
  }
  return out;
}

}  // namespace sarpd::kinematics
