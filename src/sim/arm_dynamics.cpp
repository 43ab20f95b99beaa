#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/common/json_fields.hpp>
#include <sarpd/sim/arm_dynamics.hpp>
#include <sarpd/teleop/delay_channel.hpp>

namespace sarpd::sim {

namespace {

constexpr const char* kOptions = "ArmDynamicsOptions";

/// A standard normal draw from two uniform ones (Box-Muller), the same on every platform.
double normalDraw(std::uint64_t seed, std::uint64_t index) {
  const double u1 =
      std::max(1e-300, teleop::detail::unitInterval(teleop::detail::splitMix64At(seed, 2 * index)));
  const double u2 = teleop::detail::unitInterval(teleop::detail::splitMix64At(seed, 2 * index + 1));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

/// Coulomb friction smoothed below 1 mrad/s (mm/s), so that a joint at rest does not chatter.
double coulombTorque(double coulomb, double v) {
  return coulomb * std::tanh(v / 1e-3);
}

}  // namespace

std::array<PidGains, 6> readDvrkPidGains(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path);
  if (!in) throw Error::inFile(file, "", "cannot be opened");
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str(), nullptr, true, /*ignore_comments=*/true);
  } catch (const nlohmann::json::exception& e) {
    throw Error::inFile(file, "", fmt::format("not JSON ({})", e.what()));
  }
  const json_fields::Place top{file, ""};
  const nlohmann::json& pid =
      json_fields::anyArray(json_fields::member(j, "pid", top), top / "pid");
  std::array<PidGains, 6> out{};
  std::array<bool, 6> seen{};
  for (std::size_t i = 0; i < pid.size(); ++i) {
    const json_fields::Place at = (top / "pid")[i];
    const std::uint64_t index =
        json_fields::unsignedInteger(json_fields::member(pid[i], "index", at), at / "index");
    if (index >= out.size()) continue;  // the jaw's disc and beyond: not a PSM joint here
    out[index] = {
        json_fields::finiteNumber(json_fields::member(pid[i], "p_gain", at), at / "p_gain"),
        json_fields::finiteNumber(json_fields::member(pid[i], "d_gain", at), at / "d_gain"),
        json_fields::finiteNumber(json_fields::member(pid[i], "i_gain", at), at / "i_gain")};
    if (out[index].kp <= 0.0 || out[index].kd < 0.0 || out[index].ki < 0.0)
      json_fields::fail(at, "expected p_gain > 0, d_gain >= 0 and i_gain >= 0");
    seen[index] = true;
  }
  for (std::size_t k = 0; k < seen.size(); ++k)
    if (!seen[k]) json_fields::fail(top / "pid", fmt::format("no entry with index {}", k));
  return out;
}

std::array<PidGains, 6> dvrkPsmPidGains() {
  return readDvrkPidGains(shippedDataDir() / "dvrk-kinematics" / "sawControllersPID-PSM.json");
}

void ArmDynamicsOptions::validate() const {
  if (!std::isfinite(rate_hz) || rate_hz < 100.0 || rate_hz > 100000.0)
    throw Error::inOptions(kOptions, "rate_hz",
                           fmt::format("must be in [100, 100000] Hz, got {}", rate_hz));
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const JointPlant& p = joints[k];
    const auto field = [k](const char* name) { return fmt::format("joints[{}].{}", k, name); };
    const auto nonNegative = [&](double v, const char* name) {
      if (!std::isfinite(v) || v < 0.0)
        throw Error::inOptions(kOptions, field(name),
                               fmt::format("must be finite and >= 0, got {}", v));
    };
    if (!std::isfinite(p.pid.kp) || p.pid.kp <= 0.0)
      throw Error::inOptions(kOptions, field("pid.kp"),
                             fmt::format("must be finite and > 0, got {}", p.pid.kp));
    nonNegative(p.pid.kd, "pid.kd");
    nonNegative(p.pid.ki, "pid.ki");
    if (!std::isfinite(p.inertia) || p.inertia <= 0.0)
      throw Error::inOptions(kOptions, field("inertia"),
                             fmt::format("must be finite and > 0, got {}", p.inertia));
    nonNegative(p.viscous, "viscous");
    nonNegative(p.coulomb, "coulomb");
    nonNegative(p.max_torque, "max_torque");
    nonNegative(p.max_velocity, "max_velocity");
    if (!std::isfinite(encoder_step[k]) || encoder_step[k] < 0.0)
      throw Error::inOptions(kOptions, fmt::format("encoder_step[{}]", k),
                             fmt::format("must be finite and >= 0, got {}", encoder_step[k]));
    if (!std::isfinite(encoder_noise[k]) || encoder_noise[k] < 0.0)
      throw Error::inOptions(kOptions, fmt::format("encoder_noise[{}]", k),
                             fmt::format("must be finite and >= 0, got {}", encoder_noise[k]));
  }
}

