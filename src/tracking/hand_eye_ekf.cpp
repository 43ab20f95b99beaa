// The hand-eye EKF (hand_eye_ekf.hpp).

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/tracking/hand_eye_ekf.hpp>

namespace sarpd::tracking {

namespace {

constexpr const char* kOptions = "HandEyeEkfOptions";

void requirePositive(double v, const char* field) {
  if (!(std::isfinite(v) && v > 0.0))
    throw Error::inOptions(kOptions, field, fmt::format("must be finite and > 0, got {}", v));
}

Mat6 diagonal(double translation, double rotation) {
  Vec6 d;
  d << translation, translation, translation, rotation, rotation, rotation;
  return d.asDiagonal();
}

}  // namespace

void HandEyeEkfOptions::validate() const {
  requirePositive(sigma_translation_per_sqrt_s, "sigma_translation_per_sqrt_s");
  requirePositive(sigma_rotation_per_sqrt_s, "sigma_rotation_per_sqrt_s");
  requirePositive(initial_sigma_translation_m, "initial_sigma_translation_m");
  requirePositive(initial_sigma_rotation_rad, "initial_sigma_rotation_rad");
  requirePositive(sigma_pixel, "sigma_pixel");
  requirePositive(gate_chi2, "gate_chi2");
  requirePositive(gate_chi2_line, "gate_chi2_line");
}

HandEyeEkfState initialHandEyeState(const Pose& T_cam_base_calib,
                                    const HandEyeEkfOptions& options) {
  options.validate();
  HandEyeEkfState s;
  s.T_cam_base = T_cam_base_calib;
  s.P = diagonal(options.initial_sigma_translation_m * options.initial_sigma_translation_m,
                 options.initial_sigma_rotation_rad * options.initial_sigma_rotation_rad);
  return s;
}

void predictHandEye(HandEyeEkfState& state, double dt_s, const HandEyeEkfOptions& options) {
  if (!(std::isfinite(dt_s) && dt_s >= 0.0))
    throw Error(fmt::format("predictHandEye: dt must be finite and >= 0, got {}", dt_s));
  // A random walk: the mean stays, the covariance grows linearly in time.
  state.P +=
      dt_s * diagonal(options.sigma_translation_per_sqrt_s * options.sigma_translation_per_sqrt_s,
                      options.sigma_rotation_per_sqrt_s * options.sigma_rotation_per_sqrt_s);
}

void moveHandEyeCamera(HandEyeEkfState& state, const Pose& T_camnew_camold) {
  const Mat6 Ad = geometry::se3Adjoint(T_camnew_camold);
  state.T_cam_base = T_camnew_camold * state.T_cam_base;
  state.P = Ad * state.P * Ad.transpose();
}

HandEyeUpdateReport updateHandEye(HandEyeEkfState& state, const camera::CameraModel& camera,
                                  std::span<const KeypointMeasurement> keypoints,
                                  const HandEyeEkfOptions& options) {
  return updateHandEye(state, camera, Pose::Identity(), keypoints, options);
}

HandEyeUpdateReport updateHandEye(HandEyeEkfState& state, const camera::CameraModel& eye_camera,
                                  const Pose& T_eye_cam,
                                  std::span<const KeypointMeasurement> keypoints,
                                  const HandEyeEkfOptions& options) {
  HandEyeUpdateReport report;
  // T_eye_cam * Exp(delta) * T = Exp(Ad(T_eye_cam) delta) * (T_eye_cam * T): the eye's own
  // left-perturbation Jacobian times the adjoint is the one of the state's perturbation.
  const Pose T_eye_base = T_eye_cam * state.T_cam_base;
  const Mat6 Ad = geometry::se3Adjoint(T_eye_cam);
  const double r_var = options.sigma_pixel * options.sigma_pixel;
  // One row per scalar measurement: two for a keypoint, one for an edge point (its residual
  // along the edge's normal only).
  std::vector<Eigen::Matrix<double, 1, 6>> rows;
  std::vector<double> residuals;
  double sum_sq = 0.0;
  for (const KeypointMeasurement& k : keypoints) {
    const bool line = k.normal.has_value();
    if (!k.uv.allFinite() || !k.p_base.allFinite() || (line && !k.normal->allFinite())) {
      ++report.gated;
      continue;
    }
    geometry::Mat26 J_eye;
    const auto uv = camera::projectFromFrame(eye_camera, T_eye_base, k.p_base, nullptr, &J_eye);
    if (!uv) {
      ++report.not_in_view;
      continue;
    }
    const geometry::Mat26 J = J_eye * Ad;
    const Vec2 r = k.uv - *uv;
    if (line) {
      const Vec2 n = k.normal->normalized();
      const Eigen::Matrix<double, 1, 6> h = n.transpose() * J;
      const double rn = n.dot(r);
      const double S = (h * state.P * h.transpose())(0, 0) + r_var;
      if (!(rn * rn / S <= options.gate_chi2_line)) {
        ++report.gated;
        continue;
      }
      rows.push_back(h);
      residuals.push_back(rn);
      sum_sq += rn * rn;
      ++report.used;
      continue;
    }
    const Eigen::Matrix2d S = J * state.P * J.transpose() + r_var * Eigen::Matrix2d::Identity();
    // eq. of the gate: the squared Mahalanobis distance of the residual.
    const double d2 = r.dot(S.ldlt().solve(r));
    if (!(d2 <= options.gate_chi2)) {
      ++report.gated;
      continue;
    }
    rows.push_back(J.row(0));
    rows.push_back(J.row(1));
    residuals.push_back(r.x());
    residuals.push_back(r.y());
    sum_sq += r.squaredNorm();
    ++report.used;
  }
  if (report.used == 0) return report;
  report.rms_residual_px = std::sqrt(sum_sq / static_cast<double>(residuals.size()));

  const auto m = static_cast<Eigen::Index>(residuals.size());
  Eigen::MatrixXd H(m, 6);
  Eigen::VectorXd r(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    H.row(i) = rows[static_cast<std::size_t>(i)];
    r(i) = residuals[static_cast<std::size_t>(i)];
  }
  const Eigen::MatrixXd S = H * state.P * H.transpose() + r_var * Eigen::MatrixXd::Identity(m, m);
  const Eigen::LDLT<Eigen::MatrixXd> S_ldlt(S);
  // K = P H^T S^-1, through the symmetric solve.
  const Eigen::Matrix<double, 6, Eigen::Dynamic> K = S_ldlt.solve(H * state.P).transpose();
  const Vec6 delta = K * r;
  state.T_cam_base = geometry::se3Exp(delta) * state.T_cam_base;
  // Joseph form keeps P symmetric and positive definite whatever the rounding.
  const Mat6 I_KH = Mat6::Identity() - K * H;
  state.P = I_KH * state.P * I_KH.transpose() + r_var * K * K.transpose();
  state.P = 0.5 * (state.P + state.P.transpose());
  // The covariance was that of a perturbation of the old estimate; the shift by delta moves its
  // tangent space by the left Jacobian, which for the small steps of a tracker is the identity to
  // first order (left out, as in most error-state filters).
  return report;
}

Vec6 correctionOf(const HandEyeEkfState& state, const Pose& T_cam_base_calib) {
  return geometry::se3Log(state.T_cam_base * T_cam_base_calib.inverse());
}

}  // namespace sarpd::tracking
