// Hand-eye calibration with a checkerboard on the tool (hand_eye_calibration.hpp; eq. 9-10).

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <fmt/format.h>
#include <opencv2/calib3d.hpp>

#include <sarpd/calibration/hand_eye_calibration.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/geometry/so3.hpp>

#include "board_reprojection_cost.hpp"
#include "view_rejection.hpp"

namespace sarpd::calibration {

using geometry::Mat3;
using geometry::Pose;
using geometry::Vec2;
using geometry::Vec3;

void HandEyeCalibrationOptions::validate() const {
  constexpr const char* kOptions = "HandEyeCalibrationOptions";
  const auto positive = [&](const char* field, double v) {
    if (!(std::isfinite(v) && v > 0.0))
      throw Error::inOptions(kOptions, field, fmt::format("must be finite and > 0, got {}", v));
  };
  positive("huber_px", huber_px);
  positive("max_image_rms_px", max_image_rms_px);
  positive("max_pnp_rms_px", max_pnp_rms_px);
  positive("right_match_px", right_match_px);
  positive("agree_translation_m", agree_translation_m);
  positive("agree_rotation_rad", agree_rotation_rad);
  positive("min_rotation_spread_rad", min_rotation_spread_rad);
  positive("min_second_axis_share", min_second_axis_share);
  if (!(std::isfinite(image_rms_factor) && image_rms_factor >= 1.0))
    throw Error::inOptions(kOptions, "image_rms_factor",
                           fmt::format("must be >= 1, got {}", image_rms_factor));
  if (min_images < 3)
    throw Error::inOptions(kOptions, "min_images", fmt::format("must be >= 3, got {}", min_images));
  if (max_iterations < 1)
    throw Error::inOptions(kOptions, "max_iterations",
                           fmt::format("must be >= 1, got {}", max_iterations));
}

Mat3 meanRotation(std::span<const Mat3> rotations) {
  if (rotations.empty()) return Mat3::Identity();
  Mat3 sum = Mat3::Zero();
  for (const Mat3& R : rotations)
    sum += R;
  const Eigen::JacobiSVD<Mat3> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  Mat3 mean = svd.matrixU() * D * svd.matrixV().transpose();
  // Karcher steps: the chordal mean is close; these make it the geodesic (L2 on SO(3)) one.
  for (int step = 0; step < 20; ++step) {
    Vec3 delta = Vec3::Zero();
    for (const Mat3& R : rotations)
      delta += geometry::so3Minus(R, mean);
    delta /= static_cast<double>(rotations.size());
    mean = geometry::so3Plus(mean, delta);
    if (delta.norm() < 1e-13) break;
  }
  return mean;
}

double reprojectionRms(const camera::CameraModel& camera, const CheckerboardSpec& board,
                       double square_m, const Pose& T_cam_base, const Pose& T_base_link,
                       const Pose& T_link_board, const std::vector<Vec2>& corners_px) {
  const std::vector<Vec3> corners = boardCorners(board, square_m);
  const Pose T_cam_board = T_cam_base * T_base_link * T_link_board;
  double sum = 0.0;
  for (std::size_t i = 0; i < corners.size() && i < corners_px.size(); ++i) {
    const std::optional<Vec2> uv = camera::project(camera, T_cam_board * corners[i]);
    if (!uv) return std::numeric_limits<double>::infinity();
    sum += (*uv - corners_px[i]).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, corners_px.size())));
}

