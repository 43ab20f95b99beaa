#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/study/statistics.hpp>

namespace sarpd::study {

double mean(std::span<const double> values) {
  if (values.empty()) throw Error("mean: no values");
  double sum = 0;
  for (double v : values)
    sum += v;
  return sum / static_cast<double>(values.size());
}

double sampleStandardDeviation(std::span<const double> values) {
  if (values.size() < 2)
    throw Error(
        fmt::format("sample standard deviation: needs 2 values or more, got {}", values.size()));
  // Two passes: the squares of deviations from the mean, not the difference of large sums.
  const double m = mean(values);
  double sum = 0;
  for (double v : values)
    sum += (v - m) * (v - m);
  return std::sqrt(sum / static_cast<double>(values.size() - 1));
}

PairedTTest pairedTTest(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size())
    throw Error(fmt::format("paired t-test: {} values against {}; the pairs must match", a.size(),
                            b.size()));
  if (a.size() < 2)
    throw Error(fmt::format("paired t-test: needs 2 pairs or more, got {}", a.size()));
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(b[i]))
      throw Error(fmt::format("paired t-test: pair {} ({}, {}) is not finite", i + 1, a[i], b[i]));
    d[i] = a[i] - b[i];
  }
  PairedTTest r;
  r.n = d.size();
  r.df = static_cast<double>(r.n - 1);
  r.mean_difference = mean(d);
  // Equal differences are tested exactly: their computed sd may come out as 1e-17 instead of 0,
  // which would give an arbitrary huge t instead of the defined limit.
  if (std::all_of(d.begin(), d.end(), [&](double v) { return v == d.front(); })) {
    r.mean_difference = d.front();
    r.sd_difference = 0;
    if (d.front() == 0) {
      r.t = 0;
      r.p_two_sided = 1;
    } else {
      r.t = std::copysign(std::numeric_limits<double>::infinity(), d.front());
      r.p_two_sided = 0;
    }
    return r;
  }
  r.sd_difference = sampleStandardDeviation(d);
  r.t = r.mean_difference / (r.sd_difference / std::sqrt(static_cast<double>(r.n)));
  const boost::math::students_t_distribution<double> dist(r.df);
  // The upper tail by complement: 1 - cdf(|t|) would lose every digit of a tiny p.
  r.p_two_sided = 2 * boost::math::cdf(boost::math::complement(dist, std::fabs(r.t)));
  return r;
}

}  // namespace sarpd::study
