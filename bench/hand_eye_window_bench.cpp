// The tracker's window solve (tracking/hand_eye_window.hpp): one solve over a full window, as the
// tracker runs once a second per tool. 50 frames of 80 measurements (both eyes; a quarter edge
// points, a tenth wrong matches), from an estimate 3 mm / 1.5 degrees off.

#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/tracking/hand_eye_window.hpp>

namespace {

using sarpd::geometry::Pose;
using sarpd::geometry::Vec2;
using sarpd::geometry::Vec3;
using sarpd::geometry::Vec6;
using sarpd::tracking::WindowEye;
using sarpd::tracking::WindowMeasurement;

void BM_WindowSolve(benchmark::State& state) {
  sarpd::camera::CameraModel camera;
  camera.width = 720;
  camera.height = 576;
  camera.K = {850.0, 850.0, 360.0, 288.0};
  camera.D = sarpd::camera::Distortion::plumbBob(-0.23, 0.15, 0.0, 0.0, 0.0);
  Pose T_right_left = Pose::Identity();
  T_right_left.translation() = Vec3(-0.0055, 0.0, 0.0);
  const std::vector<WindowEye> eyes{{camera, Pose::Identity()}, {camera, T_right_left}};
  Pose T_true = Pose::Identity();
  T_true.translation() = Vec3(0.01, -0.02, 0.15);

  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.5);
  std::vector<WindowMeasurement> m;
  const auto frames = static_cast<int>(state.range(0));
  for (int f = 0; f < frames; ++f) {
    const Vec3 centre(0.03 * u(rng), 0.03 * u(rng), 0.03 * u(rng));
    for (int k = 0; k < 80; ++k) {
      const std::size_t eye = k % 2 == 0 ? 0 : 1;
      const Vec3 p_base = centre + Vec3(0.005 * u(rng), 0.005 * u(rng), 0.005 * u(rng));
      const auto uv = sarpd::camera::projectFromFrame(camera, eyes[eye].T_eye_cam * T_true, p_base);
      if (!uv) continue;
      sarpd::tracking::KeypointMeasurement km{*uv + Vec2(noise(rng), noise(rng)), p_base};
      if (k % 4 == 0) km.normal = Vec2(u(rng), 1.0).normalized();
      if (k % 10 == 0) km.uv += Vec2(40.0 * u(rng), 40.0 * u(rng));
      m.push_back({eye, km});
    }
  }
  Vec6 x;
  x << 0.003, -0.001, 0.0005, 0.02, -0.015, 0.01;
  const Pose T_start = sarpd::geometry::se3Exp(x) * T_true;
  const sarpd::tracking::HandEyeWindowOptions options;
  for (auto _ : state) {
    auto solved = sarpd::tracking::solveHandEyeWindow(eyes, m, T_start, options);
    benchmark::DoNotOptimize(solved);
  }
  state.counters["measurements"] = static_cast<double>(m.size());
}
BENCHMARK(BM_WindowSolve)->Arg(10)->Arg(50)->Unit(benchmark::kMillisecond);

}  // namespace