namespace {

struct PnpView {
  Pose T_cam_board = Pose::Identity();
  double rms_px = 0.0;
};

/// PnP of the corners on the undistorted normalised plane (IPPE, then refined by
/// Levenberg-Marquardt); nullopt where OpenCV fails.
std::optional<PnpView> boardPose(const camera::CameraModel& camera, const CheckerboardSpec& board,
                                 const std::vector<Vec2>& corners_px) {
  const std::vector<Vec3> model = boardCorners(board);
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> normalised;
  for (std::size_t i = 0; i < model.size(); ++i) {
    const std::optional<Vec2> xy = camera::undistortToNormalized(camera, corners_px[i]);
    if (!xy) return std::nullopt;
    object.emplace_back(model[i].x(), model[i].y(), model[i].z());
    normalised.emplace_back(xy->x(), xy->y());
  }
  cv::Mat rvec;
  cv::Mat tvec;
  try {
    if (!cv::solvePnP(object, normalised, cv::Mat::eye(3, 3, CV_64F), cv::noArray(), rvec, tvec,
                      false, cv::SOLVEPNP_IPPE))
      return std::nullopt;
    cv::solvePnPRefineLM(object, normalised, cv::Mat::eye(3, 3, CV_64F), cv::noArray(), rvec, tvec);
  } catch (const cv::Exception&) {
    return std::nullopt;
  }
  const Vec3 r(rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2));
  PnpView view;
  view.T_cam_board.linear() = geometry::so3Exp(r);
  view.T_cam_board.translation() = Vec3(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  view.rms_px = reprojectionRms(camera, board, board.square_m, Pose::Identity(), Pose::Identity(),
                                view.T_cam_board, corners_px);
  if (!std::isfinite(view.rms_px)) return std::nullopt;
  return view;
}

double angleBetween(const Mat3& a, const Mat3& b) {
  return geometry::so3Minus(a, b).norm();
}

/// The rotations of the board's link over the used images must turn about two axes at least:
/// with one pose (or one axis) the hand-eye and the mounting trade against each other (AX = XB).
void checkRotationSpread(std::span<const Mat3> rotations, const HandEyeCalibrationOptions& o) {
  const Mat3 mean = meanRotation(rotations);
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  double spread = 0.0;
  for (std::size_t i = 0; i < rotations.size(); ++i) {
    const Vec3 w = geometry::so3Minus(rotations[i], mean);
    scatter += w * w.transpose();
    for (std::size_t j = 0; j < i; ++j)
      spread = std::max(spread, angleBetween(rotations[i], rotations[j]));
  }
  if (spread < o.min_rotation_spread_rad)
    throw Error(fmt::format(
        "the {} usable captures hold the tool in one pose (its rotations span {:.2f} deg; at least "
        "{:.1f} deg about two axes are needed): move the arm between captures",
        rotations.size(), spread * 180.0 / M_PI, o.min_rotation_spread_rad * 180.0 / M_PI));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  const Eigen::Vector3d l = eig.eigenvalues();  // increasing
  if (l(1) < o.min_second_axis_share * l(2))
    throw Error(fmt::format(
        "the {} usable captures turn the tool about one axis only (second axis {:.2f} % of the "
        "turning): the hand-eye along that axis cannot be found; vary the arm's yaw, pitch and "
        "the tool's roll",
        rotations.size(), 100.0 * l(1) / l(2)));
}

/// Both overloads: `rig` non-null adds the right images.
HandEyeCalibrationResult calibrate(const camera::CameraModel& camera, const camera::StereoRig* rig,
                                   const BoardMount& design,
                                   std::span<const CaptureObservation> captures,
                                   const HandEyeCalibrationOptions& options) {
  options.validate();
  design.board.validate();
  camera.validate();
  const CheckerboardSpec& board = design.board;
  HandEyeCalibrationResult result;
  result.images.resize(captures.size());

  // Step 1: PnP per image, both readings, and each reading's hand-eye estimate.
  struct Candidate {
    std::size_t image;
    bool reversed;
    PnpView view;
    Pose T_cam_base;
  };
  std::vector<Candidate> candidates;
  std::size_t found = 0;
  for (std::size_t j = 0; j < captures.size(); ++j) {
    ImageReport& report = result.images[j];
    const auto& corners = captures[j].corners_px;
    if (!corners) {
      report.reason = "board not found";
      continue;
    }
    if (static_cast<int>(corners->size()) != board.cornerCount()) {
      report.reason =
          fmt::format("{} corners, the board has {}", corners->size(), board.cornerCount());
      continue;
    }
    ++found;
    bool any = false;
    for (const bool reversed : {false, true}) {
      const std::vector<Vec2> reading = reversed ? reversedCorners(*corners) : *corners;
      const std::optional<PnpView> view = boardPose(camera, board, reading);
      if (!view) continue;
      report.pnp_rms_px = view->rms_px;
      if (view->rms_px > options.max_pnp_rms_px) continue;
      any = true;
      candidates.push_back(
          {j, reversed, *view,
           view->T_cam_board * (captures[j].T_base_link * design.T_link_board).inverse()});
    }
    if (!any)
      report.reason = fmt::format("PnP failed or fits badly (RMS {:.2f} px > {:.2f} px)",
                                  report.pnp_rms_px, options.max_pnp_rms_px);
  }
  if (found == 0)
    throw Error(
        fmt::format("the board ({}x{} inner corners) was not found in any of the {} images: "
                    "check --board and that the images show it whole",
                    board.cols, board.rows, captures.size()));

  const auto agree = [&](const Pose& a, const Pose& b) {
    return (a.translation() - b.translation()).norm() <= options.agree_translation_m &&
           angleBetween(a.linear(), b.linear()) <= options.agree_rotation_rad;
  };
  const auto distance = [&](const Pose& a, const Pose& b) {
    return (a.translation() - b.translation()).norm() / options.agree_translation_m +
           angleBetween(a.linear(), b.linear()) / options.agree_rotation_rad;
  };
  // The reference: the candidate that the most other images agree with.
  std::size_t best = 0;
  std::size_t best_votes = 0;
  for (std::size_t a = 0; a < candidates.size(); ++a) {
    std::vector<bool> voted(captures.size(), false);
    std::size_t votes = 0;
    for (const Candidate& b : candidates)
      if (b.image != candidates[a].image && !voted[b.image] &&
          agree(candidates[a].T_cam_base, b.T_cam_base)) {
        voted[b.image] = true;
        ++votes;
      }
    if (votes > best_votes || a == 0) {
      best = a;
      best_votes = std::max(votes, best_votes);
    }
  }
  std::vector<std::optional<Candidate>> chosen(captures.size());
  if (!candidates.empty()) {
    const Pose reference = candidates[best].T_cam_base;
    for (const Candidate& c : candidates) {
      std::optional<Candidate>& slot = chosen[c.image];
      if (!slot || distance(c.T_cam_base, reference) < distance(slot->T_cam_base, reference))
        slot = c;
    }
    for (std::size_t j = 0; j < captures.size(); ++j) {
      if (!chosen[j]) continue;
      ImageReport& report = result.images[j];
      report.reversed = chosen[j]->reversed;
      report.pnp_rms_px = chosen[j]->view.rms_px;
      report.T_cam_base_single = chosen[j]->T_cam_base;
      report.T_cam_board = chosen[j]->view.T_cam_board;
      report.corners_px =
          report.reversed ? reversedCorners(*captures[j].corners_px) : *captures[j].corners_px;
      if (!agree(chosen[j]->T_cam_base, reference)) {
        report.reason = fmt::format(
            "its hand-eye estimate is {:.1f} mm and {:.1f} deg from the others' (do its joints "
            "belong to this image?)",
            1e3 * (chosen[j]->T_cam_base.translation() - reference.translation()).norm(),
            angleBetween(chosen[j]->T_cam_base.linear(), reference.linear()) * 180.0 / M_PI);
        chosen[j].reset();
      }
    }
  }

  std::vector<std::size_t> used;
  for (std::size_t j = 0; j < captures.size(); ++j)
    if (chosen[j]) used.push_back(j);
  const auto requireEnough = [&] {
    if (static_cast<int>(used.size()) >= options.min_images) return;
    std::string reasons;
    for (std::size_t j = 0; j < captures.size(); ++j)
      if (!result.images[j].reason.empty())
        reasons += fmt::format("; image {}: {}", j, result.images[j].reason);
    throw Error(fmt::format("only {} usable images of {} (at least {} are needed){}", used.size(),
                            captures.size(), options.min_images, reasons));
  };
  requireEnough();
  {
    std::vector<Mat3> rotations;
    for (const std::size_t j : used)
      rotations.push_back(captures[j].T_base_link.linear());
    checkRotationSpread(rotations, options);
  }

  // Step 2: the average of the per-image estimates.
  {
    std::vector<Mat3> rotations;
    Vec3 t = Vec3::Zero();
    for (const std::size_t j : used) {
      rotations.push_back(chosen[j]->T_cam_base.linear());
      t += chosen[j]->T_cam_base.translation();
    }
    result.T_cam_base_initial.linear() = meanRotation(rotations);
    result.T_cam_base_initial.translation() = t / static_cast<double>(used.size());
  }
  // The right images' readings: the end whose first corner lies where the left PnP puts it.
  if (rig != nullptr) {
    const Vec3 first = boardCorners(board).front();
    for (const std::size_t j : used) {
      const auto& right = captures[j].right_corners_px;
      if (!right || static_cast<int>(right->size()) != board.cornerCount()) continue;
      const std::optional<Vec2> predicted =
          camera::project(rig->right, rig->T_right_left * chosen[j]->view.T_cam_board * first);
      if (!predicted) continue;
      const double as_found = (right->front() - *predicted).norm();
      const double reversed = (right->back() - *predicted).norm();
      if (std::min(as_found, reversed) > options.right_match_px) continue;
      ImageReport& report = result.images[j];
      report.right_corners_px = as_found <= reversed ? *right : reversedCorners(*right);
      report.right_used = true;
    }
  }
  // An image's RMS: over its left corners, and its right ones where used.
  const auto imageRms = [&](std::size_t j, double square_m, const Pose& T_cam_base,
                            const Pose& T_link_board) {
    const ImageReport& report = result.images[j];
    const double left = reprojectionRms(camera, board, square_m, T_cam_base,
                                        captures[j].T_base_link, T_link_board, report.corners_px);
    if (!report.right_used) return left;
    const double right =
        reprojectionRms(rig->right, board, square_m, rig->T_right_left * T_cam_base,
                        captures[j].T_base_link, T_link_board, report.right_corners_px);
    return std::sqrt(0.5 * (left * left + right * right));
  };
  {
    double sum = 0.0;
    for (const std::size_t j : used) {
      const double rms =
          imageRms(j, board.square_m, result.T_cam_base_initial, design.T_link_board);
      sum += rms * rms;
    }
    result.initial_rms_px = std::sqrt(sum / static_cast<double>(used.size()));
  }

  // Step 3: eq. 10 over the hand-eye, the mounting error and the square size, robustly; images
  // far off the fit are rejected and the fit rerun.
  std::array<double, 6> hand_eye{};
  std::array<double, 6> mount{};
  double square = board.square_m;
  const std::vector<Vec3> corners_squares = boardCorners(board, 1.0);
  for (int round = 0; round < 3; ++round) {
    ceres::Problem problem;
    const auto addCorners = [&](const camera::CameraModel& eye, const Pose& T_eye_cam,
                                std::size_t j, const std::vector<Vec2>& reading) {
      for (std::size_t i = 0; i < reading.size(); ++i)
        problem.AddResidualBlock(
            new detail::BoardReprojectionCost(eye, result.T_cam_base_initial,
                                              captures[j].T_base_link, design.T_link_board,
                                              corners_squares[i], reading[i], T_eye_cam),
            new ceres::HuberLoss(options.huber_px), hand_eye.data(), mount.data(), &square);
    };
    for (const std::size_t j : used) {
      const ImageReport& report = result.images[j];
      addCorners(camera, Pose::Identity(), j, report.corners_px);
      if (report.right_used) addCorners(rig->right, rig->T_right_left, j, report.right_corners_px);
    }
    if (!options.estimate_mount) problem.SetParameterBlockConstant(mount.data());
    if (!options.estimate_square) problem.SetParameterBlockConstant(&square);
    if (options.estimate_square) {
      problem.SetParameterLowerBound(&square, 0, 0.5 * board.square_m);
      problem.SetParameterUpperBound(&square, 0, 2.0 * board.square_m);
    }
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::DENSE_QR;
    solver.max_num_iterations = options.max_iterations;
    solver.function_tolerance = 1e-14;
    solver.gradient_tolerance = 1e-14;
    solver.parameter_tolerance = 1e-14;
    solver.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    result.iterations += static_cast<int>(summary.iterations.size());
    if (!summary.IsSolutionUsable())
      throw Error(fmt::format("the hand-eye solve failed: {}", summary.message));

    result.T_cam_base = detail::perturbed(result.T_cam_base_initial, hand_eye.data());
    result.T_link_board = detail::perturbed(design.T_link_board, mount.data());
    result.square_m = square;
    std::vector<double> rms;
    for (const std::size_t j : used) {
      result.images[j].rms_px = imageRms(j, square, result.T_cam_base, result.T_link_board);
      rms.push_back(result.images[j].rms_px);
    }
    const detail::ViewRejection rejection =
        detail::rejectViews(rms, options.max_image_rms_px, options.image_rms_factor);
    std::vector<std::size_t> kept;
    for (const std::size_t k : rejection.kept)
      kept.push_back(used[k]);
    for (const auto& [k, reason] : rejection.rejected)
      result.images[used[k]].reason = reason;
    if (kept.size() == used.size()) break;
    used = kept;
    requireEnough();
  }

  double sum = 0.0;
  std::size_t corners = 0;
  for (const std::size_t j : used) {
    result.images[j].used = true;
    const std::size_t n =
        static_cast<std::size_t>(board.cornerCount()) * (result.images[j].right_used ? 2U : 1U);
    sum += result.images[j].rms_px * result.images[j].rms_px * static_cast<double>(n);
    corners += n;
  }
  for (ImageReport& report : result.images)
    if (!report.used) {
      report.right_used = false;
      report.right_corners_px.clear();
    }
  result.used = used.size();
  result.rms_px = std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, corners)));
  return result;
}

}  // namespace

HandEyeCalibrationResult calibrateHandEye(const camera::CameraModel& camera,
                                          const BoardMount& design,
                                          std::span<const CaptureObservation> captures,
                                          const HandEyeCalibrationOptions& options) {
  return calibrate(camera, nullptr, design, captures, options);
}

HandEyeCalibrationResult calibrateHandEye(const camera::StereoRig& rig, const BoardMount& design,
                                          std::span<const CaptureObservation> captures,
                                          const HandEyeCalibrationOptions& options) {
  rig.right.validate();
  return calibrate(rig.left, &rig, design, captures, options);
}

}  // namespace sarpd::calibration
