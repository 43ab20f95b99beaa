#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/teleop/opacity.hpp>

namespace sarpd::teleop {
namespace {

void requireNonNegative(double v, const char* field) {
  if (!std::isfinite(v) || v < 0.0) {
    throw Error::inOptions("OpacityOptions", field,
                           fmt::format("must be finite and >= 0, got {}", v));
  }
}

}  // namespace

void OpacityOptions::validate() const {
  requireNonNegative(l_thresh_m, "l_thresh_m");
  requireNonNegative(r_per_m, "r_per_m");
  if (!std::isfinite(alpha_max) || alpha_max < 0.0 || alpha_max > 1.0) {
    throw Error::inOptions("OpacityOptions", "alpha_max",
                           fmt::format("must be in [0, 1], got {}", alpha_max));
  }
}

double opacity(double l_m, const OpacityOptions& o) {
  if (!std::isfinite(l_m)) return o.alpha_max;
  const double l = std::max(0.0, l_m);
  return std::min(o.alpha_max, o.r_per_m * (std::max(o.l_thresh_m, l) - o.l_thresh_m));  // eq. 8
}

double opacity(const geometry::Vec3& p_target_base, const geometry::Vec3& p_shown_base,
               const OpacityOptions& options) {
  return opacity((p_target_base - p_shown_base).norm(), options);  // eq. 7
}

}  // namespace sarpd::teleop
