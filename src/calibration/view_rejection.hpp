#pragma once

// The rule both calibrations reject views by after a fit (internal): a view is kept while its
// RMS is at most the larger of a floor and a factor times the median view's, so one bad view
// stands out however good or noisy the rest are.

#include <cstddef>
#include <string>
#include <vector>

namespace sarpd::calibration::detail {

struct ViewRejection {
  double limit_px = 0.0;
  std::vector<std::size_t> kept;  ///< indices into the RMS list, in order
  /// For each rejected index (in order): "reprojection RMS 4.21 px after the fit (limit 1.00 px)".
  std::vector<std::pair<std::size_t, std::string>> rejected;
};

/// rms must not be empty.
[[nodiscard]] ViewRejection rejectViews(const std::vector<double>& rms, double floor_px,
                                        double median_factor);

}  // namespace sarpd::calibration::detail
