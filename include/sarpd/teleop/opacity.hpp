#pragma once

// Opacity of the predicted tools (paper eq. 7-8):
//   l     = || p_sm[n] - p_s[k] ||   (p_s[k]: FK of the delayed joints that came with the image
//                                     on screen, not the latest joints received)
//   alpha = min(alpha_max, r * (max(l_thresh, l) - l_thresh))
// so a prediction that agrees with the image fades out and small wrist errors do not confuse.

#include <sarpd/geometry/types.hpp>

namespace sarpd::teleop {

struct OpacityOptions {
  double l_thresh_m = 0.0053;  ///< paper §III-C: 5.3 mm
  double alpha_max = 0.8;
  double r_per_m = 100.0;

  /// Throws sarpd::Error naming the field ("OpacityOptions.<field>: ...").
  void validate() const;
};

/// eq. 8. A non-finite l (a prediction that cannot be compared) gives alpha_max: the overlay is
/// then shown rather than hidden; never a NaN.
[[nodiscard]] double opacity(double l_m, const OpacityOptions& options = {});

/// eq. 7 then eq. 8, from the predicted target position and the on-screen slave position.
[[nodiscard]] double opacity(const geometry::Vec3& p_target_base,
                             const geometry::Vec3& p_shown_base,
                             const OpacityOptions& options = {});

}  // namespace sarpd::teleop
