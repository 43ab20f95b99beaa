// A tool hidden behind a flap of tissue (occlusion.hpp).

#include <algorithm>
#include <charconv>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/occlusion.hpp>

namespace sarpd::sim {

void OcclusionWindow::validate() const {
  if (!(std::isfinite(start_s) && start_s >= 0.0))
    throw Error::inOptions("OcclusionWindow", "start_s",
                           fmt::format("must be finite and >= 0, got {}", start_s));
  if (!(std::isfinite(duration_s) && duration_s > 0.0))
    throw Error::inOptions("OcclusionWindow", "duration_s",
                           fmt::format("must be finite and > 0, got {}", duration_s));
}

void OccluderShape::validate() const {
  const auto positive = [](double v, std::string_view field) {
    if (!(std::isfinite(v) && v > 0.0))
      throw Error::inOptions("OccluderShape", field, fmt::format("must be > 0 m, got {}", v));
  };
  positive(length_m, "length_m");
  positive(width_m, "width_m");
  positive(gap_m, "gap_m");
  if (!std::isfinite(along_shaft_m))
    throw Error::inOptions("OccluderShape", "along_shaft_m", "must be finite");
}

render::Mesh occluderMesh(const OccluderShape& shape) {
  shape.validate();
  return render::rectangleMesh(shape.length_m, shape.width_m);
}

geometry::Pose occluderPoseHiding(const kinematics::PsmFk& fk, const geometry::Pose& T_cam_base,
                                  const OccluderShape& shape) {
  // The shaft runs along -z of the roll link from the pitch pins (kinematics::ShaftShape).
  const geometry::Pose T_cam_roll = T_cam_base * fk.link(kinematics::PsmLink::kRoll);
  const geometry::Vec3 up_shaft = -T_cam_roll.linear().col(2);
  const geometry::Vec3 c = T_cam_roll.translation() + shape.along_shaft_m * up_shaft;
  const geometry::Vec3 ray = c.normalized();
  geometry::Vec3 x = up_shaft - up_shaft.dot(ray) * ray;  // the shaft as seen
  if (x.norm() < 1e-6) x = ray.unitOrthogonal();          // looking straight down the shaft
  x.normalize();
  const geometry::Vec3 z = -ray;  // facing the camera
  geometry::Pose T = geometry::Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  // gap_m nearer the camera than the nearest of the flap's centre point, the wrist and the tip
  // (the shaft may run towards the camera or away from it).
  const geometry::Vec3 p_tip = (T_cam_base * fk.T_base_tip()).translation();
  const double nearest = std::min({ray.dot(c), ray.dot(T_cam_roll.translation()), ray.dot(p_tip)});
  T.translation() = c - (shape.gap_m + ray.dot(c) - nearest) * ray;
  return T;
}

OcclusionWindow parseOcclusion(std::string_view text) {
  const auto fail = [&](std::string_view why) {
    return Error(
        fmt::format("occlusion '{}': {} (expected ARM:START:DURATION, in seconds)", text, why));
  };
  const std::size_t a = text.find(':');
  const std::size_t b = a == std::string_view::npos ? a : text.find(':', a + 1);
  if (b == std::string_view::npos || text.find(':', b + 1) != std::string_view::npos)
    throw fail("not three fields");
  OcclusionWindow w;
  w.arm = std::string(text.substr(0, a));
  if (w.arm.empty()) throw fail("no arm name");
  const auto number = [&](std::string_view s, std::string_view what) {
    double v = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size())
      throw fail(fmt::format("{} '{}' is not a number", what, s));
    return v;
  };
  w.start_s = number(text.substr(a + 1, b - a - 1), "START");
  w.duration_s = number(text.substr(b + 1), "DURATION");
  try {
    w.validate();
  } catch (const Error& e) {
    throw fail(e.what());
  }
  return w;
}

std::size_t occludedArmIndex(const OcclusionWindow& w, const std::vector<std::string>& arm_names) {
  const auto it = std::find(arm_names.begin(), arm_names.end(), w.arm);
  if (it == arm_names.end())
    throw Error(fmt::format("occlusion of '{}': no such arm; the arms are {}", w.arm,
                            fmt::join(arm_names, ", ")));
  return static_cast<std::size_t>(it - arm_names.begin());
}

}  // namespace sarpd::sim
