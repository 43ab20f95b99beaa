#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <plplot.h>
#include <vector>

#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/common/plplot_page.hpp>
#include <sarpd/study/box_plot.hpp>

namespace sarpd::study {

namespace {

std::vector<double> sorted(std::span<const double> values) {
  std::vector<double> v(values.begin(), values.end());
  std::sort(v.begin(), v.end());
  return v;
}

double sortedQuantile(const std::vector<double>& v, double q) {
  const double h = q * static_cast<double>(v.size() - 1);
  const auto k = static_cast<std::size_t>(std::floor(h));
  if (k + 1 >= v.size()) return v.back();
  return v[k] + (h - static_cast<double>(k)) * (v[k + 1] - v[k]);
}

// cmap0: 0 background (white), 1 axes and text (black), 2 box fill, 3 median, 4 grid, 5 outliers.
constexpr std::array<std::array<std::uint8_t, 3>, 6> kPalette{
    {{255, 255, 255}, {0, 0, 0}, {166, 206, 227}, {214, 39, 40}, {225, 225, 225}, {31, 119, 180}}};
constexpr PLINT kBlack = 1, kFill = 2, kMedian = 3, kGrid = 4, kOutlier = 5;

void line(double x0, double y0, double x1, double y1) {
  PLFLT xs[2] = {x0, x1};
  PLFLT ys[2] = {y0, y1};
  plline(2, xs, ys);
}

void drawBox(double x, const BoxStats& s) {
  constexpr double kHalf = 0.25, kCap = 0.12;
  PLFLT xs[5] = {x - kHalf, x + kHalf, x + kHalf, x - kHalf, x - kHalf};
  PLFLT ys[5] = {s.q1, s.q1, s.q3, s.q3, s.q1};
  plcol0(kFill);
  plfill(4, xs, ys);
  plcol0(kBlack);
  plwidth(1.5);
  plline(5, xs, ys);
  line(x, s.q3, x, s.whisker_high);
  line(x, s.q1, x, s.whisker_low);
  line(x - kCap, s.whisker_high, x + kCap, s.whisker_high);
  line(x - kCap, s.whisker_low, x + kCap, s.whisker_low);
  plcol0(kMedian);
  plwidth(3.0);
  line(x - kHalf, s.median, x + kHalf, s.median);
  plwidth(1.0);
  if (!s.outliers.empty()) {
    plcol0(kOutlier);
    std::vector<PLFLT> ox(s.outliers.size(), x);
    std::vector<PLFLT> oy(s.outliers.begin(), s.outliers.end());
    plpoin(static_cast<PLINT>(ox.size()), ox.data(), oy.data(), 4);
  }
}

cv::Mat render(const BoxPlot& plot, const std::vector<BoxStats>& boxes, int width, int height) {
  double lo = 0, hi = 0;  // the axis starts at 0: errors and times read best from zero
  for (const BoxStats& s : boxes) {
    lo = std::min({lo, s.whisker_low, s.outliers.empty() ? lo : s.outliers.front()});
    hi = std::max({hi, s.whisker_high, s.outliers.empty() ? hi : s.outliers.back()});
  }
  if (hi - lo < 1e-9) hi = lo + 1.0;
  hi += 0.08 * (hi - lo);
  const double x0 = 0.4, x1 = static_cast<double>(boxes.size()) + 0.6;

  return drawPlplotPage(width, height, kPalette, [&] {
    plvpor(0.1, 0.97, 0.15, 0.9);
    plwind(x0, x1, lo, hi);
    plcol0(kGrid);
    plbox("", 0.0, 0, "g", 0.0, 0);
    plcol0(kBlack);
    plbox("bc", 0.0, 0, "bcnstv", 0.0, 0);
    pllab("", plot.y_label.c_str(), plot.title.c_str());
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const double x = static_cast<double>(i + 1);
      drawBox(x, boxes[i]);
      plcol0(kBlack);
      // The label and the count on two lines: three labels side by side fit at 900 px.
      const std::string count = fmt::format("n = {}", plot.values[i].size());
      plmtex("b", 1.8, (x - x0) / (x1 - x0), 0.5, plot.labels[i].c_str());
      plmtex("b", 3.3, (x - x0) / (x1 - x0), 0.5, count.c_str());
    }
  });
}

}  // namespace

double quantile(std::span<const double> values, double q) {
  if (values.empty()) throw Error("quantile: no values");
  if (!(q >= 0 && q <= 1)) throw Error(fmt::format("quantile: q = {} is not in [0, 1]", q));
  return sortedQuantile(sorted(values), q);
}

BoxStats boxStats(std::span<const double> values) {
  if (values.empty()) throw Error("box plot: a box without values");
  const std::vector<double> v = sorted(values);
  BoxStats s;
  s.q1 = sortedQuantile(v, 0.25);
  s.median = sortedQuantile(v, 0.5);
  s.q3 = sortedQuantile(v, 0.75);
  const double iqr = s.q3 - s.q1;
  const double low_fence = s.q1 - 1.5 * iqr, high_fence = s.q3 + 1.5 * iqr;
  s.whisker_low = s.q1;
  s.whisker_high = s.q3;
  for (double x : v) {
    if (x < low_fence || x > high_fence) {
      s.outliers.push_back(x);
      continue;
    }
    s.whisker_low = std::min(s.whisker_low, x);
    s.whisker_high = std::max(s.whisker_high, x);
  }
  return s;
}

void BoxPlotOptions::validate() const {
  if (width < 100 || width > 8000)
    throw Error::inOptions("BoxPlotOptions", "width",
                           fmt::format("{} is not in [100, 8000]", width));
  if (height < 100 || height > 8000)
    throw Error::inOptions("BoxPlotOptions", "height",
                           fmt::format("{} is not in [100, 8000]", height));
}

std::string renderBoxPlotPng(const BoxPlot& plot, const BoxPlotOptions& options) {
  options.validate();
  if (plot.labels.size() != plot.values.size())
    throw Error(fmt::format("box plot \"{}\": {} labels for {} boxes", plot.title,
                            plot.labels.size(), plot.values.size()));
  if (plot.values.empty()) throw Error(fmt::format("box plot \"{}\": no boxes", plot.title));
  std::vector<BoxStats> boxes;
  for (const std::vector<double>& v : plot.values)
    boxes.push_back(boxStats(v));
  const cv::Mat image = render(plot, boxes, options.width, options.height);
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", image, bytes))
    throw Error(fmt::format("box plot \"{}\": PNG encoding failed", plot.title));
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace sarpd::study
