// The LINE-2D matcher on synthetic endoscope scenes: a grey tool (shaft, joint, two jaws) over a
// textured, noisy tissue-red background, its templates cut from a clean render of the same tool
// on black at the predicted pose. The matcher must find known shifts (whole and sub-pixel) to
// half a pixel, tolerate a slightly rotated or scaled tool, refuse blank and noise images, keep
// to its search window and report ambiguous matches.

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/testing/errors.hpp>
#include <sarpd/tracking/gradient_orientations.hpp>
#include <sarpd/tracking/gradient_template.hpp>
#include <sarpd/tracking/template_match.hpp>

namespace sarpd::tracking {
namespace {

constexpr int kWidth = 720;
constexpr int kHeight = 576;
constexpr int kRadius = 40;     // search window half-size, pixels
constexpr int kPatchHalf = 24;  // template patch half-size

/// Where the tool lies in the image: its frame's origin, rotation and scale.
struct ToolPose {
  cv::Point2d origin{360.0, 288.0};
  double angle_rad = 0.3;
  double scale = 1.0;

  [[nodiscard]] cv::Point2d apply(cv::Point2d p) const {
    const double c = std::cos(angle_rad);
    const double s = std::sin(angle_rad);
    return origin + scale * cv::Point2d(c * p.x - s * p.y, s * p.x + c * p.y);
  }
};

/// Keypoints in the tool frame: the joint, the jaw tip, a point on the shaft (ambiguous along
/// it: two parallel edges).
const cv::Point2d kJoint{14.0, 0.0};
const cv::Point2d kJawTip{58.0, 0.0};
const cv::Point2d kShaft{-60.0, 0.0};

constexpr int kShift = 4;  // fixed-point bits of cv::fillPoly and cv::polylines
cv::Point fixedPoint(cv::Point2d p) {
  return {static_cast<int>(std::lround(p.x * (1 << kShift))),
          static_cast<int>(std::lround(p.y * (1 << kShift)))};
}

/// The tool's outline in its own frame: a shaft, an elliptic joint and two blunt jaws.
std::vector<std::vector<cv::Point2d>> toolPolygons() {
  std::vector<cv::Point2d> ellipse;
  for (int i = 0; i < 48; ++i) {
    const double a = 2.0 * CV_PI * i / 48.0;
    ellipse.emplace_back(14.0 + 13.0 * std::cos(a), 11.0 * std::sin(a));
  }
  return {{{-120, -8}, {8, -8}, {8, 8}, {-120, 8}},
          ellipse,
          {{22, -10}, {58, -6}, {58, -1}, {24, -1}},
          {{22, 10}, {58, 6}, {58, 1}, {24, 1}}};
}

/// Fills polygons (image pixels, OpenCV's centre convention) with exact sub-pixel coverage:
/// drawn 8x supersampled, averaged down. (cv::fillPoly's own anti-aliasing is not: a polygon
/// moved by half a pixel moves its centroid by 0.07 px.)
void fillCoverage(cv::Mat& image, const std::vector<std::vector<cv::Point2d>>& polygons,
                  const cv::Scalar& colour) {
  constexpr int kSuper = 8;
  cv::Point2d lo = polygons[0][0];
  cv::Point2d hi = lo;
  for (const auto& poly : polygons)
    for (const cv::Point2d& p : poly) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
  const cv::Point tl(static_cast<int>(std::floor(lo.x)) - 2,
                     static_cast<int>(std::floor(lo.y)) - 2);
  const cv::Point br(static_cast<int>(std::ceil(hi.x)) + 3, static_cast<int>(std::ceil(hi.y)) + 3);
  const cv::Rect region = cv::Rect(tl, br) & cv::Rect(0, 0, image.cols, image.rows);
  if (region.empty()) return;
  cv::Mat super(region.height * kSuper, region.width * kSuper, CV_8UC1, cv::Scalar(0));
  for (const auto& poly : polygons) {
    std::vector<cv::Point> pts;
    // Pixel i spans [i - 0.5, i + 0.5]: its sub-pixel k is centred at i - 0.5 + (k + 0.5) / 8.
    for (const cv::Point2d& p : poly)
      pts.push_back(fixedPoint(kSuper * (p - cv::Point2d(region.tl()) + cv::Point2d(0.5, 0.5)) -
                               cv::Point2d(0.5, 0.5)));
    cv::fillPoly(super, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(255), cv::LINE_8,
                 kShift);
  }
  cv::Mat coverage;
  cv::resize(super, coverage, region.size(), 0, 0, cv::INTER_AREA);
  cv::Mat roi = image(region);
  for (int y = 0; y < region.height; ++y)
    for (int x = 0; x < region.width; ++x) {
      const double a = coverage.at<std::uint8_t>(y, x) / 255.0;
      if (a == 0.0) continue;
      auto& px = roi.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c)
        px[c] = cv::saturate_cast<std::uint8_t>((1.0 - a) * px[c] + a * colour[c]);
    }
}

void drawTool(cv::Mat& image, const ToolPose& pose, const cv::Scalar& colour) {
  std::vector<std::vector<cv::Point2d>> polygons = toolPolygons();
  for (auto& poly : polygons)
    for (cv::Point2d& p : poly)
      p = pose.apply(p);
  fillCoverage(image, polygons, colour);
}

/// Tissue: a red base, smooth blobs, a few darker vessels, and white noise of sigma `noise`.
cv::Mat background(std::mt19937& rng, double noise) {
  cv::theRNG().state = rng();  // cv::randu and cv::randn draw from OpenCV's global generator
  cv::Mat coarse(kHeight / 24, kWidth / 24, CV_32FC1);
  cv::randu(coarse, -1.0, 1.0);
  cv::Mat blobs;
  cv::resize(coarse, blobs, cv::Size(kWidth, kHeight), 0, 0, cv::INTER_CUBIC);
  cv::Mat image(kHeight, kWidth, CV_8UC3);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const float b = blobs.at<float>(y, x);
      image.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<std::uint8_t>(60.0f + 15.0f * b),
                                            cv::saturate_cast<std::uint8_t>(70.0f + 20.0f * b),
                                            cv::saturate_cast<std::uint8_t>(150.0f + 40.0f * b));
    }
  std::uniform_real_distribution<double> ux(0.0, kWidth);
  std::uniform_real_distribution<double> uy(0.0, kHeight);
  for (int i = 0; i < 25; ++i) {
    std::vector<cv::Point> vessel;
    cv::Point2d p(ux(rng), uy(rng));
    std::uniform_real_distribution<double> step(-25.0, 25.0);
    for (int k = 0; k < 8; ++k) {
      vessel.push_back(fixedPoint(p));
      p += cv::Point2d(step(rng), step(rng));
    }
    cv::polylines(image, std::vector<std::vector<cv::Point>>{vessel}, false,
                  cv::Scalar(45, 40, 110), 2, cv::LINE_AA, kShift);
  }
  if (noise > 0.0) {
    cv::Mat n(image.size(), CV_16SC3);
    cv::randn(n, 0.0, noise);
    cv::Mat sum;
    image.convertTo(sum, CV_16SC3);
    sum += n;
    sum.convertTo(image, CV_8UC3);
  }
  return image;
}

