#pragma once

// Random inputs shared by the geometry tests.

#include <random>

#include <sarpd/geometry/se3.hpp>
#include <sarpd/geometry/so3.hpp>
#include <sarpd/testing/jacobian_check.hpp>

namespace sarpd::geometry::test {

/// A rotation vector with angle up to max_angle (< pi keeps Log unambiguous).
inline Vec3 randomRotationVector(std::mt19937& rng, double max_angle = 3.0) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, max_angle);
  return Vec3(n(rng), n(rng), n(rng)).normalized() * u(rng);
}

inline Mat3 randomRotation(std::mt19937& rng) {
  return so3Exp(randomRotationVector(rng));
}

inline Vec6 randomTangent(std::mt19937& rng, double max_angle = 3.0) {
  Vec6 tau;
  tau << sarpd::testing::uniformVector(rng, 3, -1.0, 1.0), randomRotationVector(rng, max_angle);
  return tau;
}

inline Pose randomPose(std::mt19937& rng) {
  return se3Exp(randomTangent(rng));
}

}  // namespace sarpd::geometry::test
