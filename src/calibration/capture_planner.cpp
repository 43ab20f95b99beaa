// Capture poses with the board seen whole (capture_planner.hpp).

#include <cmath>
#include <random>

#include <fmt/format.h>

#include <sarpd/calibration/capture_planner.hpp>
#include <sarpd/common/error.hpp>

namespace sarpd::calibration {

void CapturePlanOptions::validate() const {
  constexpr const char* kOptions = "CapturePlanOptions";
  if (count < 1)
    throw Error::inOptions(kOptions, "count", fmt::format("must be >= 1, got {}", count));
  for (std::size_t i = 0; i < span.size(); ++i)
    if (!(std::isfinite(span[i]) && span[i] >= 0.0) || !std::isfinite(centre[i]))
      throw Error::inOptions(kOptions, fmt::format("span[{}]", i), "must be finite and >= 0");
  if (!(std::isfinite(margin_px) && margin_px >= 0.0))
    throw Error::inOptions(kOptions, "margin_px", "must be finite and >= 0");
  if (!(min_depth_m > 0.0 && max_depth_m > min_depth_m && std::isfinite(max_depth_m)))
    throw Error::inOptions(kOptions, "max_depth_m", "must exceed min_depth_m > 0");
  if (!(max_tilt_rad > 0.0 && max_tilt_rad < 1.57))
    throw Error::inOptions(kOptions, "max_tilt_rad", "must be in (0, pi/2)");
  if (!(std::isfinite(min_square_px) && min_square_px >= 0.0))
    throw Error::inOptions(kOptions, "min_square_px", "must be finite and >= 0");
  if (max_draws < count) throw Error::inOptions(kOptions, "max_draws", "must be >= count");
}

BoardMount shaftBoardMount(const CheckerboardSpec& board, double tilt_rad) {
  BoardMount mount;
  mount.board = board;
  mount.link = kinematics::PsmLink::kRoll;
  // The board's centre at (12 mm, 0, -20 mm), the board turned about its rows' direction.
  geometry::Pose T_link_centre = geometry::Pose::Identity();
  T_link_centre.translation() = geometry::Vec3(0.012, 0.0, -0.02);
  T_link_centre.linear() = Eigen::AngleAxisd(tilt_rad, geometry::Vec3::UnitX()).toRotationMatrix();
  geometry::Pose T_centre_board = geometry::Pose::Identity();
  T_centre_board.translation() = geometry::Vec3(-0.5 * (board.cols - 1) * board.square_m,
                                                -0.5 * (board.rows - 1) * board.square_m, 0.0);
  mount.T_link_board = T_link_centre * T_centre_board;
  return mount;
}

geometry::Pose boardInCamera(const kinematics::Psm& psm, const kinematics::PsmJoints& q,
                             const geometry::Pose& T_cam_base, const BoardMount& mount) {
  return T_cam_base * psm.fk(q).link(mount.link) * mount.T_link_board;
}

bool boardSeenWhole(const camera::CameraModel& camera, const CheckerboardSpec& board,
                    const geometry::Pose& T_cam_board, const CapturePlanOptions& options) {
  const geometry::Vec3 centre =
      T_cam_board * geometry::Vec3(0.5 * (board.cols - 1) * board.square_m,
                                   0.5 * (board.rows - 1) * board.square_m, 0.0);
  if (centre.z() < options.min_depth_m || centre.z() > options.max_depth_m) return false;
  // The front (the side the corners are printed on) faces the camera: z into the board.
  const geometry::Vec3 z_board = T_cam_board.linear().col(2);
  if (z_board.dot(centre.normalized()) < std::cos(options.max_tilt_rad)) return false;
  const std::vector<geometry::Vec3> corners = boardCorners(board);
  std::vector<geometry::Vec2> px;
  for (const geometry::Vec3& c : corners) {
    const std::optional<geometry::Vec2> uv = camera::project(camera, T_cam_board * c);
    if (!uv || uv->x() < options.margin_px || uv->y() < options.margin_px ||
        uv->x() > camera.width - 1 - options.margin_px ||
        uv->y() > camera.height - 1 - options.margin_px)
      return false;
    px.push_back(*uv);
  }
  // The shortest side of a square anywhere on the board (along rows and columns).
  double shortest = 1e9;
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r * board.cols + c);
      if (c + 1 < board.cols) shortest = std::min(shortest, (px[i + 1] - px[i]).norm());
      if (r + 1 < board.rows)
        shortest =
            std::min(shortest, (px[i + static_cast<std::size_t>(board.cols)] - px[i]).norm());
    }
  return shortest >= options.min_square_px;
}

std::vector<kinematics::PsmJoints> planCapturePoses(const kinematics::Psm& psm,
                                                    const camera::CameraModel& camera,
                                                    const geometry::Pose& T_cam_base,
                                                    const BoardMount& mount,
                                                    const CapturePlanOptions& options) {
  options.validate();
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<kinematics::PsmJoints> poses;
  for (int draw = 0; draw < options.max_draws && static_cast<int>(poses.size()) < options.count;
       ++draw) {
    kinematics::PsmJoints q{};
    for (std::size_t i = 0; i < q.size(); ++i) {
      q[i] = options.centre[i] + options.span[i] * unit(rng);
      q[i] = std::clamp(q[i], psm.lowerLimits()[i], psm.upperLimits()[i]);
    }
    if (boardSeenWhole(camera, mount.board, boardInCamera(psm, q, T_cam_base, mount), options))
      poses.push_back(q);
  }
  if (static_cast<int>(poses.size()) < options.count)
    throw Error(
        fmt::format("planCapturePoses: only {} of {} poses show the board whole in {} "
                    "draws; widen the joint ranges or move the board",
                    poses.size(), options.count, options.max_draws));
  return poses;
}

}  // namespace sarpd::calibration