cv::Mat scene(const ToolPose& pose, std::mt19937& rng, double noise) {
  cv::Mat bg = background(rng, 0.0);
  drawTool(bg, pose, cv::Scalar(165, 170, 178));
  if (noise > 0.0) {
    cv::theRNG().state = rng();
    cv::Mat n(bg.size(), CV_16SC3);
    cv::randn(n, 0.0, noise);
    cv::Mat sum;
    bg.convertTo(sum, CV_16SC3);
    sum += n;
    sum.convertTo(bg, CV_8UC3);
  }
  return bg;
}

/// The tracker's render: the tool alone, brighter, on black.
cv::Mat render(const ToolPose& pose) {
  cv::Mat image(kHeight, kWidth, CV_8UC3, cv::Scalar(0, 0, 0));
  drawTool(image, pose, cv::Scalar(200, 200, 200));
  return image;
}

cv::Rect patchAround(cv::Point2d p) {
  return {static_cast<int>(std::lround(p.x)) - kPatchHalf,
          static_cast<int>(std::lround(p.y)) - kPatchHalf, 2 * kPatchHalf + 1, 2 * kPatchHalf + 1};
}

GradientTemplate templateOf(const ToolPose& pose, cv::Point2d keypoint) {
  const cv::Point2d k = pose.apply(keypoint);
  const TemplateExtraction e =
      extractTemplate(render(pose), patchAround(k), k, GradientOptions{}, TemplateOptions{});
  EXPECT_EQ(e.status, TemplateStatus::kOk) << toString(e.status);
  return e.templ;
}

/// Computes the response maps the tracker would for this search, and matches.
MatchResult search(const cv::Mat& image, const GradientTemplate& t, cv::Point2d predicted,
                   int radius = kRadius) {
  const ResponseMaps maps =
      computeResponseMaps(image, searchRegion(t, predicted, radius), GradientOptions{});
  return matchTemplate(maps, t, predicted, radius, MatchOptions{});
}

