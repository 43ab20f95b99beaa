#pragma once

// A tool hidden for a while behind a flap of tissue (issue 6's occlusion test; issue 10's fault
// storm uses it too). The flap is a textured rectangle the simulated endoscope draws like any
// scene object, so the tool's true silhouette loses what it covers and the tracker sees tissue,
// not a black hole: the honest case for "status lost, then re-acquired".

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <sarpd/geometry/types.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/render/mesh.hpp>

namespace sarpd::sim {

/// One arm's tool hidden from start_s to start_s + duration_s of robot time.
struct OcclusionWindow {
  std::string arm;  ///< the arm's name in the world (ArmSetup::name), e.g. "PSM1"
  double start_s = 0.0;
  double duration_s = 2.0;

  [[nodiscard]] bool activeAt(double t_s) const {
    return t_s >= start_s && t_s < start_s + duration_s;
  }
  /// Throws sarpd::Error::inOptions("OcclusionWindow", field, ...).
  void validate() const;
};

/// The flap: a rectangle facing the camera, its long side along the shaft as seen, centred on
/// the ray through the point `along_shaft_m` up the shaft from the wrist, `gap_m` nearer the
/// camera than the nearest of that point, the wrist and the tool tip.
/// The default hides the wrist and the 50 mm of shaft the tracker measures.
struct OccluderShape {
  double length_m = 0.09;
  double width_m = 0.035;
  double along_shaft_m = 0.025;
  double gap_m = 0.015;

  /// Throws sarpd::Error::inOptions("OccluderShape", field, ...).
  void validate() const;
};

/// The flap's mesh in its own frame: the rectangle in z = 0, +z (its normal) towards the camera,
/// x along its length.
[[nodiscard]] render::Mesh occluderMesh(const OccluderShape& shape);

/// T_cam_occluder for the flap that hides the tool with these TRUE link poses and hand-eye.
[[nodiscard]] geometry::Pose occluderPoseHiding(const kinematics::PsmFk& fk,
                                                const geometry::Pose& T_cam_base,
                                                const OccluderShape& shape);

/// "ARM:START:DURATION" (seconds), e.g. "PSM1:4:2". Throws sarpd::Error naming what is wrong.
[[nodiscard]] OcclusionWindow parseOcclusion(std::string_view text);

/// The index of w.arm in arm_names; sarpd::Error naming the arms otherwise.
[[nodiscard]] std::size_t occludedArmIndex(const OcclusionWindow& w,
                                           const std::vector<std::string>& arm_names);

}  // namespace sarpd::sim
