// The geometric context on synthetic template matches of a tool-sized keypoint set seen through a
// hand-eye that is a few millimetres and degrees off: the true matches are kept, wrong ones
// rejected.

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/testing/errors.hpp>
#include <sarpd/tracking/geometric_context.hpp>

#include "tracking_test_util.hpp"

namespace sarpd::tracking {
namespace {

using test::calibrated;
using test::randomUnit;
using test::testCamera;
using test::toolKeypoints;

using geometry::Pose;
using geometry::Vec2;
using geometry::Vec3;
using geometry::Vec6;

/// One random scene: the tool somewhere near the base origin, the true hand-eye `error_mm` and
/// `error_deg` off the calibrated one. The predictions go through the calibration, the true
/// projections through the truth. Empty when a keypoint leaves the image.
struct Scene {
  std::vector<Vec2> predicted;
  std::vector<Vec2> truth;
};

std::optional<Scene> randomScene(std::mt19937& rng, double error_mm, double error_deg) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Pose T_base_tool =
      geometry::makePose(Eigen::AngleAxisd(3.14159 * u(rng), randomUnit(rng)).toRotationMatrix(),
                         Vec3(0.02 * u(rng), 0.02 * u(rng), 0.02 * u(rng)));
  Vec6 x;
  x << randomUnit(rng) * error_mm * 1e-3, randomUnit(rng) * error_deg * 3.14159265 / 180.0;
  const Pose T_true = geometry::se3Exp(x) * calibrated();
  Scene s;
  for (const Vec3& k : toolKeypoints()) {
    const Vec3 p_base = T_base_tool * k;
    const auto p = camera::projectFromFrame(testCamera(), calibrated(), p_base);
    const auto t = camera::projectFromFrame(testCamera(), T_true, p_base);
    if (!p || !t) return std::nullopt;
    for (const Vec2& uv : {*p, *t})
      if (uv.x() < 0 || uv.y() < 0 || uv.x() > 719 || uv.y() > 575) return std::nullopt;
    s.predicted.push_back(*p);
    s.truth.push_back(*t);
  }
  return s;
}

std::vector<ContextDetection> exact(const std::vector<Vec2>& predicted, const Vec2& shift) {
  std::vector<ContextDetection> d;
  for (const Vec2& p : predicted)
    d.push_back({p, p + shift, 1.0});
  return d;
}

/// A fixed configuration of 5 keypoints, a tool seen side-on.
std::vector<Vec2> fivePredicted() {
  return {Vec2(300, 250), Vec2(340, 262), Vec2(372, 270), Vec2(395, 262), Vec2(398, 285)};
}

struct TrialStats {
  int trials = 0;
  int correct = 0;  ///< the kept set is exactly the true matches
  int outliers = 0;
  int outliers_kept = 0;
  int inliers = 0;
  int inliers_rejected = 0;
  [[nodiscard]] double rate() const { return static_cast<double>(correct) / trials; }
};

/// Random scenes, the hand-eye error_mm / error_deg off, 0.5 px noise on the true matches, and 0
/// to 2 of the 6 matches replaced by a random position in the +-80 px search window, at least
/// 8 px from the truth.
TrialStats randomTrials(int trials, double error_mm, double error_deg,
                        const GeometricContextOptions& options) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.5);
  std::uniform_real_distribution<double> window(-80.0, 80.0);
  std::uniform_int_distribution<int> outlier_count(0, 2);
  TrialStats s;
  while (s.trials < trials) {
    const auto scene = randomScene(rng, error_mm, error_deg);
    if (!scene) continue;
    ++s.trials;
    const std::size_t n = scene->predicted.size();
    std::vector<ContextDetection> d;
    for (std::size_t i = 0; i < n; ++i)
      d.push_back({scene->predicted[i], scene->truth[i] + Vec2(noise(rng), noise(rng)),
                   0.8 + 0.1 * noise(rng)});
    std::vector<bool> wrong(n, false);
    const int k = outlier_count(rng);
    for (int m = 0; m < k; ++m) {
      const std::size_t i = std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
      if (wrong[i]) continue;
      wrong[i] = true;
      do {
        d[i].detected_px = scene->predicted[i] + Vec2(window(rng), window(rng));
      } while ((d[i].detected_px - scene->truth[i]).norm() < 8.0);
    }
    const GeometricContextResult r = checkGeometricContext(d, options);
    EXPECT_EQ(r.decisions.size(), n);
    bool ok = r.consensus;
    for (std::size_t i = 0; i < n; ++i) {
      if (wrong[i]) {
        ++s.outliers;
        if (r.decisions[i].kept()) ++s.outliers_kept;
      } else {
        ++s.inliers;
        if (!r.decisions[i].kept()) ++s.inliers_rejected;
      }
      ok = ok && r.decisions[i].kept() != wrong[i];
    }
    if (ok) ++s.correct;
  }
  std::printf(
      "geometric context, hand-eye %.0f mm / %.0f deg off: %d of %d trials exactly right "
      "(%.2f %%); outliers kept %d of %d, true matches rejected %d of %d\n",
      error_mm, error_deg, s.correct, s.trials, 100.0 * s.rate(), s.outliers_kept, s.outliers,
      s.inliers_rejected, s.inliers);
  return s;
}

