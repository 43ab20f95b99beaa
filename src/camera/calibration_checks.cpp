#include "calibration_checks.hpp"

#include <cmath>
#include <string>
#include <utility>

#include <fmt/format.h>

#include <sarpd/geometry/so3.hpp>

namespace sarpd::camera::detail {

namespace {

// Rotation matrices in calibration files are printed with 6 to 17 digits.
constexpr double kRotationTolerance = 1e-5;

}  // namespace

ErrorAt errorInFile(std::string file) {
  return [file = std::move(file)](std::string_view field, std::string_view problem) {
    return Error::inFile(file, field, problem);
  };
}

ErrorAt errorInOptions(std::string type) {
  return [type = std::move(type)](std::string_view field, std::string_view problem) {
    return Error::inOptions(type, field, problem);
  };
}

std::string formatNumber(double value) {
  return std::isnan(value) ? std::string("NaN") : fmt::format("{}", value);
}

void requireFinite(const Eigen::MatrixXd& M, std::string_view field, const ErrorAt& error_at) {
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    for (Eigen::Index c = 0; c < M.cols(); ++c) {
      if (!std::isfinite(M(r, c)))
        throw error_at(fmt::format("{}[{}]", field, r * M.cols() + c),
                       fmt::format("expected a finite number, got {}", formatNumber(M(r, c))));
    }
  }
}

Intrinsics intrinsicsFromMatrix(const Eigen::Matrix3d& K, std::string_view field,
                                const ErrorAt& error_at) {
  requireFinite(K, field, error_at);
  if (K(0, 1) != 0.0)
    throw error_at(field, fmt::format("non-zero skew K[0][1] = {} is not supported", K(0, 1)));
  if (K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0)
    throw error_at(field, fmt::format("expected a camera matrix [fx 0 cx; 0 fy cy; 0 0 1], got "
                                      "[{} {} {}; {} {} {}; {} {} {}]",
                                      K(0, 0), K(0, 1), K(0, 2), K(1, 0), K(1, 1), K(1, 2), K(2, 0),
                                      K(2, 1), K(2, 2)));
  if (!(K(0, 0) > 0.0) || !(K(1, 1) > 0.0))
    throw error_at(field, fmt::format("focal lengths must be positive, got fx = {}, fy = {}",
                                      K(0, 0), K(1, 1)));
  return {K(0, 0), K(1, 1), K(0, 2), K(1, 2)};
}

Distortion distortionFromCoefficients(DistortionModel model, const Eigen::VectorXd& coefficients,
                                      std::string_view field, const ErrorAt& error_at) {
  requireFinite(coefficients, field, error_at);
  const Eigen::Index n = coefficients.size();
  Distortion D;
  D.model = model;
  switch (model) {
    case DistortionModel::kNone:
      if (!coefficients.isZero(0.0))
        throw error_at(field, "distortion model none needs all coefficients 0");
      return D;
    case DistortionModel::kPlumbBob:
      if (n != 4 && n != 5)
        throw error_at(
            field,
            fmt::format("plumb_bob takes 4 or 5 coefficients (k1 k2 p1 p2 [k3]), got {}", n));
      break;
    case DistortionModel::kRationalPolynomial:
      if (n != 8)
        throw error_at(field, fmt::format("rational_polynomial takes 8 coefficients (k1 k2 p1 p2 "
                                          "k3 k4 k5 k6), got {}",
                                          n));
      break;
  }
  for (Eigen::Index i = 0; i < n; ++i)
    D.k[static_cast<std::size_t>(i)] = coefficients[i];
  return D;
}

DistortionModel distortionModelForCount(Eigen::Index count, std::string_view field,
                                        const ErrorAt& error_at) {
  if (count == 4 || count == 5) return DistortionModel::kPlumbBob;
  if (count == 8) return DistortionModel::kRationalPolynomial;
  throw error_at(field, fmt::format("expected 4, 5 or 8 distortion coefficients, got {}", count));
}

Eigen::VectorXd coefficientsToWrite(const Distortion& D) {
  const int n = D.model == DistortionModel::kRationalPolynomial ? 8 : 5;
  Eigen::VectorXd k(n);
  for (int i = 0; i < n; ++i)
    k[i] = D.k[static_cast<std::size_t>(i)];
  if (D.model == DistortionModel::kNone) k.setZero();
  return k;
}

Eigen::Matrix3d rotationFromMatrix(const Eigen::Matrix3d& R, std::string_view field,
                                   const ErrorAt& error_at) {
  requireFinite(R, field, error_at);
  if (!geometry::isRotation(R, kRotationTolerance))
    throw error_at(field, fmt::format("not a rotation matrix (|R^T R - I| = {:.3g}, det = {:.6g})",
                                      (R.transpose() * R - Eigen::Matrix3d::Identity()).norm(),
                                      R.determinant()));
  return geometry::so3Orthonormalize(R);
}

}  // namespace sarpd::camera::detail
