// Camera model costs: one projection with its Jacobians (what the tracker's EKF pays per keypoint)
// and the distortion maps the renderer computes once per camera, for the recorded da Vinci
// endoscope (720x576, k1 = -0.23) and an HD 1920x1080 camera with the rational model.

#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/camera/distortion_maps.hpp>
#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>

namespace {

using namespace sarpd;

camera::CameraModel daVinciLeft() {
  return camera::readOpenCvStereoCalibration(
             sarpd::shippedDataDir() / "davinci-tooltrack" / "out_camera_data.xml", 1e-3)
      .left;
}

camera::CameraModel hdRational() {
  camera::CameraModel c;
  c.width = 1920;
  c.height = 1080;
  c.K = {1400.0, 1402.5, 962.3, 537.8};
  c.D = camera::Distortion::rationalPolynomial(-0.28, 0.09, 4e-4, -2e-4, -0.01, 0.05, 0.01, 0.002);
  return c;
}

void BM_ProjectFromFrameWithJacobians(benchmark::State& state) {
  const camera::CameraModel cam = daVinciLeft();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  std::vector<geometry::Vec3> points;
  for (int i = 0; i < 1024; ++i)
    points.emplace_back(u(rng), u(rng), 0.1 + u(rng));
  geometry::Pose T = geometry::Pose::Identity();
  T.translation() = geometry::Vec3(0.001, -0.002, 0.003);
  geometry::Mat23 J_p;
  geometry::Mat26 J_xi;
  std::size_t i = 0;
  for (auto _ : state) {
    auto uv = camera::projectFromFrame(cam, T, points[i++ & 1023], &J_p, &J_xi);
    benchmark::DoNotOptimize(uv);
    benchmark::DoNotOptimize(J_xi);
  }
}
BENCHMARK(BM_ProjectFromFrameWithJacobians);

void distortionMaps(benchmark::State& state, const camera::CameraModel& cam) {
  const camera::PinholeCanvas canvas = camera::pinholeCanvasCovering(cam);
  for (auto _ : state) {
    camera::DistortionMaps maps = camera::computeDistortionMaps(cam, canvas);
    benchmark::DoNotOptimize(maps.map_x.data);
  }
  state.counters["pixels"] = cam.width * cam.height;
}

void BM_DistortionMapsDaVinci720x576(benchmark::State& state) {
  distortionMaps(state, daVinciLeft());
}
BENCHMARK(BM_DistortionMapsDaVinci720x576)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_DistortionMapsHd1920x1080(benchmark::State& state) {
  distortionMaps(state, hdRational());
}
BENCHMARK(BM_DistortionMapsHd1920x1080)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
