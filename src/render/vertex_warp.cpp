// The vertex warp's projection (vertex_warp.hpp).

#include "vertex_warp.hpp"

#include <algorithm>
#include <cmath>

namespace sarpd::render::detail {

double warpClampRadius(const camera::CameraModel& camera, const camera::PinholeCanvas& canvas) {
  double r_max = 0.0;
  for (const double u : {-0.5, canvas.width - 0.5}) {
    for (const double v : {-0.5, canvas.height - 0.5}) {
      r_max = std::max(r_max, canvas.K.toNormalized(camera::Vec2(u, v)).norm());
    }
  }
  // Where does r * radial(r) stop growing? Sampled along the diagonal (tangential terms are small
  // next to the radial ones and do not fold the image over).
  const int steps = 2000;
  const double r_end = 2.0 * r_max;
  double last = 0.0;
  for (int i = 1; i <= steps; ++i) {
    const double r = r_end * i / steps;
    const double rho =
        camera::distortNormalized(camera.D, camera::Vec2(r / std::sqrt(2.0), r / std::sqrt(2.0)))
            .norm();
    if (rho <= last) return std::min(r_max, 0.98 * r_end * (i - 1) / steps);
    last = rho;
  }
  return r_max;
}

camera::Vec2 warpProject(const camera::CameraModel& camera, double r_max, double near_m,
                         const camera::Vec3& p_cam) {
  const double z = std::max(p_cam.z(), near_m);
  camera::Vec2 xy = p_cam.head<2>() / z;
  const double r = xy.norm();
  double push = 1.0;
  if (r > r_max) {
    push = r / r_max;
    xy *= r_max / r;
  }
  const camera::Vec2 uv = camera.K.toPixel(camera::distortNormalized(camera.D, xy));
  const camera::Vec2 c(camera.K.cx, camera.K.cy);
  return c + (uv - c) * push;
}

}  // namespace sarpd::render::detail
