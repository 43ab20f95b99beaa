#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/arm_dynamics.hpp>

namespace sarpd::sim {
namespace {

namespace fs = std::filesystem;

constexpr TimeNs kMs = 1'000'000;

/// dVRK's plants without friction, limits or encoder effects: the linear PD loop alone.
ArmDynamicsOptions linearPlants() {
  ArmDynamicsOptions o = dvrkLikeArmDynamics();
  for (JointPlant& p : o.joints) {
    p.coulomb = 0.0;
    p.max_torque = 0.0;
    p.max_velocity = 0.0;
  }
  o.encoder_step.fill(0.0);
  o.encoder_noise.fill(0.0);
  return o;
}

std::string writeFile(const std::string& name, const std::string& text) {
  const fs::path p = fs::path(::testing::TempDir()) / name;
  std::ofstream(p) << text;
  return p.string();
}

TEST(ArmDynamics, ShippedGainsAreDvrksPsmGains) {
  const auto g = dvrkPsmPidGains();
  EXPECT_DOUBLE_EQ(g[0].kp, 120.0);
  EXPECT_DOUBLE_EQ(g[0].kd, 6.0);
  EXPECT_DOUBLE_EQ(g[1].kd, 5.0);
  EXPECT_DOUBLE_EQ(g[2].kp, 6000.0);
  EXPECT_DOUBLE_EQ(g[2].kd, 200.0);
  for (std::size_t k = 3; k < 6; ++k) {
    EXPECT_DOUBLE_EQ(g[k].kp, 6.0);
    EXPECT_DOUBLE_EQ(g[k].kd, 0.09);
  }
}

// A setpoint moving at constant speed: the D term on the measured velocity makes the joint
// trail it by kd / kp seconds once the transient has died (e = kd v / kp), less the one
// controller period by which a setpoint given at t leads the step that ends at t.
TEST(ArmDynamics, JointsTrailARampByKdOverKp) {
  const ArmDynamicsOptions o = linearPlants();
  ArmDynamics d(o, {}, 1);
  const double speed = 0.2;  // rad/s, m/s: surgical speeds
  d.advance(0);
  for (TimeNs t = 0; t <= 1000 * kMs; t += kMs) {
    kinematics::PsmJoints sp{};
    sp.fill(speed * 1e-9 * static_cast<double>(t));
    d.setSetpoint(sp);
    d.advance(t);
  }
  for (std::size_t k = 0; k < 6; ++k) {
    const double lag_s = (d.setpoint()[k] - d.position()[k]) / speed;
    const double expected = o.joints[k].pid.kd / o.joints[k].pid.kp - 1e-3;
    EXPECT_NEAR(lag_s, expected, 0.03 * expected) << "joint " << k;
    EXPECT_GT(lag_s, 0.010) << "tens of milliseconds behind, joint " << k;
  }
}

// A step: damped about 0.6 of critical, the joints overshoot by about 9.5 % and settle.
TEST(ArmDynamics, StepOvershootsAndSettles) {
  ArmDynamics d(linearPlants(), {}, 1);
  kinematics::PsmJoints sp{};
  sp.fill(0.01);
  d.advance(0);
  d.setSetpoint(sp);
  std::array<double, 6> peak{};
  for (TimeNs t = kMs; t <= 2000 * kMs; t += kMs) {
    d.advance(t);
    for (std::size_t k = 0; k < 6; ++k)
      peak[k] = std::max(peak[k], d.position()[k]);
  }
  for (std::size_t k = 0; k < 6; ++k) {
    const double overshoot = peak[k] / 0.01 - 1.0;
    EXPECT_GT(overshoot, 0.05) << "joint " << k;
    EXPECT_LT(overshoot, 0.15) << "joint " << k;
    EXPECT_NEAR(d.position()[k], 0.01, 1e-6) << "settled, joint " << k;
  }
}

TEST(ArmDynamics, VelocityAndTorqueLimitsHold) {
  ArmDynamicsOptions o = linearPlants();
  o.joints[0].max_velocity = 0.5;
  o.joints[3].max_torque = 0.05;
  ArmDynamics d(o, {}, 1);
  kinematics::PsmJoints sp{};
  sp[0] = 1.0;
  sp[3] = 1.0;
  d.advance(0);
  d.setSetpoint(sp);
  double v_max = 0.0;
  double v3_prev = 0.0;
  double a3_max = 0.0;
  for (TimeNs t = kMs; t <= 300 * kMs; t += kMs) {
    d.advance(t);
    v_max = std::max(v_max, std::abs(d.velocity()[0]));
    a3_max = std::max(a3_max, std::abs(d.velocity()[3] - v3_prev) / 1e-3);
    v3_prev = d.velocity()[3];
  }
  EXPECT_LE(v_max, 0.5 + 1e-12);
  EXPECT_NEAR(v_max, 0.5, 1e-9) << "a 1 rad step saturates the speed";
  // |torque| <= 0.05 N m with no friction: |acceleration| <= 0.05 / inertia.
  EXPECT_LE(a3_max, 0.05 / o.joints[3].inertia * (1.0 + 1e-9));
}

TEST(ArmDynamics, CoulombFrictionHoldsAJointShortOfASmallStep) {
  ArmDynamicsOptions o = linearPlants();
  o.joints[0].coulomb = 0.3;  // N m: 2.5 mrad of P error before the joint moves
  ArmDynamics d(o, {}, 1);
  kinematics::PsmJoints sp{};
  sp[0] = 0.001;
  d.advance(0);
  d.setSetpoint(sp);
  d.advance(1000 * kMs);
  EXPECT_LT(std::abs(d.position()[0]), 0.0005);
}

TEST(ArmDynamics, EncodersQuantiseAndAddNoise) {
  ArmDynamicsOptions o = linearPlants();
  o.encoder_step.fill(1e-4);
  kinematics::PsmJoints q0{};
  q0.fill(0.12345678);
  {
    ArmDynamics d(o, q0, 1);
    for (const double q : d.measure())
      EXPECT_NEAR(q / 1e-4, std::round(q / 1e-4), 1e-9);
  }
  o.encoder_step.fill(0.0);
  o.encoder_noise.fill(1e-3);
  ArmDynamics d(o, q0, 7);
  ArmDynamics same(o, q0, 7);
  ArmDynamics other(o, q0, 8);
  double sum = 0.0;
  double sum2 = 0.0;
  int n = 0;
  bool differs = false;
  for (int i = 0; i < 2000; ++i) {
    const kinematics::PsmJoints a = d.measure();
    EXPECT_EQ(a, same.measure()) << "the same seed, the same noise";
    differs = differs || a != other.measure();
    for (const double q : a) {
      sum += q - q0[0];
      sum2 += (q - q0[0]) * (q - q0[0]);
      ++n;
    }
  }
  EXPECT_TRUE(differs);
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 1e-4);
  EXPECT_NEAR(sd, 1e-3, 0.05e-3);
}

TEST(ArmDynamics, AdvanceIsExactlyAtTheControllerRate) {
  // Two runs, one advanced every 1 ms, one in irregular chunks: the same steps, the same joints.
  const ArmDynamicsOptions o = linearPlants();
  ArmDynamics fine(o, {}, 1);
  ArmDynamics coarse(o, {}, 1);
  kinematics::PsmJoints sp{};
  sp.fill(0.05);
  fine.advance(0);
  coarse.advance(0);
  fine.setSetpoint(sp);
  coarse.setSetpoint(sp);
  for (TimeNs t = kMs; t <= 97 * kMs; t += kMs)
    fine.advance(t);
  for (const TimeNs t : {3 * kMs + 400, 33 * kMs, 33 * kMs, 97 * kMs})
    coarse.advance(t);
  EXPECT_EQ(fine.position(), coarse.position());
}

TEST(ArmDynamics, OptionsNameTheBadField) {
  ArmDynamicsOptions o = dvrkLikeArmDynamics();
  o.joints[4].inertia = 0.0;
  try {
    o.validate();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ArmDynamicsOptions.joints[4].inertia"), std::string::npos)
        << e.what();
  }
  o = dvrkLikeArmDynamics();
  o.rate_hz = 10.0;
  EXPECT_THROW(o.validate(), Error);
  o = dvrkLikeArmDynamics();
  o.encoder_noise[2] = -1.0;
  EXPECT_THROW(o.validate(), Error);
}

TEST(ArmDynamics, PidFileErrorsNameTheFileAndField) {
  const auto message = [](const std::string& path) -> std::string {
    try {
      (void)readDvrkPidGains(path);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message("/nonexistent/pid.json").find("/nonexistent/pid.json"), std::string::npos);
  const std::string bad_json = writeFile("pid-bad.json", "{ \"pid\": [ ");
  EXPECT_NE(message(bad_json).find("not JSON"), std::string::npos) << message(bad_json);
  std::string five = "{\"pid\": [";
  for (int k = 0; k < 5; ++k)
    five += fmt::format("{}{{\"index\": {}, \"p_gain\": 1.0, \"d_gain\": 0.1, \"i_gain\": 0.0}}",
                        k == 0 ? "" : ",", k);
  five += "]}";
  const std::string missing = writeFile("pid-five.json", five);
  EXPECT_NE(message(missing).find("index 5"), std::string::npos) << message(missing);
  const std::string negative =
      writeFile("pid-negative.json",
                "{\"pid\": [{\"index\": 0, \"p_gain\": -1.0, \"d_gain\": 0.1, \"i_gain\": 0.0}]}");
  EXPECT_NE(message(negative).find("p_gain > 0"), std::string::npos) << message(negative);
  const std::string no_gain = writeFile(
      "pid-no-gain.json", "{\"pid\": [{\"index\": 0, \"d_gain\": 0.1, \"i_gain\": 0.0}]}");
  EXPECT_NE(message(no_gain).find("p_gain"), std::string::npos) << message(no_gain);
}

}  // namespace
}  // namespace sarpd::sim
