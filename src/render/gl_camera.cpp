#include <sarpd/render/gl_camera.hpp>

namespace sarpd::render {

Eigen::Matrix4f glProjectionFromVisionIntrinsics(const camera::Intrinsics& K, int width, int height,
                                                 double near, double far) {
  const double w = width;
  const double h = height;
  // x_ndc = 2 (u + 0.5) / w - 1 with u = fx x/z + cx, and x = x_eye, z = -z_eye, w_clip = z.
  // y_ndc = 2 (v + 0.5) / h - 1 with v = fy y/z + cy, and y = -y_eye (rows top-down).
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2.0 * K.fx / w;
  P(0, 2) = 1.0 - 2.0 * (K.cx + 0.5) / w;
  P(1, 1) = -2.0 * K.fy / h;
  P(1, 2) = 1.0 - 2.0 * (K.cy + 0.5) / h;
  P(2, 2) = -(far + near) / (far - near);
  P(2, 3) = -2.0 * far * near / (far - near);
  P(3, 2) = -1.0;
  return P.cast<float>();
}

Eigen::Matrix4f glViewFromVisionPose(const geometry::Pose& T_cam_world) {
  Eigen::Matrix4d gl_from_vision = Eigen::Matrix4d::Identity();
  gl_from_vision(1, 1) = -1.0;
  gl_from_vision(2, 2) = -1.0;
  return (gl_from_vision * T_cam_world.matrix()).cast<float>();
}

Eigen::Matrix4f glViewRightEyeFromVisionPose(const geometry::Pose& T_right_left,
                                             const geometry::Pose& T_left_world) {
  return glViewFromVisionPose(T_right_left * T_left_world);
}

bool glPixelFromVisionPoint(const Eigen::Matrix4f& projection, int width, int height,
                            const geometry::Vec3& p_cam, geometry::Vec2& uv) {
  const Eigen::Vector4d eye(p_cam.x(), -p_cam.y(), -p_cam.z(), 1.0);
  const Eigen::Vector4d clip = projection.cast<double>() * eye;
  if (!(clip.w() > 1e-9)) return false;
  const double x_ndc = clip.x() / clip.w();
  const double y_ndc = clip.y() / clip.w();
  uv = {(x_ndc + 1.0) * 0.5 * width - 0.5, (y_ndc + 1.0) * 0.5 * height - 0.5};
  return true;
}

}  // namespace sarpd::render
