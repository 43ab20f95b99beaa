#include <algorithm>
#include <cmath>

#include <sarpd/sim/lens_errors.hpp>
#include <sarpd/sim/world_meter.hpp>

namespace sarpd::sim {

namespace {

constexpr std::size_t kJoints = 6;
constexpr std::size_t kInsertion = 2;

/// setpoint at time t, linearly between the samples around it (t inside the series).
double interpolated(const JointSeries& s, std::size_t joint, TimeNs t) {
  const auto it = std::upper_bound(s.stamp.begin(), s.stamp.end(), t);
  const std::size_t hi =
      std::min<std::size_t>(static_cast<std::size_t>(it - s.stamp.begin()), s.stamp.size() - 1);
  const std::size_t lo = hi == 0 ? 0 : hi - 1;
  if (s.stamp[hi] == s.stamp[lo]) return s.setpoint[lo][joint];
  const double f =
      static_cast<double>(t - s.stamp[lo]) / static_cast<double>(s.stamp[hi] - s.stamp[lo]);
  return s.setpoint[lo][joint] +
         std::clamp(f, 0.0, 1.0) * (s.setpoint[hi][joint] - s.setpoint[lo][joint]);
}

}  // namespace

std::optional<double> bestAligningShift(const std::vector<JointSeries>& arms, double max_shift_s) {
  // Each moving joint's weight: 1 / the variance of its setpoints.
  std::vector<std::array<double, kJoints>> weight(arms.size());
  bool any = false;
  for (std::size_t a = 0; a < arms.size(); ++a) {
    const JointSeries& s = arms[a];
    weight[a].fill(0.0);
    if (s.stamp.size() < 10) continue;
    for (std::size_t j = 0; j < kJoints; ++j) {
      double mean = 0.0;
      for (const auto& q : s.setpoint)
        mean += q[j];
      mean /= static_cast<double>(s.setpoint.size());
      double var = 0.0;
      for (const auto& q : s.setpoint)
        var += (q[j] - mean) * (q[j] - mean);
      var /= static_cast<double>(s.setpoint.size());
      if (std::sqrt(var) < 1e-6) continue;
      weight[a][j] = 1.0 / var;
      any = true;
    }
  }
  if (!any) return std::nullopt;
  const int steps = static_cast<int>(std::floor(max_shift_s * 1e3));
  std::optional<double> best;
  double best_cost = 0.0;
  for (int ms = 0; ms <= steps; ++ms) {
    const TimeNs shift = static_cast<TimeNs>(ms) * 1'000'000;
    double cost = 0.0;
    std::size_t n = 0;
    for (std::size_t a = 0; a < arms.size(); ++a) {
      const JointSeries& s = arms[a];
      if (s.stamp.size() < 10) continue;
      for (std::size_t i = 0; i < s.stamp.size(); ++i) {
        const TimeNs t = s.stamp[i] - shift;
        if (t < s.stamp.front()) continue;
        for (std::size_t j = 0; j < kJoints; ++j) {
          if (weight[a][j] == 0.0) continue;
          const double e = s.measured[i][j] - interpolated(s, j, t);
          cost += weight[a][j] * e * e;
        }
        ++n;
      }
    }
    if (n == 0) continue;
    cost /= static_cast<double>(n);
    if (!best || cost < best_cost) {
      best = 1e-3 * ms;
      best_cost = cost;
    }
  }
  return best;
}

WorldMeter::WorldMeter(const WorldSetup& world)
    : world_(world), psms_(world.psms()), series_(world.arms.size()) {}

void WorldMeter::observe(const RobotFrame& frame) {
  const std::size_t arms = world_.arms.size();
  if (frame.q.size() != arms) return;
  if (frame.q_setpoint.size() == arms) {
    for (std::size_t a = 0; a < arms; ++a) {
      series_[a].stamp.push_back(frame.stamp);
      series_[a].measured.push_back(frame.q[a]);
      series_[a].setpoint.push_back(frame.q_setpoint[a]);
    }
  }
  if (frame.truth.p_tip_cam.size() != arms) return;
  for (std::size_t a = 0; a < arms; ++a) {
    const Vec3 p_nominal =
        world_.arms[a].T_cam_base_true * psms_[a].tipPose(frame.q[a]).translation();
    tip_error_sq_ += (p_nominal - frame.truth.p_tip_cam[a]).squaredNorm();
    depth_sum_ += frame.truth.p_tip_cam[a].z();
    ++tip_samples_;
  }
}

WorldInfo WorldMeter::summary(std::uint64_t seed) const {
  WorldInfo w;
  w.name = std::string(toString(world_.kind));
  if (world_.scenario != "recorded") w.instruments = std::string(toString(world_.instruments()));
  if (world_.scenario == "recorded") w.name = "recorded";
  w.seed = seed;
  w.slave_lag = bestAligningShift(series_);
  double revolute_sq = 0.0;
  double insertion_sq = 0.0;
  std::size_t samples = 0;
  for (const JointSeries& s : series_) {
    for (std::size_t i = 0; i < s.stamp.size(); ++i) {
      for (std::size_t j = 0; j < kJoints; ++j) {
        const double e = s.setpoint[i][j] - s.measured[i][j];
        (j == kInsertion ? insertion_sq : revolute_sq) += e * e;
      }
      ++samples;
    }
  }
  if (samples > 0) {
    w.joint_tracking_error_rms = std::sqrt(revolute_sq / (5.0 * static_cast<double>(samples)));
    w.insertion_tracking_error_rms = std::sqrt(insertion_sq / static_cast<double>(samples));
  }
  if (tip_samples_ > 0) {
    const double n = static_cast<double>(tip_samples_);
    w.kinematic_tip_error_rms = std::sqrt(tip_error_sq_ / n);
    w.lens_reprojection_shift_px =
        meanReprojectionShiftPx(world_.rig_calibrated, world_.rig, depth_sum_ / n);
  }
  if (world_.look) {
    const WorldLook& l = *world_.look;
    w.look = LookInfo{std::string(toString(l.background)),
                      l.bench_grey,
                      l.light_temperature_k,
                      l.light_intensity,
                      l.haze_density,
                      l.blur_sigma_px,
                      l.noise_sigma,
                      l.jpeg_quality,
                      l.auto_exposure,
                      l.exposure_s};
  }
  return w;
}

}  // namespace sarpd::sim