// With the hand-eye 4 mm / 3 deg off (a calibration's error), the kept set is exactly the true
// matches in at least 99 % of 2000 random trials.
TEST(GeometricContext, KeepsTheTrueSetAndRejectsRandomOutliers) {
  const TrialStats s = randomTrials(2000, 4.0, 3.0, GeometricContextOptions{});
  EXPECT_GE(s.rate(), 0.99);
  EXPECT_LE(s.outliers_kept, s.outliers / 200);
  EXPECT_LE(s.inliers_rejected, s.inliers / 500);
}

// 6 mm / 3 deg off: the parallax between keypoints at different depths reaches the pixel
// tolerance; still at least 97 % right, and outliers are almost never kept.
TEST(GeometricContext, LargerHandEyeErrorsDegradeGracefully) {
  const TrialStats s = randomTrials(2000, 6.0, 3.0, GeometricContextOptions{});
  EXPECT_GE(s.rate(), 0.97);
  EXPECT_LE(s.outliers_kept, s.outliers / 200);
}

// A hand-eye error that is a pure shift of the image moves every match the same way: all kept,
// the fit is that translation.
TEST(GeometricContext, KeepsACommonShift) {
  const auto d = exact(fivePredicted(), Vec2(37.0, -22.0));
  const GeometricContextResult r = checkGeometricContext(d, {});
  EXPECT_TRUE(r.consensus);
  EXPECT_EQ(r.kept, 5U);
  for (const ContextDecision& c : r.decisions)
    EXPECT_TRUE(c.kept());
  EXPECT_NEAR(r.fit.scale, 1.0, 1e-12);
  EXPECT_NEAR(r.fit.rotation_rad, 0.0, 1e-12);
  EXPECT_NEAR((r.fit.translation - Vec2(37.0, -22.0)).norm(), 0.0, 1e-9);
  EXPECT_LT(r.rms_residual_px, 1e-9);
}

// A common similarity (depth change and a turn in the image) is kept too, and fitted.
TEST(GeometricContext, KeepsAndFitsACommonSimilarity) {
  const double s = 1.08;
  const double a = 0.25;  // more than max_angle_difference_rad: the translation alone fails
  std::vector<ContextDetection> d;
  for (const Vec2& p : fivePredicted()) {
    const Vec2 q(std::cos(a) * p.x() - std::sin(a) * p.y(),
                 std::sin(a) * p.x() + std::cos(a) * p.y());
    d.push_back({p, s * q + Vec2(-20.0, 45.0), 1.0});
  }
  const GeometricContextResult r = checkGeometricContext(d, {});
  EXPECT_EQ(r.kept, 5U);
  EXPECT_FALSE(r.fit.translation_only);
  EXPECT_NEAR(r.fit.scale, s, 1e-9);
  EXPECT_NEAR(r.fit.rotation_rad, a, 1e-9);
  EXPECT_NEAR((r.fit.translation - Vec2(-20.0, 45.0)).norm(), 0.0, 1e-6);
  // Beyond the plausible common rotation, the configuration is not accepted as a whole.
  GeometricContextOptions tight;
  tight.max_common_rotation_rad = 0.05;
  EXPECT_LT(checkGeometricContext(d, tight).kept, 5U);
}

// One match of five 18 px off where it belongs (a clutter match) is rejected, the other four kept.
TEST(GeometricContext, RejectsOneWrongDetectionAmongFive) {
  for (std::size_t wrong = 0; wrong < 5; ++wrong) {
    auto d = exact(fivePredicted(), Vec2(12.0, 30.0));
    d[wrong].detected_px += Vec2(15.0, -10.0);
    d[wrong].score = 2.0;  // even with the best score
    const GeometricContextResult r = checkGeometricContext(d, {});
    EXPECT_EQ(r.kept, 4U) << "wrong = " << wrong;
    for (std::size_t i = 0; i < 5; ++i) {
      EXPECT_EQ(r.decisions[i].kept(), i != wrong) << "wrong = " << wrong << " i = " << i;
    }
    EXPECT_EQ(r.decisions[wrong].verdict, ContextVerdict::kInconsistent);
    EXPECT_GE(r.decisions[wrong].disagreements, 2U);
    for (std::size_t i = 0; i < 5; ++i) {
      if (i == wrong) continue;
      EXPECT_EQ(r.decisions[i].disagreements, 0U);
    }
    EXPECT_NEAR(r.decisions[wrong].residual_px, std::hypot(15.0, 10.0), 1e-6);
    EXPECT_LT(r.rms_residual_px, 1e-9);
  }
}