double distance(cv::Point2d a, cv::Point2d b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

// --- orientations and responses -------------------------------------------------------------

// A straight edge at a known direction lands in the bin of its gradient's direction folded to
// [0, 180 deg), for either polarity; away from the edge nothing is kept.
TEST(GradientOrientations, QuantizesAKnownEdgeDirection) {
  // Over the whole circle, at each bin's centre and 7 degrees either side of it (clear of the
  // bins' borders, where the direction of an anti-aliased edge is a fraction of a degree off).
  for (int i = 0; i < 3 * 16; ++i) {
    const double degrees = 11.25 + 22.5 * (i / 3) + 7.0 * (i % 3 - 1);
    const double a = degrees * CV_PI / 180.0;
    const cv::Point2d n(std::cos(a), std::sin(a));
    const cv::Point2d c(50.0, 50.0);
    const cv::Point2d t(-n.y, n.x);
    cv::Mat bgr(101, 101, CV_8UC3, cv::Scalar(40, 40, 40));
    fillCoverage(bgr, {{c + 200 * t, c + 200 * t + 200 * n, c - 200 * t + 200 * n, c - 200 * t}},
                 cv::Scalar(200, 200, 200));
    cv::Mat image;
    cv::extractChannel(bgr, image, 0);
    const cv::Mat q = quantizeOrientations(image, cv::Rect(0, 0, 101, 101), GradientOptions{});
    ASSERT_EQ(q.size(), image.size());
    const int expected = static_cast<int>(std::fmod(degrees, 180.0) / 22.5);
    EXPECT_EQ(q.at<std::uint8_t>(50, 50), 1u << expected) << degrees << " deg";
    const cv::Point far(static_cast<int>(std::lround(50 + 30 * n.x)),
                        static_cast<int>(std::lround(50 + 30 * n.y)));
    EXPECT_EQ(q.at<std::uint8_t>(far), 0u) << degrees << " deg";
  }
}

// The colour channel with the largest gradient decides: an edge only in red is found in BGR.
TEST(GradientOrientations, TakesTheStrongestColourChannel) {
  cv::Mat image(60, 60, CV_8UC3, cv::Scalar(80, 80, 40));
  image(cv::Rect(30, 0, 30, 60)).setTo(cv::Scalar(80, 80, 200));  // a vertical edge in red only
  const cv::Mat q = quantizeOrientations(image, cv::Rect(0, 0, 60, 60), GradientOptions{});
  EXPECT_EQ(q.at<std::uint8_t>(30, 30), 1u << 0);
  cv::Mat grey;
  cv::extractChannel(image, grey, 0);  // the blue channel alone has no edge
  EXPECT_EQ(cv::countNonZero(quantizeOrientations(grey, cv::Rect(0, 0, 60, 60), {})), 0);
}

// Computing inside a region gives what the whole image gives there (the region only limits the
// work), clipped to the image; outside it gives nothing; a wrong type is a programming error.
TEST(GradientOrientations, RegionGivesTheWholeImageResult) {
  std::mt19937 rng(7);
  ToolPose pose;
  const cv::Mat image = scene(pose, rng, 8.0);
  const GradientOptions o;
  const cv::Mat whole = quantizeOrientations(image, cv::Rect(0, 0, kWidth, kHeight), o);
  const cv::Rect roi(300, 240, 90, 70);
  const cv::Mat part = quantizeOrientations(image, roi, o);
  ASSERT_EQ(part.size(), roi.size());
  EXPECT_EQ(cv::countNonZero(part != whole(roi)), 0);
  EXPECT_GT(cv::countNonZero(part), 100);

  const cv::Rect corner(kWidth - 30, -20, 80, 60);
  const cv::Mat clipped = quantizeOrientations(image, corner, o);
  const cv::Rect inside = corner & cv::Rect(0, 0, kWidth, kHeight);
  ASSERT_EQ(clipped.size(), inside.size());
  EXPECT_EQ(cv::countNonZero(clipped != whole(inside)), 0);

  EXPECT_TRUE(quantizeOrientations(image, cv::Rect(kWidth + 5, 0, 10, 10), o).empty());
  EXPECT_TRUE(quantizeOrientations(cv::Mat(), cv::Rect(0, 0, 10, 10), o).empty());
  cv::Mat floats(50, 50, CV_32FC1, cv::Scalar(0.0f));
  EXPECT_NE(testing::errorOf([&] {
              (void)quantizeOrientations(floats, {0, 0, 10, 10}, o);
            }).find("CV_8UC1 or CV_8UC3"),
            std::string::npos);
  EXPECT_NE(testing::errorOf([&] {
              (void)computeResponseMaps(floats, {0, 0, 10, 10}, o);
            }).find("CV_8UC1 or CV_8UC3"),
            std::string::npos);
}

TEST(ResponseMaps, SpreadingAndSimilarityAreLineMods) {
  cv::Mat q(11, 11, CV_8UC1, cv::Scalar(0));
  q.at<std::uint8_t>(5, 5) = 1u << 3;
  q.at<std::uint8_t>(0, 10) = 1u << 6;
  const cv::Mat s = spreadOrientations(q, 5);
  for (int y = 0; y < 11; ++y)
    for (int x = 0; x < 11; ++x) {
      std::uint8_t expected = 0;
      if (std::abs(x - 5) <= 2 && std::abs(y - 5) <= 2) expected |= 1u << 3;
      if (x >= 8 && y <= 2) expected |= 1u << 6;
      EXPECT_EQ(s.at<std::uint8_t>(y, x), expected) << x << "," << y;
    }
  EXPECT_EQ(orientationSimilarity(0, 1u << 0), 4);
  EXPECT_EQ(orientationSimilarity(0, 1u << 1), 1);
  EXPECT_EQ(orientationSimilarity(0, 1u << 7), 1);  // 0 and 7 are neighbours
  EXPECT_EQ(orientationSimilarity(0, 1u << 2), 0);
  EXPECT_EQ(orientationSimilarity(4, (1u << 0) | (1u << 4)), 4);
  EXPECT_EQ(orientationSimilarity(4, 0), 0);

  // The maps of a region are the similarities to the spread orientations of the whole image.
  std::mt19937 rng(3);
  const cv::Mat image = scene(ToolPose{}, rng, 5.0);
  const GradientOptions o;
  const cv::Mat spread_whole =
      spreadOrientations(quantizeOrientations(image, cv::Rect(0, 0, kWidth, kHeight), o), o.spread);
  const cv::Rect roi(320, 250, 60, 50);
  const ResponseMaps maps = computeResponseMaps(image, roi, o);
  ASSERT_EQ(maps.roi, roi);
  for (int bin = 0; bin < kOrientationBins; ++bin)
    for (int y = 0; y < roi.height; ++y)
      for (int x = 0; x < roi.width; ++x)
        ASSERT_EQ(maps.spread[bin].at<std::uint8_t>(y, x),
                  orientationSimilarity(bin, spread_whole.at<std::uint8_t>(roi.y + y, roi.x + x)))
            << bin << " at " << x << "," << y;
  EXPECT_TRUE(computeResponseMaps(image, cv::Rect(-50, -50, 20, 20), o).empty());
}

// --- templates --------------------------------------------------------------------------------

TEST(GradientTemplate, KeepsScatteredStrongFeaturesOfThePatch) {
  const ToolPose pose;
  const cv::Mat r = render(pose);
  const cv::Point2d k = pose.apply(kJoint);
  const TemplateOptions options;
  const TemplateExtraction e = extractTemplate(r, patchAround(k), k, GradientOptions{}, options);
  ASSERT_EQ(e.status, TemplateStatus::kOk);
  const GradientTemplate& t = e.templ;
  EXPECT_EQ(static_cast<int>(t.features.size()), options.max_features);
  EXPECT_GT(e.candidates, 2 * options.max_features);
  EXPECT_LE(std::abs(t.anchor_offset.x), 0.5);
  EXPECT_LE(std::abs(t.anchor_offset.y), 0.5);
  const cv::Point ref(static_cast<int>(std::lround(k.x)), static_cast<int>(std::lround(k.y)));
  EXPECT_NEAR(ref.x + t.anchor_offset.x, k.x, 1e-12);
  const cv::Mat q = quantizeOrientations(r, cv::Rect(0, 0, kWidth, kHeight), GradientOptions{});
  double mean_nearest = 0.0;
  for (std::size_t i = 0; i < t.features.size(); ++i) {
    const TemplateFeature& f = t.features[i];
    // On a kept orientation of the render, of that bin, inside the patch and the extent.
    EXPECT_EQ(q.at<std::uint8_t>(ref.y + f.dy, ref.x + f.dx), 1u << f.bin);
    EXPECT_LE(std::abs(f.dx), kPatchHalf);
    EXPECT_LE(std::abs(f.dy), kPatchHalf);
    EXPECT_TRUE(t.extent.contains(cv::Point(f.dx, f.dy)));
    int nearest2 = 1 << 30;
    for (std::size_t j = 0; j < t.features.size(); ++j) {
      const int dx = f.dx - t.features[j].dx;
      const int dy = f.dy - t.features[j].dy;
      if (j != i) nearest2 = std::min(nearest2, dx * dx + dy * dy);
    }
    mean_nearest +=
        std::sqrt(static_cast<double>(nearest2)) / static_cast<double>(t.features.size());
  }
  // Scattered: on thinned edges of about twice as many candidates, the features are about two
  // pixels apart on average (the strongest ones alone would be side by side, 1 to 1.4 apart).
  EXPECT_GE(mean_nearest, 1.8) << e.candidates << " candidates";
  RecordProperty("mean_nearest_px", std::to_string(mean_nearest));
}

// Cut from one gradient pass over a region holding the patches (the tracker's way): the same
// templates as each cut from the render, in the render's middle and at its border.
TEST(GradientTemplate, CutFromSharedGradientsIsTheSame) {
  const ToolPose pose;
  const cv::Mat r = render(pose);
  const GradientOptions gradient;
  const TemplateOptions options;
  const std::vector<cv::Point2d> anchors{pose.apply(kJoint),
                                         pose.apply(kJawTip),
                                         pose.apply(kShaft),
                                         {3.4, 200.6},
                                         {kWidth - 2.2, 290.0}};
  cv::Rect region;
  for (const cv::Point2d& a : anchors)
    region |= patchAround(a);
  const RenderGradients shared = renderGradients(r, region, gradient);
  int found = 0;
  for (const cv::Point2d& a : anchors) {
    const TemplateExtraction one = extractTemplate(r, patchAround(a), a, gradient, options);
    const TemplateExtraction from = extractTemplate(shared, patchAround(a), a, options);
    ASSERT_EQ(one.status, from.status);
    EXPECT_EQ(one.candidates, from.candidates);
    ASSERT_EQ(one.templ.features.size(), from.templ.features.size());
    for (std::size_t i = 0; i < one.templ.features.size(); ++i) {
      EXPECT_EQ(one.templ.features[i].dx, from.templ.features[i].dx);
      EXPECT_EQ(one.templ.features[i].dy, from.templ.features[i].dy);
      EXPECT_EQ(one.templ.features[i].bin, from.templ.features[i].bin);
    }
    ASSERT_EQ(one.templ.edges.size(), from.templ.edges.size());
    for (std::size_t i = 0; i < one.templ.edges.size(); ++i) {
      EXPECT_EQ(one.templ.edges[i].dx, from.templ.edges[i].dx);
      EXPECT_EQ(one.templ.edges[i].gx, from.templ.edges[i].gx);
      EXPECT_EQ(one.templ.edges[i].gy, from.templ.edges[i].gy);
    }
    EXPECT_EQ(one.templ.extent, from.templ.extent);
    EXPECT_EQ(one.templ.anchor_offset, from.templ.anchor_offset);
    found += one.status == TemplateStatus::kOk ? 1 : 0;
  }
  EXPECT_GE(found, 3);  // the tool's three keypoints
  // A patch the pass does not hold is the caller's bug.
  const cv::Rect small(300, 250, 20, 20);
  const RenderGradients part = renderGradients(r, small, gradient);
  EXPECT_NE(testing::errorOf([&] {
              (void)extractTemplate(part, patchAround(pose.apply(kJoint)), pose.apply(kJoint),
                                    options);
            }).find("does not hold"),
            std::string::npos);
  // Outside the render: no template, as from the render itself.
  EXPECT_EQ(extractTemplate(part, cv::Rect(kWidth + 10, 0, 20, 20), {kWidth + 20.0, 10.0}, options)
                .status,
            TemplateStatus::kEmptyPatch);
}

TEST(GradientTemplate, EmptyOrFeaturelessPatchesGiveNoTemplate) {
  const cv::Mat black(100, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  const TemplateExtraction none =
      extractTemplate(black, {20, 20, 40, 40}, {40.0, 40.0}, GradientOptions{}, TemplateOptions{});
  EXPECT_EQ(none.status, TemplateStatus::kTooFewFeatures);
  EXPECT_TRUE(none.templ.empty());
  EXPECT_EQ(extractTemplate(black, {200, 20, 40, 40}, {220.0, 40.0}, {}, {}).status,
            TemplateStatus::kEmptyPatch);
  EXPECT_EQ(extractTemplate(cv::Mat(), {0, 0, 40, 40}, {20.0, 20.0}, {}, {}).status,
            TemplateStatus::kEmptyPatch);
  // A corner of a tiny square: a few strong pixels, fewer than min_features.
  cv::Mat dot = black.clone();
  dot.at<cv::Vec3b>(50, 50) = cv::Vec3b(255, 255, 255);
  EXPECT_EQ(extractTemplate(dot, {30, 30, 40, 40}, {50.0, 50.0}, {}, {}).status,
            TemplateStatus::kTooFewFeatures);
  const cv::Mat wrong(100, 100, CV_16UC1, cv::Scalar(0));
  EXPECT_NE(testing::errorOf([&] {
              (void)extractTemplate(wrong, {0, 0, 40, 40}, {20.0, 20.0}, {}, {});
            }).find("CV_8UC1 or CV_8UC3"),
            std::string::npos);
  EXPECT_NE(testing::errorOf([&] {
              (void)extractTemplate(black, {0, 0, 40, 40}, {NAN, 1.0}, {}, {});
            }).find("finite"),
            std::string::npos);
}

// --- matching ---------------------------------------------------------------------------------

struct Errors {
  std::vector<double> e;
  [[nodiscard]] double max() const { return *std::max_element(e.begin(), e.end()); }
  [[nodiscard]] double rms() const {
    double s = 0.0;
    for (double v : e)
      s += v * v;
    return std::sqrt(s / static_cast<double>(e.size()));
  }
};

/// Random shifts of the tool from its predicted pose (whole pixels, or sixteenths), over noise
/// levels; every keypoint must be found where the shifted tool has it.
Errors shiftedScenes(bool sub_pixel, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> whole(-30, 30);
  std::uniform_int_distribution<int> sixteenths(-30 * 16, 30 * 16);
  std::uniform_real_distribution<double> angle(-CV_PI, CV_PI);
  Errors errors;
  for (int trial = 0; trial < 24; ++trial) {
    const double noise = std::array{0.0, 5.0, 10.0, 20.0}[trial % 4];
    ToolPose predicted;
    predicted.angle_rad = angle(rng);
    const cv::Point2d shift = sub_pixel
                                  ? cv::Point2d(sixteenths(rng) / 16.0, sixteenths(rng) / 16.0)
                                  : cv::Point2d(whole(rng), whole(rng));
    ToolPose truth = predicted;
    truth.origin += shift;
    const cv::Mat image = scene(truth, rng, noise);
    for (const cv::Point2d& kp : {kJoint, kJawTip}) {
      const GradientTemplate t = templateOf(predicted, kp);
      const MatchResult m = search(image, t, predicted.apply(kp));
      EXPECT_TRUE(m.found()) << "trial " << trial << " noise " << noise << " score " << m.score;
      errors.e.push_back(distance(m.anchor_px, truth.apply(kp)));
      EXPECT_LT(errors.e.back(), 0.75)
          << "trial " << trial << " noise " << noise << " shift " << shift << " found "
          << m.anchor_px << " true " << truth.apply(kp);
    }
  }
  return errors;
}

// Half a pixel for (nearly) every match: over other seeds about 1 match in 100 lands 0.5 to
// 0.6 px off at the higher noise levels, so the bound on each is 0.75 px and at most one of the
// 48 may pass 0.5.
void expectHalfPixel(const Errors& e) {
  EXPECT_LT(e.max(), 0.75);
  EXPECT_LE(std::count_if(e.e.begin(), e.e.end(), [](double v) { return v >= 0.5; }), 1);
  ::testing::Test::RecordProperty("rms_px", std::to_string(e.rms()));
  ::testing::Test::RecordProperty("max_px", std::to_string(e.max()));
}

TEST(TemplateMatch, FindsWholePixelShifts) {
  expectHalfPixel(shiftedScenes(false, 11));
}

// Rounding to the nearest pixel would give an RMS of about 0.4 px; the sub-pixel top must do
// much better.
TEST(TemplateMatch, FindsSubPixelShifts) {
  const Errors e = shiftedScenes(true, 12);
  expectHalfPixel(e);
  EXPECT_LT(e.rms(), 0.25) << "max " << e.max();
}

// The tool a few degrees turned and a few percent larger or smaller than predicted (a hand-eye
// or kinematic error), about a random point: the keypoints within 1.5 px.
TEST(TemplateMatch, ToleratesSmallRotationAndScale) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> turn(-4.0 * CV_PI / 180.0, 4.0 * CV_PI / 180.0);
  std::uniform_real_distribution<double> scale(0.96, 1.04);
  std::uniform_real_distribution<double> shift(-25.0, 25.0);
  std::uniform_real_distribution<double> angle(-CV_PI, CV_PI);
  double worst = 0.0;
  for (int trial = 0; trial < 16; ++trial) {
    ToolPose predicted;
    predicted.angle_rad = angle(rng);
    ToolPose truth = predicted;
    truth.angle_rad += turn(rng);
    truth.scale = scale(rng);
    truth.origin += cv::Point2d(shift(rng), shift(rng));
    const cv::Mat image = scene(truth, rng, 8.0);
    for (const cv::Point2d& kp : {kJoint, kJawTip}) {
      const MatchResult m = search(image, templateOf(predicted, kp), predicted.apply(kp));
      EXPECT_TRUE(m.found()) << trial << " score " << m.score;
      const double e = distance(m.anchor_px, truth.apply(kp));
      worst = std::max(worst, e);
      EXPECT_LT(e, 1.5) << "trial " << trial << " turned "
                        << (truth.angle_rad - predicted.angle_rad) * 180.0 / CV_PI << " deg, scale "
                        << truth.scale;
    }
  }
  RecordProperty("worst_px", std::to_string(worst));
}

// No tool: blank, pure noise, tissue alone. Nothing is found and the score stays low.
TEST(TemplateMatch, BlankOrNoiseIsNotFound) {
  std::mt19937 rng(5);
  const ToolPose pose;
  const GradientTemplate t = templateOf(pose, kJoint);
  const cv::Point2d k = pose.apply(kJoint);

  const cv::Mat blank(kHeight, kWidth, CV_8UC3, cv::Scalar(60, 70, 150));
  const MatchResult b = search(blank, t, k);
  EXPECT_EQ(b.status, MatchStatus::kBelowThreshold);
  EXPECT_EQ(b.score, 0.0);

  cv::Mat noise(kHeight, kWidth, CV_8UC3);
  cv::theRNG().state = rng();
  cv::randn(noise, cv::Scalar(100, 100, 100), cv::Scalar(40, 40, 40));
  const MatchResult n = search(noise, t, k);
  EXPECT_FALSE(n.found()) << n.score;
  EXPECT_LT(n.score, 0.5);

  double worst = 0.0;
  for (int i = 0; i < 8; ++i) {
    const MatchResult m = search(background(rng, 10.0), t, k);
    EXPECT_FALSE(m.found()) << m.score;
    worst = std::max(worst, m.score);
  }
  RecordProperty("worst_tissue_score", std::to_string(worst));
}

// The true position beyond the window is not found, and the result never leaves the window;
// with a window that reaches it, it is.
TEST(TemplateMatch, KeepsToTheSearchWindow) {
  std::mt19937 rng(9);
  ToolPose predicted;
  ToolPose truth = predicted;
  truth.origin += cv::Point2d(52.0, -47.0);
  const cv::Mat image = scene(truth, rng, 5.0);
  for (const cv::Point2d& kp : {kJoint, kJawTip}) {
    const GradientTemplate t = templateOf(predicted, kp);
    const cv::Point2d p = predicted.apply(kp);
    const MatchResult m = search(image, t, p, 40);
    EXPECT_FALSE(m.found()) << m.score << " at " << m.anchor_px;
    EXPECT_LE(std::abs(m.anchor_px.x - p.x), 40.5);
    EXPECT_LE(std::abs(m.anchor_px.y - p.y), 40.5);
    EXPECT_GT(distance(m.anchor_px, truth.apply(kp)), 10.0);
    const MatchResult wide = search(image, t, p, 60);
    EXPECT_TRUE(wide.found()) << wide.score;
    EXPECT_LT(distance(wide.anchor_px, truth.apply(kp)), 0.5);
  }
}

// A keypoint on the shaft slides along it (two parallel edges look the same anywhere): the
// second peak, 10 px or more away, scores as high as the best. The joint's is lower.
TEST(TemplateMatch, ReportsAmbiguousMatches) {
  std::mt19937 rng(4);
  const ToolPose pose;
  const cv::Mat image = scene(pose, rng, 5.0);
  MatchOptions options;
  options.ambiguity_radius_px = 10;
  auto match = [&](cv::Point2d kp) {
    const GradientTemplate t = templateOf(pose, kp);
    const cv::Point2d p = pose.apply(kp);
    const ResponseMaps maps = computeResponseMaps(image, searchRegion(t, p, kRadius), {});
    return matchTemplate(maps, t, p, kRadius, options);
  };
  const MatchResult shaft = match(kShaft);
  EXPECT_TRUE(shaft.found());
  EXPECT_GT(shaft.second_score, 0.98 * shaft.score);
  const MatchResult joint = match(kJoint);
  EXPECT_TRUE(joint.found());
  // Less so, but not much: spread by T = 5 and mostly on edges along the tool, a template slid
  // along it by 10 px still scores about 0.9 (the tracker needs the geometric context).
  EXPECT_LT(joint.second_score, 0.95 * joint.score);
  EXPECT_LT(distance(joint.anchor_px, pose.apply(kJoint)), 0.5);
  RecordProperty("shaft_ratio", std::to_string(shaft.second_score / shaft.score));
  RecordProperty("joint_ratio", std::to_string(joint.second_score / joint.score));
}

TEST(TemplateMatch, BadInputs) {
  std::mt19937 rng(2);
  const ToolPose pose;
  const cv::Mat image = scene(pose, rng, 5.0);
  const GradientTemplate t = templateOf(pose, kJoint);
  const cv::Point2d k = pose.apply(kJoint);
  const ResponseMaps maps = computeResponseMaps(image, searchRegion(t, k, kRadius), {});
  EXPECT_EQ(matchTemplate(maps, GradientTemplate{}, k, kRadius, {}).status,
            MatchStatus::kEmptyTemplate);
  EXPECT_EQ(matchTemplate(ResponseMaps{}, t, k, kRadius, {}).status, MatchStatus::kOutsideMaps);
  EXPECT_EQ(matchTemplate(maps, t, k + cv::Point2d(500, 0), kRadius, {}).status,
            MatchStatus::kOutsideMaps);
  // A window partly outside the maps searches what overlaps.
  const MatchResult part = matchTemplate(maps, t, k + cv::Point2d(60, 0), kRadius, {});
  EXPECT_NE(part.status, MatchStatus::kOutsideMaps);
  EXPECT_GE(part.anchor_px.x, maps.roi.x);
  EXPECT_NE(testing::errorOf([&] {
              (void)matchTemplate(maps, t, {NAN, 0.0}, kRadius, {});
            }).find("finite"),
            std::string::npos);
  EXPECT_NE(testing::errorOf([&] { (void)matchTemplate(maps, t, k, -1, {}); }).find("radius"),
            std::string::npos);
  // At the image's corner the maps are clipped and the match still runs.
  const MatchResult corner = search(image, t, {2.0, 2.0});
  EXPECT_FALSE(corner.found());
}

TEST(TemplateMatch, OptionsNameTheBadField) {
  auto message = [](auto options) { return testing::errorOf([&] { options.validate(); }); };
  GradientOptions g;
  g.spread = 4;
  EXPECT_NE(message(g).find("GradientOptions.spread"), std::string::npos);
  g = {};
  g.blur_kernel = 0;
  EXPECT_NE(message(g).find("GradientOptions.blur_kernel"), std::string::npos);
  g = {};
  g.magnitude_threshold = NAN;
  EXPECT_NE(message(g).find("GradientOptions.magnitude_threshold"), std::string::npos);
  g = {};
  g.vote_threshold = 10;
  EXPECT_NE(message(g).find("GradientOptions.vote_threshold"), std::string::npos);
  TemplateOptions t;
  t.min_features = t.max_features + 1;
  EXPECT_NE(message(t).find("TemplateOptions.min_features"), std::string::npos);
  t = {};
  t.max_features = 0;
  EXPECT_NE(message(t).find("TemplateOptions.max_features"), std::string::npos);
  t = {};
  t.strong_threshold = -1.0f;
  EXPECT_NE(message(t).find("TemplateOptions.strong_threshold"), std::string::npos);
  MatchOptions m;
  m.threshold = 1.5;
  EXPECT_NE(message(m).find("MatchOptions.threshold"), std::string::npos);
  m = {};
  m.refined_candidates = 0;
  EXPECT_NE(message(m).find("MatchOptions.refined_candidates"), std::string::npos);
  m = {};
  m.coarse_step = -1;
  EXPECT_NE(message(m).find("MatchOptions.coarse_step"), std::string::npos);
  m = {};
  m.ambiguity_radius_px = 0;
  EXPECT_NE(message(m).find("MatchOptions.ambiguity_radius_px"), std::string::npos);
  EXPECT_EQ(message(GradientOptions{}), "");
  EXPECT_EQ(message(TemplateOptions{}), "");
  EXPECT_EQ(message(MatchOptions{}), "");
}

}  // namespace
}  // namespace sarpd::tracking
