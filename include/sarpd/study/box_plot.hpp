#pragma once

// Box plots as the paper's Fig. 7: one box per condition.
//
// Quartiles are the linear interpolation between order statistics (Hyndman & Fan type 7, the
// default of R, NumPy and spreadsheets' QUARTILE.INC): the q-quantile of n sorted values x_0..x_n-1
// is x_k + f (x_k+1 - x_k) with k + f = q (n - 1). Whiskers reach the furthest value within
// 1.5 IQR of the box; values beyond are outliers, drawn as points.

#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace sarpd::study {

/// The q-quantile (0 <= q <= 1) by linear interpolation (type 7); sarpd::Error for no values.
[[nodiscard]] double quantile(std::span<const double> values, double q);

struct BoxStats {
  double median = 0;
  double q1 = 0;                 ///< lower quartile
  double q3 = 0;                 ///< upper quartile
  double whisker_low = 0;        ///< smallest value >= q1 - 1.5 IQR
  double whisker_high = 0;       ///< largest value <= q3 + 1.5 IQR
  std::vector<double> outliers;  ///< values beyond the whiskers, ascending
};

/// The box of the values; sarpd::Error for no values.
[[nodiscard]] BoxStats boxStats(std::span<const double> values);

struct BoxPlot {
  std::string title;
  std::string y_label;
  std::vector<std::string> labels;          ///< one per box, under it
  std::vector<std::vector<double>> values;  ///< one set per box
};

struct BoxPlotOptions {
  int width = 900;   ///< px
  int height = 600;  ///< px
  void validate() const;
};

/// The plot as PNG bytes, drawn with PLplot (memcairo) and encoded by OpenCV.
/// sarpd::Error when labels and values differ in size or a box has no values.
[[nodiscard]] std::string renderBoxPlotPng(const BoxPlot& plot, const BoxPlotOptions& options = {});

}  // namespace sarpd::study