ArmDynamicsOptions dvrkLikeArmDynamics() {
  const std::array<PidGains, 6> gains = dvrkPsmPidGains();
  // Damped about 0.6 of critical with dVRK's gains: inertia = (kd / (2 * 0.6))^2 / kp.
  constexpr std::array<double, 6> kFriction{0.3, 0.3, 2.0, 0.004, 0.004, 0.004};
  constexpr std::array<double, 6> kMaxTorque{20.0, 20.0, 200.0, 0.6, 0.6, 0.6};
  constexpr std::array<double, 6> kMaxVelocity{2.0, 2.0, 0.3, 6.0, 6.0, 6.0};
  ArmDynamicsOptions o;
  for (std::size_t k = 0; k < 6; ++k) {
    JointPlant& p = o.joints[k];
    p.pid = gains[k];
    p.inertia = std::pow(gains[k].kd / 1.2, 2) / gains[k].kp;
    p.viscous = 0.0;
    p.coulomb = kFriction[k];
    p.max_torque = kMaxTorque[k];
    p.max_velocity = kMaxVelocity[k];
    o.encoder_step[k] = k == 2 ? 1e-6 : 1e-5;
    o.encoder_noise[k] = k == 2 ? 2e-6 : 2e-5;
  }
  return o;
}

ArmDynamics::ArmDynamics(ArmDynamicsOptions options, const kinematics::PsmJoints& q0,
                         std::uint64_t seed)
    : options_(std::move(options)), q_(q0), setpoint_(q0), seed_(seed) {
  options_.validate();
  step_ns_ = std::max<TimeNs>(1, static_cast<TimeNs>(std::llround(1e9 / options_.rate_hz)));
}

void ArmDynamics::advance(TimeNs t) {
  if (!started_) {
    started_ = true;
    time_ns_ = t;
    return;
  }
  while (time_ns_ + step_ns_ <= t) {
    step(1e-9 * static_cast<double>(step_ns_));
    time_ns_ += step_ns_;
  }
}

void ArmDynamics::step(double dt_s) {
  for (std::size_t k = 0; k < q_.size(); ++k) {
    const JointPlant& p = options_.joints[k];
    const double e = setpoint_[k] - q_[k];
    integral_[k] += e * dt_s;
    // The derivative acts on the measured velocity: servo_jp sends no setpoint velocity.
    double torque = p.pid.kp * e - p.pid.kd * v_[k] + p.pid.ki * integral_[k];
    if (p.max_torque > 0.0) torque = std::clamp(torque, -p.max_torque, p.max_torque);
    const double accel = (torque - p.viscous * v_[k] - coulombTorque(p.coulomb, v_[k])) / p.inertia;
    // Semi-implicit Euler: stable for these gains at 1 kHz (omega_n * dt < 0.1).
    v_[k] += accel * dt_s;
    if (p.max_velocity > 0.0) v_[k] = std::clamp(v_[k], -p.max_velocity, p.max_velocity);
    q_[k] += v_[k] * dt_s;
  }
}

kinematics::PsmJoints ArmDynamics::measure() {
  kinematics::PsmJoints out{};
  for (std::size_t k = 0; k < q_.size(); ++k) {
    const double step = options_.encoder_step[k];
    double q = step > 0.0 ? step * std::round(q_[k] / step) : q_[k];
    if (options_.encoder_noise[k] > 0.0)
      q += options_.encoder_noise[k] * normalDraw(seed_, draws_++);
    out[k] = q;
  }
  return out;
}

}  // namespace sarpd::sim
