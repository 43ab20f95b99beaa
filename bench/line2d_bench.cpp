// LINE-2D matching of keypoint templates, ours (sarpd::tracking) against OpenCV contrib's
// cv::linemod::Detector (ColorGradient modality), on one synthetic 720x576 endoscope scene: a grey
// tool over textured tissue with noise (sigma 8), 8 keypoint templates cut from a clean render of
// the tool on black at the predicted pose, the tool in the image shifted by (13, -9) px from it.
// Each benchmark reports the time per frame (all 8 keypoints) and, as counters, the mean and the
// worst keypoint error in pixels and how many of the 8 were found.
//   build/release/sarpd-bench-line2d
// cv::linemod needs image sides divisible by T at each pyramid level; the argument is T.

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd/linemod.hpp>

#include <sarpd/tracking/gradient_orientations.hpp>
#include <sarpd/tracking/gradient_template.hpp>
#include <sarpd/tracking/template_match.hpp>

namespace {

using namespace sarpd::tracking;

constexpr int kWidth = 720;
constexpr int kHeight = 576;
constexpr int kRadius = 40;
constexpr int kHalf = 24;
const cv::Point2d kShift(13.0, -9.0);

struct Pose {
  cv::Point2d origin{360.0, 288.0};
  double angle = 0.5;
  [[nodiscard]] cv::Point2d apply(cv::Point2d p) const {
    const double c = std::cos(angle);
    const double s = std::sin(angle);
    return origin + cv::Point2d(c * p.x - s * p.y, s * p.x + c * p.y);
  }
};

/// Whole-pixel shifts only, so cv::fillPoly's anti-aliasing moves exactly with the tool.
void drawTool(cv::Mat& image, const Pose& pose, const cv::Scalar& colour) {
  std::vector<cv::Point2d> ellipse;
  for (int i = 0; i < 48; ++i) {
    const double a = 2.0 * CV_PI * i / 48.0;
    ellipse.emplace_back(14.0 + 13.0 * std::cos(a), 11.0 * std::sin(a));
  }
  const std::vector<std::vector<cv::Point2d>> parts{{{-120, -8}, {8, -8}, {8, 8}, {-120, 8}},
                                                    ellipse,
                                                    {{22, -10}, {58, -6}, {58, -1}, {24, -1}},
                                                    {{22, 10}, {58, 6}, {58, 1}, {24, 1}}};
  for (const auto& part : parts) {
    std::vector<cv::Point> pts;
    for (const cv::Point2d& p : part) {
      const cv::Point2d q = pose.apply(p) * 16.0;
      pts.emplace_back(static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y)));
    }
    cv::fillPoly(image, std::vector<std::vector<cv::Point>>{pts}, colour, cv::LINE_AA, 4);
  }
}

const std::vector<cv::Point2d>& keypoints() {
  static const std::vector<cv::Point2d> k{{14, 0},   {58, 0},  {22, -10}, {22, 10},
                                          {14, -11}, {14, 11}, {8, -8},   {40, 0}};
  return k;
}

struct Scene {
  cv::Mat image;
  cv::Mat render;
  Pose predicted;
  Pose truth;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene out;
    out.truth.origin += kShift;
    cv::theRNG().state = 7;
    cv::Mat coarse(kHeight / 24, kWidth / 24, CV_32FC1);
    cv::randu(coarse, -1.0, 1.0);
    cv::Mat blobs;
    cv::resize(coarse, blobs, cv::Size(kWidth, kHeight), 0, 0, cv::INTER_CUBIC);
    std::vector<cv::Mat> channels{60.0f + 15.0f * blobs, 70.0f + 20.0f * blobs,
                                  150.0f + 40.0f * blobs};
    cv::Mat tissue;
    cv::merge(channels, tissue);
    tissue.convertTo(out.image, CV_8UC3);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 25; ++i) {
      std::vector<cv::Point> vessel;
      cv::Point2d p(u(rng) * kWidth, u(rng) * kHeight);
      for (int k = 0; k < 8; ++k) {
        vessel.emplace_back(static_cast<int>(p.x), static_cast<int>(p.y));
        p += cv::Point2d(50.0 * u(rng) - 25.0, 50.0 * u(rng) - 25.0);
      }
      cv::polylines(out.image, std::vector<std::vector<cv::Point>>{vessel}, false,
                    cv::Scalar(45, 40, 110), 2, cv::LINE_AA);
    }
    drawTool(out.image, out.truth, cv::Scalar(165, 170, 178));
    cv::Mat noise(out.image.size(), CV_16SC3);
    cv::randn(noise, 0.0, 8.0);
    cv::Mat sum;
    out.image.convertTo(sum, CV_16SC3);
    sum += noise;
    sum.convertTo(out.image, CV_8UC3);
    out.render = cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar(0, 0, 0));
    drawTool(out.render, out.predicted, cv::Scalar(200, 200, 200));
    return out;
  }();
  return s;
}

