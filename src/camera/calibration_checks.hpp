#pragma once

// Checks shared by the calibration readers (ROS camera_info YAML, OpenCV FileStorage) and the
// CameraInfo conversions. Each takes an ErrorAt that turns (field, problem) into the sarpd::Error
// to throw, so a reader names its file ("left.yaml: camera_matrix.data: ...") and an in-memory
// conversion names its struct ("CameraInfo[left].camera_matrix: ...").

#include <functional>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/common/error.hpp>

namespace sarpd::camera::detail {

using ErrorAt = std::function<Error(std::string_view field, std::string_view problem)>;

/// Error::inFile(file, field, problem).
[[nodiscard]] ErrorAt errorInFile(std::string file);
/// Error::inOptions(type, field, problem).
[[nodiscard]] ErrorAt errorInOptions(std::string type);

/// A number for a message: NaN as "NaN" (fmt would print a sign), others in shortest form.
[[nodiscard]] std::string formatNumber(double value);

/// Every entry finite, else names the first bad one as field[i] (row-major index).
void requireFinite(const Eigen::MatrixXd& M, std::string_view field, const ErrorAt& error_at);

/// K = [fx 0 cx; 0 fy cy; 0 0 1] with finite fx, fy > 0: no skew, nothing else off the pattern.
[[nodiscard]] Intrinsics intrinsicsFromMatrix(const Eigen::Matrix3d& K, std::string_view field,
                                              const ErrorAt& error_at);

/// The coefficients of `model` from a list in OpenCV order. plumb_bob takes 4 (k3 = 0) or 5,
/// rational_polynomial 8, none any number as long as all are 0.
[[nodiscard]] Distortion distortionFromCoefficients(DistortionModel model,
                                                    const Eigen::VectorXd& coefficients,
                                                    std::string_view field,
                                                    const ErrorAt& error_at);

/// The model OpenCV means by a coefficient count: 4 or 5 plumb_bob, 8 rational_polynomial.
[[nodiscard]] DistortionModel distortionModelForCount(Eigen::Index count, std::string_view field,
                                                      const ErrorAt& error_at);

/// The coefficients to write for a distortion: the model's 5 or 8 (kNone as 5 zeros).
[[nodiscard]] Eigen::VectorXd coefficientsToWrite(const Distortion& D);

/// A rotation to 1e-5 (files round their numbers), returned projected onto SO(3).
[[nodiscard]] Eigen::Matrix3d rotationFromMatrix(const Eigen::Matrix3d& R, std::string_view field,
                                                 const ErrorAt& error_at);

}  // namespace sarpd::camera::detail
