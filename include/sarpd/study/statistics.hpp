#pragma once

// The statistics of the user study (paper §IV): mean, sample standard deviation and the two-sided
// paired t-test the paper reports.

#include <cstddef>
#include <span>

namespace sarpd::study {

/// The arithmetic mean; sarpd::Error when there are no values.
[[nodiscard]] double mean(std::span<const double> values);

/// The sample standard deviation (divides by n - 1); sarpd::Error for fewer than 2 values.
[[nodiscard]] double sampleStandardDeviation(std::span<const double> values);

struct PairedTTest {
  std::size_t n = 0;           ///< number of pairs
  double mean_difference = 0;  ///< mean of a[i] - b[i]
  double sd_difference = 0;    ///< sample standard deviation of a[i] - b[i]
  /// mean_difference / (sd_difference / sqrt(n)). When all differences are equal (sd 0): +-inf
  /// with the sign of mean_difference when that is not 0, and 0 when every difference is 0.
  double t = 0;
  double df = 0;  ///< n - 1
  /// Two-sided p of t under Student's t with df degrees of freedom, 2 P(T > |t|). When all
  /// differences are equal: 0 when they are not 0 (the difference is certain), 1 when they are
  /// all 0 (no difference at all).
  double p_two_sided = 1;
};

/// The two-sided paired t-test of a against b (pairs a[i], b[i]). sarpd::Error when the sizes
/// differ, there are fewer than 2 pairs or a value is not finite.
[[nodiscard]] PairedTTest pairedTTest(std::span<const double> a, std::span<const double> b);

}  // namespace sarpd::study