cv::Rect patchAround(cv::Point2d p) {
  return {static_cast<int>(std::lround(p.x)) - kHalf, static_cast<int>(std::lround(p.y)) - kHalf,
          2 * kHalf + 1, 2 * kHalf + 1};
}

void report(benchmark::State& state, const std::vector<double>& errors, int found) {
  double sum = 0.0;
  double worst = 0.0;
  for (double e : errors) {
    sum += e;
    worst = std::max(worst, e);
  }
  state.counters["mean_err_px"] = errors.empty() ? -1.0 : sum / static_cast<double>(errors.size());
  state.counters["max_err_px"] = errors.empty() ? -1.0 : worst;
  state.counters["found"] = found;
}

void BM_Sarpd(benchmark::State& state) {
  const Scene& s = scene();
  const GradientOptions gradient;
  std::vector<GradientTemplate> templates;
  for (const cv::Point2d& k : keypoints()) {
    const cv::Point2d p = s.predicted.apply(k);
    templates.push_back(extractTemplate(s.render, patchAround(p), p, gradient, {}).templ);
  }
  std::vector<MatchResult> results(templates.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < templates.size(); ++i) {
      const cv::Point2d p = s.predicted.apply(keypoints()[i]);
      const ResponseMaps maps =
          computeResponseMaps(s.image, searchRegion(templates[i], p, kRadius), gradient);
      results[i] = matchTemplate(maps, templates[i], p, kRadius, {});
    }
    benchmark::DoNotOptimize(results.data());
  }
  std::vector<double> errors;
  int found = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (!results[i].found()) continue;
    ++found;
    const cv::Point2d d = results[i].anchor_px - s.truth.apply(keypoints()[i]);
    errors.push_back(std::hypot(d.x, d.y));
  }
  report(state, errors, found);
}
BENCHMARK(BM_Sarpd)->Unit(benchmark::kMillisecond);

/// Of that, the response maps alone (the same 8 regions).
void BM_SarpdResponseMapsOnly(benchmark::State& state) {
  const Scene& s = scene();
  const GradientOptions gradient;
  std::vector<cv::Rect> regions;
  for (const cv::Point2d& k : keypoints()) {
    const cv::Point2d p = s.predicted.apply(k);
    const GradientTemplate t = extractTemplate(s.render, patchAround(p), p, gradient, {}).templ;
    regions.push_back(searchRegion(t, p, kRadius));
  }
  for (auto _ : state)
    for (const cv::Rect& r : regions) {
      ResponseMaps maps = computeResponseMaps(s.image, r, gradient);
      benchmark::DoNotOptimize(maps.roi);
    }
}
BENCHMARK(BM_SarpdResponseMapsOnly)->Unit(benchmark::kMillisecond);

