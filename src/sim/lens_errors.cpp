#include <cmath>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/lens_errors.hpp>
#include <sarpd/teleop/delay_channel.hpp>

namespace sarpd::sim {

namespace {

using geometry::Vec2;
using geometry::Vec3;

double uniform(std::uint64_t seed, std::uint64_t k, double max) {
  const std::uint64_t state = teleop::detail::splitMix64At(seed ^ 0x6c656e7300000000ULL, 0);
  return max * (2.0 * teleop::detail::unitInterval(teleop::detail::splitMix64At(state, k)) - 1.0);
}

camera::CameraModel perturbed(camera::CameraModel c, const LensErrorOptions& o, std::uint64_t seed,
                              std::uint64_t first) {
  const double scale = 1.0 + uniform(seed, first, o.focal_scale_max);
  c.K.fx *= scale;
  c.K.fy *= scale;
  if (c.D.model == camera::DistortionModel::kNone)
    c.D = camera::Distortion::plumbBob(0.0, 0.0, 0.0, 0.0, 0.0);
  c.D.k[0] += uniform(seed, first + 1, o.k1_max);
  return c;
}

}  // namespace

void LensErrorOptions::validate() const {
  const auto check = [](double v, double hi, const char* field) {
    if (!std::isfinite(v) || v < 0.0 || v > hi)
      throw Error::inOptions("LensErrorOptions", field,
                             fmt::format("must be in [0, {}], got {}", hi, v));
  };
  check(focal_scale_max, 0.2, "focal_scale_max");
  check(k1_max, 0.5, "k1_max");
  check(baseline_max_m, 0.002, "baseline_max_m");
}

camera::StereoRig trueRig(const camera::StereoRig& calibrated, const LensErrorOptions& o,
                          std::uint64_t seed) {
  o.validate();
  camera::StereoRig out = calibrated;
  out.left = perturbed(calibrated.left, o, seed, 0);
  out.right = perturbed(calibrated.right, o, seed, 2);
  const double baseline = calibrated.baseline();
  const double longer = baseline + uniform(seed, 4, o.baseline_max_m);
  out.T_right_left.translation() *= longer / baseline;
  return out;
}

double meanReprojectionShiftPx(const camera::StereoRig& calibrated, const camera::StereoRig& truth,
                               double depth_m) {
  double sum = 0.0;
  int n = 0;
  constexpr int kGrid = 9;
  for (int gy = 0; gy < kGrid; ++gy) {
    for (int gx = 0; gx < kGrid; ++gx) {
      // A point on the calibrated left camera's ray through a pixel of an inner grid.
      const Vec2 uv((gx + 1.0) / (kGrid + 1.0) * calibrated.left.width,
                    (gy + 1.0) / (kGrid + 1.0) * calibrated.left.height);
      const auto xy = camera::undistortToNormalized(calibrated.left, uv);
      if (!xy) continue;
      const Vec3 p_left(xy->x() * depth_m, xy->y() * depth_m, depth_m);
      for (int eye = 0; eye < 2; ++eye) {
        const Vec3 p_calib = eye == 0 ? p_left : Vec3(calibrated.T_right_left * p_left);
        const Vec3 p_true = eye == 0 ? p_left : Vec3(truth.T_right_left * p_left);
        const auto a = camera::project(eye == 0 ? calibrated.left : calibrated.right, p_calib);
        const auto b = camera::project(eye == 0 ? truth.left : truth.right, p_true);
        if (!a || !b) continue;
        sum += (*a - *b).norm();
        ++n;
      }
    }
  }
  return n > 0 ? sum / n : 0.0;
}

}  // namespace sarpd::sim
