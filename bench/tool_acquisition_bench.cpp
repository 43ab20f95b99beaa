// The tracker's region-based search for a tool the keypoints miss (tracking/tool_acquisition.hpp):
// one search from a calibration 15 mm / 8 degrees off, on the tracker tests' synthetic frame
// (tracking_test_scene.hpp), at the scoring width given (180: the width before 2026-12-13; 360:
// the default). The tracker runs it every 0.1 s for a tool not tracked, never for a tracked one.

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/tracking/tool_acquisition.hpp>

#include "tracking_test_scene.hpp"

namespace {

namespace tracking = sarpd::tracking;

void BM_AcquisitionSearch(benchmark::State& state) {
  const tracking::test::Scene scene;
  tracking::ToolAcquisitionOptions options;
  options.width = static_cast<int>(state.range(0));
  const tracking::ToolAcquirer acquirer(scene.tool().parts, options);
  const sarpd::camera::CameraModel full = tracking::test::testRig().left;
  const sarpd::camera::CameraModel cam = tracking::scoringCamera(full, options);
  const sarpd::kinematics::PsmFk fk = scene.fk(0);
  const cv::Mat image = scene.image(full, tracking::test::trueHandEye(), fk, 0);
  cv::Mat small;
  cv::resize(image, small, cv::Size(cam.width, cam.height), 0.0, 0.0, cv::INTER_AREA);
  const cv::Mat bins = tracking::colourBins(small);
  const sarpd::geometry::Pose calib = tracking::test::calibratedHandEye(0.015, 8.0);
  int hypotheses = 0;
  for (auto _ : state) {
    const tracking::ToolAcquisitionResult a = acquirer.acquire(cam, bins, calib, fk);
    hypotheses = a.hypotheses;
    benchmark::DoNotOptimize(a);
  }
  state.counters["hypotheses"] = hypotheses;
}
BENCHMARK(BM_AcquisitionSearch)->Arg(180)->Arg(360)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