// Two detections: a common shift is a consensus; a pair turned by 90 degrees is not.
TEST(GeometricContext, TwoDetections) {
  const std::vector<Vec2> p{Vec2(300, 250), Vec2(330, 260)};
  const GeometricContextResult shifted = checkGeometricContext(exact(p, Vec2(5.0, 9.0)), {});
  EXPECT_TRUE(shifted.consensus);
  EXPECT_EQ(shifted.kept, 2U);
  std::vector<ContextDetection> turned = exact(p, Vec2(5.0, 9.0));
  turned[1].detected_px = turned[0].detected_px + Vec2(-10.0, 30.0);
  const GeometricContextResult r = checkGeometricContext(turned, {});
  EXPECT_FALSE(r.consensus);
  EXPECT_EQ(r.kept, 0U);
  EXPECT_EQ(r.decisions[0].verdict, ContextVerdict::kNoConsensus);
  EXPECT_EQ(r.decisions[1].verdict, ContextVerdict::kNoConsensus);
  // A short pair (4 px) moved 4 px relative (45 degrees): within the pixel tolerance, whatever its
  // angle.
  const std::vector<Vec2> close{Vec2(300, 250), Vec2(304, 250)};
  std::vector<ContextDetection> c = exact(close, Vec2(0, 0));
  c[1].detected_px += Vec2(0.0, 4.0);
  const GeometricContextResult short_pair = checkGeometricContext(c, {});
  EXPECT_EQ(short_pair.kept, 2U);
  EXPECT_TRUE(short_pair.fit.translation_only);  // 2 px of spread fix no rotation
}

// One detection cannot be checked: kept only when min_support allows a set of one.
TEST(GeometricContext, OneDetection) {
  const auto d = exact({Vec2(100, 100)}, Vec2(3, 4));
  const GeometricContextResult r = checkGeometricContext(d, {});
  EXPECT_FALSE(r.consensus);
  EXPECT_EQ(r.decisions[0].verdict, ContextVerdict::kNoConsensus);
  GeometricContextOptions one;
  one.min_support = 1;
  const GeometricContextResult k = checkGeometricContext(d, one);
  EXPECT_TRUE(k.decisions[0].kept());
  EXPECT_NEAR((k.fit.translation - Vec2(3, 4)).norm(), 0.0, 1e-12);
  EXPECT_EQ(checkGeometricContext({}, {}).decisions.size(), 0U);
}

// A non-finite detection is marked invalid and does not disturb the others.
TEST(GeometricContext, InvalidDetectionsAreMarked) {
  auto d = exact(fivePredicted(), Vec2(4.0, 4.0));
  d[2].detected_px.x() = std::numeric_limits<double>::quiet_NaN();
  d[3].score = std::numeric_limits<double>::infinity();
  const GeometricContextResult r = checkGeometricContext(d, {});
  EXPECT_EQ(r.kept, 3U);
  EXPECT_EQ(r.decisions[2].verdict, ContextVerdict::kInvalid);
  EXPECT_EQ(r.decisions[3].verdict, ContextVerdict::kInvalid);
  EXPECT_EQ(contextVerdictName(ContextVerdict::kInvalid), "invalid");
}

TEST(GeometricContextOptions, ValidateNamesTheField) {
  GeometricContextOptions o;
  o.max_angle_difference_rad = 0.0;
  EXPECT_NE(testing::errorOf([&] { o.validate(); }).find("max_angle_difference_rad"),
            std::string::npos);
  o = GeometricContextOptions{};
  o.pixel_tolerance_px = std::nan("");
  EXPECT_NE(testing::errorOf([&] { o.validate(); }).find("pixel_tolerance_px"), std::string::npos);
  o = GeometricContextOptions{};
  o.min_support = 0;
  EXPECT_NE(testing::errorOf([&] { (void)checkGeometricContext({}, o); }).find("min_support"),
            std::string::npos);
  EXPECT_EQ(testing::errorOf([] { GeometricContextOptions{}.validate(); }), "");
}

}  // namespace
}  // namespace sarpd::tracking
