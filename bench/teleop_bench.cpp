// One 1 kHz console cycle for two arms: master -> target mapping (eq. 1-2), prediction (IK seeded
// with the previous prediction, limits) and opacity (eq. 7-8, with FK of the delayed joints).
// The target is under 5 % of one core at 1 kHz, i.e. under 50 us per cycle; the fraction of a core
// is the reported time per iteration divided by 1 ms.

#include <array>
#include <cmath>

#include <benchmark/benchmark.h>

#include <sarpd/geometry/so3.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/teleop/opacity.hpp>
#include <sarpd/teleop/predictor.hpp>
#include <sarpd/teleop/teleop_mapping.hpp>

namespace {

using namespace sarpd;

struct Arm {
  kinematics::Psm psm;
  teleop::TeleopMapping mapping;
  teleop::Predictor predictor;
  kinematics::PsmJoints delayed_joints;
};

Arm makeArm(double side) {
  kinematics::Psm psm(kinematics::builtinArm("PSM-Classic"), kinematics::builtinTool("LND400006"));
  const kinematics::PsmJoints q0{side * 0.2, -0.15, 0.15, 0.3, 0.2, -0.1};
  teleop::TeleopMappingOptions mo;
  mo.R_base_cam = Eigen::AngleAxisd(side * 0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  teleop::TeleopMapping mapping(mo, {0, psm.tipPose(q0), 0.0});
  teleop::Predictor predictor(psm, {}, q0, 0.0);
  return {std::move(psm), std::move(mapping), std::move(predictor), q0};
}

void BM_ConsoleCycleTwoArms(benchmark::State& state) {
  std::array<Arm, 2> arms{makeArm(1.0), makeArm(-1.0)};
  std::int64_t n = 0;
  double alpha_sum = 0.0;
  for (auto _ : state) {
    ++n;
    const double s = 1e-3 * static_cast<double>(n);
    for (Arm& arm : arms) {
      teleop::MasterSample m;
      m.stamp = n * 1'000'000;
      m.T_display_master.setIdentity();
      m.T_display_master.translation() =
          Eigen::Vector3d(0.03 * std::sin(s), 0.02 * std::sin(1.3 * s), 0.01 * std::cos(0.7 * s));
      m.T_display_master.linear() =
          geometry::so3Exp(Eigen::Vector3d(0.2 * std::sin(s), 0.1 * std::cos(s), 0.05 * s));
      m.gripper = 0.3;
      arm.mapping.update(m);
      const teleop::Prediction& p = arm.predictor.update(arm.mapping.target());
      const Eigen::Vector3d p_shown = arm.psm.tipPose(arm.delayed_joints).translation();
      alpha_sum += teleop::opacity(arm.mapping.target().T_base_tip.translation(), p_shown);
      benchmark::DoNotOptimize(p.q);
    }
  }
  benchmark::DoNotOptimize(alpha_sum);
}
BENCHMARK(BM_ConsoleCycleTwoArms)->Unit(benchmark::kMicrosecond);

}  // namespace
