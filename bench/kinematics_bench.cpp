// FK and IK per call for the Classic PSM with the large needle driver.
//   build/release/sarpd-bench-kinematics --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
// Target: IK median under 20 us.

#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/ik.hpp>

namespace {

namespace kin = sarpd::kinematics;

kin::Psm classic() {
  return kin::Psm(kin::builtinArm("PSM-Classic"), kin::builtinTool("LND400006"));
}

// Random configurations within the limits with the shaft end at least 45 mm beyond the RCM, so
// every IK target below is reachable.
std::vector<kin::PsmJoints> randomJoints(const kin::Psm& psm, std::size_t n) {
  std::mt19937 rng(42);
  std::vector<kin::PsmJoints> out(n);
  for (kin::PsmJoints& q : out) {
    for (std::size_t i = 0; i < 6; ++i) {
      double lo = psm.lowerLimits()[i];
      if (i == 2) lo = std::max(lo, psm.insertionForShaftEnd(0.045));
      q[i] = std::uniform_real_distribution<double>(lo, psm.upperLimits()[i])(rng);
    }
  }
  return out;
}

constexpr std::size_t kSamples = 1024;

void BM_Fk(benchmark::State& state) {
  const kin::Psm psm = classic();
  const std::vector<kin::PsmJoints> q = randomJoints(psm, kSamples);
  std::size_t i = 0;
  for (auto _ : state) {
    kin::PsmFk fk = psm.fk(q[i], 0.3);  // all 9 frames and both jaw tips
    benchmark::DoNotOptimize(fk);
    i = (i + 1) % kSamples;
  }
}
BENCHMARK(BM_Fk);

void BM_TipPoseWithJacobian(benchmark::State& state) {
  const kin::Psm psm = classic();
  const std::vector<kin::PsmJoints> q = randomJoints(psm, kSamples);
  std::size_t i = 0;
  kin::Mat6 J;
  for (auto _ : state) {
    kin::Pose T = psm.tipPose(q[i], &J);
    benchmark::DoNotOptimize(T);
    benchmark::DoNotOptimize(J);
    i = (i + 1) % kSamples;
  }
}
BENCHMARK(BM_TipPoseWithJacobian);

void BM_Ik(benchmark::State& state) {
  const kin::Psm psm = classic();
  const std::vector<kin::PsmJoints> q = randomJoints(psm, kSamples);
  std::vector<kin::Pose> targets;
  std::vector<kin::PsmJoints> seeds;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.02, 0.02);
  for (const kin::PsmJoints& qi : q) {
    targets.push_back(psm.tipPose(qi));
    kin::PsmJoints s = qi;
    for (double& v : s)
      v += noise(rng);  // seeded near the solution, as the predictor does
    seeds.push_back(s);
  }
  std::size_t i = 0;
  std::size_t not_ok = 0;
  for (auto _ : state) {
    kin::IkResult r = kin::ik(psm, targets[i], seeds[i]);
    not_ok += r.status == kin::IkStatus::kOk ? 0 : 1;
    benchmark::DoNotOptimize(r);
    i = (i + 1) % kSamples;
  }
  state.counters["not_ok"] = static_cast<double>(not_ok);
}
BENCHMARK(BM_Ik);

}  // namespace
