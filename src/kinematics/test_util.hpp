#pragma once

// Shared by the kinematics tests: random joint values within limits and pose comparisons.

#include <random>

#include <gtest/gtest.h>

#include <sarpd/kinematics/psm.hpp>

namespace sarpd::kinematics::test {

/// Uniform joints within the PSM's limits, with the shaft end at least min_shaft_end beyond the
/// RCM (as ik() requires of a reachable configuration).
inline PsmJoints randomJoints(std::mt19937& rng, const Psm& psm, double min_shaft_end = 0.045) {
  PsmJoints q{};
  for (std::size_t i = 0; i < 6; ++i) {
    double lo = psm.lowerLimits()[i];
    if (i == 2) lo = std::max(lo, psm.insertionForShaftEnd(min_shaft_end));
    std::uniform_real_distribution<double> u(lo, psm.upperLimits()[i]);
    q[i] = u(rng);
  }
  return q;
}

inline ::testing::AssertionResult posesNear(const Pose& A, const Pose& B, double tol) {
  const double err = (A.matrix() - B.matrix()).cwiseAbs().maxCoeff();
  if (err <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "poses differ by " << err << " > " << tol << "\n"
                                       << A.matrix() << "\nvs\n"
                                       << B.matrix();
}

inline ::testing::AssertionResult vectorsNear(const Vec3& a, const Vec3& b, double tol) {
  const double err = (a - b).cwiseAbs().maxCoeff();
  if (err <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "(" << a.transpose() << ") vs (" << b.transpose()
                                       << "): off by " << err << " > " << tol;
}

}  // namespace sarpd::kinematics::test