/// One linemod class per keypoint; templates from the render masked to the tool's silhouette in
/// the keypoint's patch.
/// Returns each class's keypoint offset from its template's top-left.
std::vector<cv::Point2d> linemodTemplates(cv::linemod::Detector& detector) {
  const Scene& s = scene();
  std::vector<cv::Point2d> offsets;
  for (std::size_t i = 0; i < keypoints().size(); ++i) {
    const cv::Point2d p = s.predicted.apply(keypoints()[i]);
    // linemod takes its features on the border of the object mask only: the silhouette.
    cv::Mat silhouette;
    cv::cvtColor(s.render, silhouette, cv::COLOR_BGR2GRAY);
    cv::Mat mask(s.render.size(), CV_8UC1, cv::Scalar(0));
    const cv::Rect patch = patchAround(p) & cv::Rect(0, 0, kWidth, kHeight);
    mask(patch).setTo(255, silhouette(patch) > 0);
    cv::Rect box;
    const int id = detector.addTemplate({s.render}, "kp" + std::to_string(i), mask, &box);
    offsets.push_back(id < 0 ? cv::Point2d(NAN, NAN) : p - cv::Point2d(box.tl()));
  }
  return offsets;
}

/// One pyramid level of step T (linemod scores every T-th position there, so T is also its
/// resolution); a second level would need templates of at least 63 features at half size.
cv::Ptr<cv::linemod::Detector> makeDetector(int T) {
  std::vector<cv::Ptr<cv::linemod::Modality>> modalities{
      cv::makePtr<cv::linemod::ColorGradient>(10.0f, 63, 55.0f)};
  return cv::makePtr<cv::linemod::Detector>(modalities, std::vector<int>{T});
}

/// linemod over the whole image (its design: a global search over a pyramid), best per class.
void BM_LinemodWholeImage(benchmark::State& state) {
  const Scene& s = scene();
  auto detector = makeDetector(static_cast<int>(state.range(0)));
  const std::vector<cv::Point2d> offsets = linemodTemplates(*detector);
  std::vector<cv::linemod::Match> matches;
  for (auto _ : state) {
    matches.clear();
    detector->match({s.image}, 60.0f, matches);
    benchmark::DoNotOptimize(matches.data());
  }
  std::vector<double> errors;
  int found = 0;
  for (std::size_t i = 0; i < keypoints().size(); ++i) {
    const std::string id = "kp" + std::to_string(i);
    for (const cv::linemod::Match& m : matches) {  // sorted best first
      if (m.class_id != id) continue;
      ++found;
      const cv::Point2d d = cv::Point2d(m.x, m.y) + offsets[i] - s.truth.apply(keypoints()[i]);
      errors.push_back(std::hypot(d.x, d.y));
      break;
    }
  }
  report(state, errors, found);
}
BENCHMARK(BM_LinemodWholeImage)->Arg(4)->Arg(2)->Unit(benchmark::kMillisecond);

/// linemod on a 128x128 crop around each predicted keypoint (the search window and the
/// template), one class each.
void BM_LinemodCropped(benchmark::State& state) {
  const Scene& s = scene();
  auto detector = makeDetector(static_cast<int>(state.range(0)));
  const std::vector<cv::Point2d> offsets = linemodTemplates(*detector);
  std::vector<cv::Rect> crops;
  for (const cv::Point2d& k : keypoints()) {
    const cv::Point2d p = s.predicted.apply(k);
    cv::Rect r(static_cast<int>(p.x) - 64, static_cast<int>(p.y) - 64, 128, 128);
    r.x = std::clamp(r.x, 0, kWidth - 128);
    r.y = std::clamp(r.y, 0, kHeight - 128);
    crops.push_back(r);
  }
  std::vector<std::vector<cv::linemod::Match>> matches(crops.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < crops.size(); ++i) {
      matches[i].clear();
      detector->match({s.image(crops[i]).clone()}, 60.0f, matches[i], {"kp" + std::to_string(i)});
    }
    benchmark::DoNotOptimize(matches.data());
  }
  std::vector<double> errors;
  int found = 0;
  for (std::size_t i = 0; i < crops.size(); ++i) {
    if (matches[i].empty()) continue;
    ++found;
    const cv::linemod::Match& m = matches[i].front();
    const cv::Point2d d = cv::Point2d(crops[i].x + m.x, crops[i].y + m.y) + offsets[i] -
                          s.truth.apply(keypoints()[i]);
    errors.push_back(std::hypot(d.x, d.y));
  }
  report(state, errors, found);
}
BENCHMARK(BM_LinemodCropped)->Arg(4)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
