// The views' rejection rule after a fit (view_rejection.hpp).

#include "view_rejection.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace sarpd::calibration::detail {

ViewRejection rejectViews(const std::vector<double>& rms, double floor_px, double median_factor) {
  std::vector<double> sorted = rms;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2),
                   sorted.end());
  ViewRejection out;
  out.limit_px = std::max(floor_px, median_factor * sorted[sorted.size() / 2]);
  for (std::size_t k = 0; k < rms.size(); ++k) {
    if (rms[k] <= out.limit_px)
      out.kept.push_back(k);
    else
      out.rejected.emplace_back(k, fmt::format("reprojection RMS {:.2f} px after the fit (limit "
                                               "{:.2f} px)",
                                               rms[k], out.limit_px));
  }
  return out;
}

}  // namespace sarpd::calibration::detail
