// The simulator's endoscope arm (ecm_world.hpp).

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/sim/ecm_world.hpp>
#include <sarpd/sim/minimum_jerk.hpp>
#include <sarpd/sim/scenario.hpp>
#include <sarpd/teleop/delay_channel.hpp>

namespace sarpd::sim {

namespace {

constexpr const char* kSetup = "EcmSetup";

/// A uniform draw in [-1, 1] for (seed, index), platform-independent.
double symmetric(std::uint64_t seed, std::uint64_t index) {
  return 2.0 * teleop::detail::unitInterval(teleop::detail::splitMix64At(seed, index)) - 1.0;
}

}  // namespace

std::string_view toString(EcmMode mode) {
  return mode == EcmMode::kFixed ? "fixed" : "scripted";
}

EcmMode ecmModeFromName(std::string_view name, std::string_view option) {
  for (const EcmMode m : {EcmMode::kFixed, EcmMode::kScripted})
    if (name == toString(m)) return m;
  throw Error(fmt::format("{}: '{}' is not one of fixed, scripted", option, name));
}

void EcmSetup::validate() const {
  std::optional<kinematics::Ecm> ecm;
  try {
    ecm.emplace(definition);
  } catch (const Error& e) {
    throw Error::inOptions(kSetup, "definition", e.what());
  }
  if (!ecm->withinLimits(q_home))
    throw Error::inOptions(kSetup, "q_home", "not within the ECM's limits");
  if (!T_tip_cam_true.matrix().allFinite() || !T_tip_cam_calibrated.matrix().allFinite())
    throw Error::inOptions(kSetup, "T_tip_cam_true", "not finite");
  if (!(std::isfinite(response_s) && response_s > 0.0))
    throw Error::inOptions(kSetup, "response_s", fmt::format("must be > 0, got {}", response_s));
  double end = 0.0;
  for (std::size_t k = 0; k < reframes.size(); ++k) {
    const EcmReframe& r = reframes[k];
    if (!(std::isfinite(r.start_s) && r.start_s >= end && std::isfinite(r.duration_s) &&
          r.duration_s > 0.0) ||
        !kinematics::finiteJoints(r.delta))
      throw Error::inOptions(kSetup, fmt::format("reframes[{}]", k),
                             "must be finite, after the one before, with a duration > 0");
    end = r.start_s + r.duration_s;
  }
}

kinematics::EcmJoints EcmSetup::commandAt(double t_s) const {
  kinematics::EcmJoints q = q_home;
  for (const EcmReframe& r : reframes) {
    if (t_s <= r.start_s) break;
    const double s = minimumJerkProfile(std::clamp((t_s - r.start_s) / r.duration_s, 0.0, 1.0));
    for (std::size_t j = 0; j < q.size(); ++j)
      q[j] += s * r.delta[j];
  }
  return q;
}

EcmSetup scriptedEcm(std::uint64_t seed, double length_s, double baseline_m, bool realistic,
                     const EcmScriptOptions& o) {
  EcmSetup setup;
  setup.definition = kinematics::builtinEcm("ECM-Classic");
  setup.q_home = {0.0, 0.0, 0.05, 0.0};
  // The left camera sits half the baseline left of the endoscope's axis, looking along it.
  setup.T_tip_cam_calibrated.translation() = Vec3(-0.5 * baseline_m, 0.0, 0.0);
  setup.T_tip_cam_true = realistic ? poseWithError(setup.T_tip_cam_calibrated, 0.0005,
                                                   0.3 * 3.14159265358979 / 180.0, seed, 0x65636d)
                                   : setup.T_tip_cam_calibrated;
  // Stations drawn within the limits from home; each move goes from one to the next at a peak
  // speed between 60 % and 100 % of the limits (a minimum-jerk move's peak is 1.875 x its mean).
  kinematics::EcmJoints at{};
  const std::uint64_t base = 0x65636d00;
  for (std::uint64_t k = 0;; ++k) {
    const double start = o.first_s + static_cast<double>(k) * o.every_s;
    const kinematics::EcmJoints station{o.max_yaw_rad * symmetric(seed, base + 4 * k),
                                        o.max_pitch_rad * symmetric(seed, base + 4 * k + 1),
                                        o.max_insertion_m * symmetric(seed, base + 4 * k + 2), 0.0};
    const double speed = 0.6 + 0.2 * (1.0 + symmetric(seed, base + 4 * k + 3));
    EcmReframe r;
    r.start_s = start;
    double duration = 0.5;
    for (std::size_t j = 0; j < 3; ++j) {
      r.delta[j] = station[j] - at[j];
      const double rate = j == 2 ? o.max_insertion_m_s : o.max_rate_rad_s;
      duration = std::max(duration, 1.875 * std::abs(r.delta[j]) / (speed * rate));
    }
    r.duration_s = duration;
    if (start + duration > length_s - 1.0) break;
    setup.reframes.push_back(r);
    at = station;
  }
  return setup;
}

EcmPlant::EcmPlant(const EcmSetup& setup)
    : camera_{kinematics::Ecm(setup.definition), setup.T_tip_cam_true},
      q_home_(setup.q_home),
      setpoint_(setup.q_home),
      q_(setup.q_home),
      response_s_(setup.response_s) {}

void EcmPlant::advance(double dt_s) {
  if (!(dt_s > 0.0)) return;
  const double k = 1.0 - std::exp(-dt_s / response_s_);
  for (std::size_t j = 0; j < q_.size(); ++j)
    q_[j] += k * (setpoint_[j] - q_[j]);
}

Pose EcmPlant::cameraFromHome() const {
  return camera_.cameraMotion(q_, q_home_);
}

SceneState seenFrom(const SceneState& scene, const Pose& T_camnew_camold) {
  SceneState out = scene;
  for (ToolSceneState& tool : out.tools)
    tool.T_cam_base = T_camnew_camold * tool.T_cam_base;
  out.T_cam_board = T_camnew_camold * out.T_cam_board;
  for (std::vector<Pose>* poses :
       {&out.T_cam_peg, &out.T_cam_ring, &out.T_cam_occluder, &out.T_cam_fold})
    for (Pose& T : *poses)
      T = T_camnew_camold * T;
  return out;
}

}  // namespace sarpd::sim
