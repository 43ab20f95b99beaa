// The simulated hand-eye capture set (handeye_capture.hpp).

#include <chrono>
#include <cmath>
#include <random>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <sarpd/calibration/capture_planner.hpp>
#include <sarpd/calibration/capture_set.hpp>
#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/geometry/so3.hpp>
#include <sarpd/sim/handeye_capture.hpp>
#include <sarpd/sim/image_effects.hpp>

namespace sarpd::sim {

namespace fs = std::filesystem;
using geometry::Pose;
using geometry::Vec2;
using geometry::Vec3;

void HandEyeCaptureOptions::validate() const {
  constexpr const char* kOptions = "HandEyeCaptureOptions";
  world.validate();
  if (captures < 3 || captures > 500)
    throw Error::inOptions(kOptions, "captures",
                           fmt::format("must be in [3, 500], got {}", captures));
  if (glare_captures < 0 || glare_captures > captures)
    throw Error::inOptions(kOptions, "glare_captures",
                           fmt::format("must be in [0, captures], got {}", glare_captures));
  calibration::CheckerboardSpec{board_cols, board_rows, square_m}.validate();
  const auto in = [&](const char* field, double v, double lo, double hi) {
    if (!(std::isfinite(v) && v >= lo && v <= hi))
      throw Error::inOptions(kOptions, field,
                             fmt::format("must be in [{}, {}], got {}", lo, hi, v));
  };
  in("square_print_error", square_print_error, -0.1, 0.1);
  in("mount_tilt_deg", mount_tilt_deg, -60.0, 60.0);
  in("mount_error_mm", mount_error_mm, 0.0, 20.0);
  in("mount_error_deg", mount_error_deg, 0.0, 20.0);
  in("corner_noise_px", corner_noise_px, 0.0, 5.0);
  in("blur_sigma_px", blur_sigma_px, 0.0, 10.0);
  in("noise_sigma_grey", noise_sigma_grey, 0.0, 50.0);
}

namespace {

/// Undistorted normalised rays of a camera's sub-pixels (2 x 2 a pixel), computed once.
struct RayMap {
  int width = 0;
  int height = 0;
  std::vector<Vec2> xy;  ///< (2 height) x (2 width); NaN where the lens model has no preimage
};

RayMap rayMap(const camera::CameraModel& camera) {
  RayMap map{camera.width, camera.height, {}};
  map.xy.resize(static_cast<std::size_t>(4 * camera.width * camera.height));
  for (int v = 0; v < 2 * camera.height; ++v)
    for (int u = 0; u < 2 * camera.width; ++u) {
      const Vec2 px(0.5 * u - 0.25, 0.5 * v - 0.25);
      const std::optional<Vec2> xy = camera::undistortToNormalized(camera, px);
      map.xy[static_cast<std::size_t>(v * 2 * camera.width + u)] =
          xy ? *xy : Vec2(std::nan(""), std::nan(""));
    }
  return map;
}

/// The board drawn through the rays: corners displaced by `offsets` (board metres, one per
/// corner), a one-square white margin, tissue elsewhere.
cv::Mat drawBoard(const RayMap& rays, const calibration::CheckerboardSpec& board, double square,
                  const Pose& T_cam_board, const std::vector<Vec2>& offsets) {
  const Pose T_board_cam = T_cam_board.inverse();
  const Vec3 o = T_board_cam.translation();
  const geometry::Mat3 R = T_board_cam.linear();
  cv::Mat out(rays.height, rays.width, CV_8UC3);
  const cv::Vec3b tissue(71, 77, 184);
  // Each corner's neighbourhood moves with it: rigidly within 0.3 squares of the corner (what a
  // detector looks at), blending to none at 0.5 squares, where the next corner's begins.
  const auto offsetAt = [&](double bx, double by) -> Vec2 {
    const int c = static_cast<int>(std::lround(bx / square));
    const int r = static_cast<int>(std::lround(by / square));
    if (c < 0 || c >= board.cols || r < 0 || r >= board.rows) return Vec2::Zero();
    const double d = std::max(std::abs(bx / square - c), std::abs(by / square - r));
    const double w = d <= 0.3 ? 1.0 : d >= 0.5 ? 0.0 : 0.5 + 0.5 * std::cos(M_PI * (d - 0.3) / 0.2);
    return w * offsets[static_cast<std::size_t>(r * board.cols + c)];
  };
  for (int v = 0; v < rays.height; ++v)
    for (int u = 0; u < rays.width; ++u) {
      double sum = 0.0;
      int board_hits = 0;
      for (int k = 0; k < 4; ++k) {
        const Vec2& xy =
            rays.xy[static_cast<std::size_t>((2 * v + k / 2) * 2 * rays.width + 2 * u + k % 2)];
        if (!std::isfinite(xy.x())) continue;
        const Vec3 d = R * Vec3(xy.x(), xy.y(), 1.0);  // the ray in the board frame
        if (std::abs(d.z()) < 1e-12) continue;
        const double t = -o.z() / d.z();
        if (t <= 0.0) continue;
        double bx = o.x() + t * d.x();
        double by = o.y() + t * d.y();
        if (bx < -2.0 * square || bx > (board.cols + 1) * square || by < -2.0 * square ||
            by > (board.rows + 1) * square)
          continue;
        const Vec2 shift = offsetAt(bx, by);
        bx -= shift.x();
        by -= shift.y();
        const int i = static_cast<int>(std::floor(bx / square)) + 1;
        const int j = static_cast<int>(std::floor(by / square)) + 1;
        const bool inside = i >= 0 && i <= board.cols && j >= 0 && j <= board.rows;
        sum += inside && (i + j) % 2 == 0 ? 35.0 : 215.0;
        ++board_hits;
      }
      const double w = board_hits / 4.0;
      const double g = board_hits > 0 ? sum / board_hits : 0.0;
      cv::Vec3b& p = out.at<cv::Vec3b>(v, u);
      for (int c = 0; c < 3; ++c)
        p[c] =
            cv::saturate_cast<std::uint8_t>(w * g * (c == 2 ? 1.0 : 0.97) + (1.0 - w) * tissue[c]);
    }
  return out;
}

}  // namespace

HandEyeCaptureResult recordHandEyeCaptures(const HandEyeCaptureOptions& options,
                                           const fs::path& out,
                                           const std::function<void(double)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  options.validate();
  if (fs::exists(out))
    throw Error(fmt::format("{}: exists already (choose a new folder)", out.string()));
  ScenarioOptions world_options = options.world;
  world_options.name = "peg-transfer";
  const Scenario scenario = makeScenario(world_options);
  const WorldSetup& world = scenario.world;
  std::size_t arm_index = world.arms.size();
  for (std::size_t a = 0; a < world.arms.size(); ++a)
    if (world.arms[a].name == options.arm) arm_index = a;
  if (arm_index == world.arms.size())
    throw Error(fmt::format("--arm: no arm '{}' in the simulated world", options.arm));
  const ArmSetup& arm = world.arms[arm_index];
  const kinematics::Psm psm = arm.psm();

  std::mt19937_64 rng(mixSeed(options.world.seed, 0x4841, arm_index));
  calibration::CaptureSet set;
  set.dir = out;
  set.arm_name = arm.name;
  set.arm_model = arm.arm_model;
  set.tool_model = arm.tool_model;
  set.mount =
      calibration::shaftBoardMount({options.board_cols, options.board_rows, options.square_m},
                                   options.mount_tilt_deg * M_PI / 180.0);
  calibration::CaptureTruth truth;
  truth.T_cam_base = arm.T_cam_base_true;
  truth.T_link_board = poseWithError(set.mount.T_link_board, 1e-3 * options.mount_error_mm,
                                     options.mount_error_deg * M_PI / 180.0,
                                     mixSeed(options.world.seed, 0x4d4f), arm_index);
  truth.square_m = options.square_m * (1.0 + options.square_print_error);
  truth.corner_noise_px = options.corner_noise_px;
  calibration::BoardMount true_mount = set.mount;
  true_mount.T_link_board = truth.T_link_board;
  true_mount.board.square_m = truth.square_m;

  calibration::CapturePlanOptions plan;
  plan.count = options.captures;
  plan.centre = arm.q0;
  plan.seed = mixSeed(options.world.seed, 0x504c, arm_index);
  // The true joints: the measured ones plus the wrist encoders' offsets.
  const auto trueJoints = [&](kinematics::PsmJoints q) {
    for (std::size_t k = 0; k < 3; ++k)
      q[3 + k] += arm.wrist_offset_rad[k];
    return q;
  };
  const std::vector<kinematics::PsmJoints> poses =
      calibration::planCapturePoses(psm, world.rig.left, arm.T_cam_base_true, true_mount, plan);

  fs::create_directories(out / "images");
  camera::writeOpenCvStereoCalibration(out / "rig.xml", world.rig_calibrated, 1e-3);
  const RayMap left_rays = rayMap(world.rig.left);
  const RayMap right_rays = rayMap(world.rig.right);
  const std::vector<Vec3> corners = calibration::boardCorners(true_mount.board);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (int c = 0; c < options.captures; ++c) {
    const kinematics::PsmJoints& q = poses[static_cast<std::size_t>(c)];
    const Pose T_cam_board =
        arm.T_cam_base_true * psm.fk(trueJoints(q)).link(set.mount.link) * truth.T_link_board;
    // Each corner's displacement in the board's plane, chosen so that in the left image it is a
    // pixel offset of corner_noise_px RMS (each axis corner_noise_px / sqrt 2): the pixel offset
    // drawn, mapped back through the projection's local Jacobian on the board's plane.
    std::vector<Vec2> offsets;
    for (const Vec3& p : corners) {
      geometry::Mat23 J_uv_p;
      (void)camera::project(world.rig.left, T_cam_board * p, &J_uv_p);
      const Eigen::Matrix2d J_uv_board = J_uv_p * T_cam_board.linear().leftCols<2>();
      // One draw per statement (argument order is the compiler's), v first as GCC drew them.
      const double v = unit(rng);
      const double u = unit(rng);
      const Vec2 offset_px = options.corner_noise_px / std::sqrt(2.0) * Vec2(u, v);
      offsets.push_back(J_uv_board.inverse() * offset_px);
    }
    std::vector<Vec2> corners_px;
    for (const Vec3& p : corners)
      corners_px.push_back(*camera::project(world.rig.left, T_cam_board * p));
    truth.corners_left_px.push_back(corners_px);

    const bool glare = c >= options.captures - options.glare_captures;
    for (int eye = 0; eye < 2; ++eye) {
      const Pose T_eye_board = eye == 0 ? T_cam_board : world.rig.T_right_left * T_cam_board;
      cv::Mat image = drawBoard(eye == 0 ? left_rays : right_rays, true_mount.board, truth.square_m,
                                T_eye_board, offsets);
      if (glare) {  // a specular highlight across the middle of the board
        const camera::CameraModel& cam = eye == 0 ? world.rig.left : world.rig.right;
        const std::optional<Vec2> centre =
            camera::project(cam, T_eye_board * corners[corners.size() / 2]);
        const std::optional<Vec2> end = camera::project(cam, T_eye_board * corners.back());
        if (centre && end) {
          const double r = 0.8 * (*end - *centre).norm();
          cv::Mat layer = cv::Mat::zeros(image.size(), CV_8UC3);
          cv::ellipse(layer, cv::Point2d(centre->x(), centre->y()), cv::Size2d(r, 0.45 * r), 30.0,
                      0.0, 360.0, cv::Scalar(255, 255, 255), cv::FILLED);
          cv::GaussianBlur(layer, layer, cv::Size(0, 0), 0.15 * r);
          cv::add(image, layer, image);
        }
      }
      applyBlur(image, options.blur_sigma_px);
      addGaussianNoise(image, options.noise_sigma_grey,
                       mixSeed(options.world.seed, static_cast<std::uint64_t>(c),
                               static_cast<std::uint64_t>(eye)));
      const fs::path name =
          fs::path("images") / fmt::format("{:03d}_{}.png", c, eye == 0 ? "left" : "right");
      if (!cv::imwrite((out / name).string(), image))
        throw Error(fmt::format("{}: cannot be written", (out / name).string()));
      if (eye == 0)
        set.images.push_back({name, {}});
      else
        set.images.back().right = name;
    }
    set.joints.push_back(q);
    set.jaws.push_back(arm.jaw0);
    if (progress) progress(static_cast<double>(c + 1) / options.captures);
  }
  calibration::writeCaptureSet(set);
  calibration::writeCaptureTruth(out, truth);
  return {out, options.captures,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
}

}  // namespace sarpd::sim
