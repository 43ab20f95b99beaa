#pragma once

// The vertex warp's projection (internal to the render module; render_options.hpp explains the
// method): a camera-frame point to its distorted display pixel, exactly as tool_warp.vert.glsl
// computes it, for the outline built on the CPU and for tests.
//
// The lens model is a polynomial: far outside the image it folds back (strong barrel distortion
// sends a point at a large radius back into the picture). Points are therefore clamped to
// r_max, the largest undistorted radius the image needs (the pinhole canvas's corners), and
// pushed outward by r / r_max from the principal point beyond it, which keeps them outside the
// image in the right direction.

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/camera/distortion_maps.hpp>

namespace sarpd::render::detail {

/// The clamp radius (normalised, undistorted) for a camera whose image the canvas covers: the
/// canvas corners' largest radius, lowered to where the radial part of the distortion stops
/// growing if that comes first.
[[nodiscard]] double warpClampRadius(const camera::CameraModel& camera,
                                     const camera::PinholeCanvas& canvas);

/// The display pixel (OpenCV convention) of p_cam, depth clamped to near_m.
[[nodiscard]] camera::Vec2 warpProject(const camera::CameraModel& camera, double r_max,
                                       double near_m, const camera::Vec3& p_cam);

}  // namespace sarpd::render::detail
