// The simulator's frame (what sarpd_sim and `sarpd demo` pay per camera frame, docs/world.md):
// SimulatedRobot::capture on the peg-transfer world, at 360 x 288 and at the calibration's
// 720 x 576, with and without the tools' true silhouettes (which only the metrics read), in the
// nominal world and in the realistic one (its slave dynamics and its look: smoke, exposure
// control and JPEG after the renderer, world_look.hpp); and the
// camera effects it applies to each eye, one by one, at 720 x 576. BM_Capture's robot stands
// still; BM_PegTransfer drives it through the scripted peg transfer's first seconds, as `sarpd
// sim record` does, so that what depends on motion (the realistic world's motion blur: several
// renders per frame while a tool moves) is paid as in a run.
//   build/release/sarpd-bench-sim [--benchmark_filter=Capture]

#include <algorithm>
#include <memory>
#include <sys/resource.h>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include <sarpd/camera/distortion_maps.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/render/gl_context.hpp>
#include <sarpd/sim/image_effects.hpp>
#include <sarpd/sim/scenario.hpp>
#include <sarpd/sim/simulated_robot.hpp>
#include <sarpd/sim/zero_delay_drive.hpp>

namespace {

using namespace sarpd;

/// CPU seconds of the whole process, all threads (llvmpipe rasterizes on threads of its own):
/// what a frame costs the machine, which on 2 cores shared with the console is what limits the
/// ROS stack's rate.
double processCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

sim::Scenario scenario(int width, int height, bool realistic, bool motion_blur = true) {
  sim::ScenarioOptions o;
  if (realistic) o.world.kind = sim::WorldKind::kRealistic;
  o.world.look.motion_blur = motion_blur;
  o.calibration = sarpd::shippedDataDir() / "davinci-tooltrack" / "out_camera_data.xml";
  o.image_width = width;
  o.image_height = height;
  return sim::makeScenario(o);
}

void BM_Capture(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const int height = width * 576 / 720;
  const bool silhouettes = state.range(1) != 0;
  const sim::Scenario s = scenario(width, height, state.range(2) != 0);
  render::GlContext context(render::GlContextOptions{.width = 64, .height = 64});
  sim::SimulatedRobotOptions options;
  options.silhouettes = silhouettes;
  sim::SimulatedRobot robot(s.world, s.events, options);
  teleop::TimeNs t = 0;
  const double cpu_start = processCpuSeconds();
  for (auto _ : state) {
    t = *robot.nextFrameTime();
    robot.advance(t);
    sim::RobotFrame frame = robot.capture(t);
    benchmark::DoNotOptimize(frame.left.data);
  }
  const double cpu_s = processCpuSeconds() - cpu_start;
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["process_cpu_ms"] = 1e3 * cpu_s / static_cast<double>(state.iterations());
}
BENCHMARK(BM_Capture)
    ->ArgsProduct({{360, 720}, {1, 0}, {0, 1}})
    ->ArgNames({"width", "silhouettes", "realistic"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// The world: 0 nominal, 1 realistic without motion blur, 2 realistic (its default look).
void BM_PegTransfer(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const int world = static_cast<int>(state.range(1));
  const sim::Scenario s = scenario(width, width * 576 / 720, world > 0, world == 2);
  render::GlContext context(render::GlContextOptions{.width = 64, .height = 64});
  // The script's first seconds: the tools reach for the first rings, at surgical speeds.
  constexpr double kSeconds = 3.0;
  std::size_t frames = 0;
  const double cpu_start = processCpuSeconds();
  for (auto _ : state) {
    state.PauseTiming();
    sim::SimulatedRobot robot(s.world, s.events, {});
    const std::unique_ptr<sim::CommandSource> commands = s.commands();
    sim::ZeroDelayDrive drive;
    drive.arms = s.consoleArms();
    drive.end = teleop::secondsToNs(kSeconds);
    drive.on_frame = [&](sim::RobotFrame&& frame) {
      benchmark::DoNotOptimize(frame.left.data);
      ++frames;
      return true;
    };
    state.ResumeTiming();
    sim::driveWithoutDelay(robot, *commands, drive);
  }
  const double cpu_s = processCpuSeconds() - cpu_start;
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["process_cpu_ms_per_frame"] =
      1e3 * cpu_s / static_cast<double>(std::max<std::size_t>(frames, 1));
}
BENCHMARK(BM_PegTransfer)
    ->ArgsProduct({{360, 720}, {0, 1, 2}})
    ->ArgNames({"width", "world"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);

cv::Mat endoscopeImage() {
  cv::Mat image(576, 720, CV_8UC3);
  cv::RNG rng(5);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  return image;
}

void BM_Distort(benchmark::State& state) {
  const sim::Scenario s = scenario(0, 0, false);
  const camera::CameraModel& cam = s.world.rig.left;
  const camera::DistortionMaps maps =
      camera::computeDistortionMaps(cam, camera::pinholeCanvasCovering(cam, 2));
  const cv::Mat pinhole(maps.canvas.height, maps.canvas.width, CV_8UC3, cv::Scalar(90, 60, 200));
  for (auto _ : state) {
    cv::Mat out = camera::applyDistortionMaps(pinhole, maps, cv::INTER_LINEAR);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_Distort)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Blur(benchmark::State& state) {
  cv::Mat image = endoscopeImage();
  for (auto _ : state) {
    sim::applyBlur(image, 0.8);
    benchmark::DoNotOptimize(image.data);
  }
}
BENCHMARK(BM_Blur)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Vignetting(benchmark::State& state) {
  cv::Mat image = endoscopeImage();
  for (auto _ : state) {
    sim::applyVignetting(image, 0.45);
    benchmark::DoNotOptimize(image.data);
  }
}
BENCHMARK(BM_Vignetting)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Noise(benchmark::State& state) {
  cv::Mat image = endoscopeImage();
  std::uint64_t k = 0;
  for (auto _ : state) {
    sim::addGaussianNoise(image, 3.0, ++k);
    benchmark::DoNotOptimize(image.data);
  }
}
BENCHMARK(BM_Noise)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
