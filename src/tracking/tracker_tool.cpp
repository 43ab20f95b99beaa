#include <variant>

#include <sarpd/tracking/tracker_tool.hpp>

namespace sarpd::tracking {

using kinematics::PsmLink;
using kinematics::ToolKeypoint;

std::vector<ToolKeypoint> trackerKeypoints(const kinematics::ToolGeometry& geometry) {
  std::vector<ToolKeypoint> out;
  // A tool with the tracker keypoints of Ye et al. (tool_config.xml: pins, logo, tip) needs no
  // anchors of ours on the clevis; one with only its jaw tips does.
  const bool few = geometry.keypoints.size() < 4;
  for (const kinematics::ToolPart& part : geometry.parts) {
    if (const auto* shaft = std::get_if<kinematics::ShaftShape>(&part.shape)) {
      // 1 mm short of the end, on the axis: the template holds the end edge and the clevis.
      out.push_back({"shaft_end", part.link, geometry::Vec3(0.0, 0.0, shaft->distal_z - 0.001)});
    } else if (const auto* clevis = std::get_if<kinematics::ClevisShape>(&part.shape);
               clevis && few) {
      out.push_back(
          {"clevis", part.link, geometry::Vec3(0.5 * (clevis->x_begin + clevis->x_end), 0.0, 0.0)});
    }
  }
  // The yaw axis: the origin of the jaw frames, where the jaws leave the clevis.
  if (few && geometry.part("jaw_1") != nullptr)
    out.push_back({"yaw_axis", PsmLink::kJaw1, geometry::Vec3::Zero()});
  for (const ToolKeypoint& k : geometry.keypoints)
    out.push_back(k);
  return out;
}

TrackerTool makeTrackerTool(std::string name, const kinematics::ToolGeometry& geometry,
                            const geometry::Pose& T_cam_base_calib) {
  return {std::move(name), render::buildToolMeshes(geometry), trackerKeypoints(geometry),
          T_cam_base_calib};
}

}  // namespace sarpd::tracking
