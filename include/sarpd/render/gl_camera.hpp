#pragma once

// Vision (OpenCV) cameras as GL matrices.
//
// Vision convention: camera frame x right, y down, z forward; pixel (u, v) = (fx x/z + cx,
// fy y/z + cy) with (0, 0) the CENTRE of the top-left pixel.
// GL convention: eye frame x right, y up, z backwards; window pixel i covers [i, i+1), so its
// centre is i + 0.5.
//
// sarpd keeps IMAGE ROWS TOP-DOWN in every GL target: GL window row r (counted from GL's bottom)
// holds image row r. Then cv::Mat rows upload to texture rows unchanged and glReadPixels returns
// cv::Mat order, and a point lands at window (u + 0.5, v + 0.5): exactly OpenCV's pixel. The
// price is a y flip in the projection, which turns counter-clockwise faces clockwise on screen
// (the vertex warp culls with glFrontFace(GL_CW)). Only a window's final blit flips back to GL's
// bottom-up.

#include <Eigen/Core>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/geometry/types.hpp>

namespace sarpd::render {

/// Projection from GL eye coordinates for OpenCV intrinsics K and an image of width x height, in
/// the top-down row convention above; near and far (m, 0 < near < far) map to depth -1 and 1.
[[nodiscard]] Eigen::Matrix4f glProjectionFromVisionIntrinsics(const camera::Intrinsics& K,
                                                               int width, int height, double near,
                                                               double far);

/// GL view matrix (world to GL eye) from a vision pose T_cam_world: diag(1, -1, -1) * T_cam_world.
[[nodiscard]] Eigen::Matrix4f glViewFromVisionPose(const geometry::Pose& T_cam_world);

/// The right eye's view from the left camera's pose: glViewFromVisionPose(T_right_left *
/// T_left_world).
[[nodiscard]] Eigen::Matrix4f glViewRightEyeFromVisionPose(const geometry::Pose& T_right_left,
                                                           const geometry::Pose& T_left_world);

/// Where GL puts a point p_cam (vision camera frame) in the image, as an OpenCV pixel: the
/// projection and viewport mapping done on the CPU (for bounding boxes and for tests).
/// Returns false when the point is not in front of the near plane.
[[nodiscard]] bool glPixelFromVisionPoint(const Eigen::Matrix4f& projection, int width, int height,
                                          const geometry::Vec3& p_cam, geometry::Vec2& uv);

}  // namespace sarpd::render
