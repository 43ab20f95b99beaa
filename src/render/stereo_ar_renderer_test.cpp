#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/kinematics/tool_placement.hpp>
#include <sarpd/render/gl_check.hpp>
#include <sarpd/render/gl_context.hpp>
#include <sarpd/render/hud.hpp>
#include <sarpd/render/mesh_loader.hpp>
#include <sarpd/render/stereo_ar_renderer.hpp>
#include <sarpd/render/tool_mesh.hpp>

namespace sarpd::render {
namespace {

using geometry::Pose;
using geometry::Vec3;
namespace fs = std::filesystem;

const fs::path kData = sarpd::shippedDataDir();
const fs::path kGolden = sarpd::shippedDataDir() / "render" / "golden";

camera::StereoRig davinciRig() {
  return camera::readOpenCvStereoCalibration(kData / "davinci-tooltrack" / "out_camera_data.xml",
                                             1e-3);
}

kinematics::PsmFk identityFk() {
  kinematics::PsmFk fk;
  for (auto& T : fk.T_base_link)
    T = Pose::Identity();
  return fk;
}

cv::Mat noise(const camera::CameraModel& c, int seed) {
  cv::Mat image(c.height, c.width, CV_8UC3);
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  return image;
}

StereoArRendererOptions withMethod(DistortionMethod method) {
  StereoArRendererOptions options;
  options.distortion = method;
  return options;
}

/// Two LND tools in view of both eyes (8 cm from the camera).
std::vector<ToolFrameInput> twoToolInputs(float alpha, bool outline) {
  const kinematics::Psm psm(kinematics::builtinArm("PSM-Classic"),
                            kinematics::builtinTool("LND400006"));
  std::vector<ToolFrameInput> tools(2);
  tools[0].fk = psm.fk(std::vector<double>{0.1, -0.1, 0.12, 0.3, 0.4, -0.3}, 0.6);
  tools[0].T_cam_base = kinematics::cameraFromBasePlacingWrist(
      tools[0].fk, Vec3(0.010, 0.004, 0.08), Vec3(0.5, -0.45, 0.75));
  tools[0].colour_rgb = {0.9F, 0.9F, 0.9F};
  tools[1].fk = psm.fk(std::vector<double>{-0.1, 0.1, 0.12, -0.5, -0.3, 0.4}, 0.3);
  tools[1].T_cam_base = kinematics::cameraFromBasePlacingWrist(
      tools[1].fk, Vec3(-0.012, 0.006, 0.085), Vec3(-0.5, -0.4, 0.75));
  tools[1].colour_rgb = {0.5F, 0.8F, 1.0F};
  for (auto& t : tools) {
    t.alpha = alpha;
    t.outline = outline;
  }
  return tools;
}

std::vector<ToolPartMesh> lndParts() {
  return buildToolMeshes(kinematics::builtinTool("LND400006").geometry);
}

/// Every test of the compositor runs for both distortion methods.
class RendererTest : public ::testing::TestWithParam<DistortionMethod> {
 protected:
  RendererTest()
      : context_({.width = 16, .height = 16}),
        rig_(davinciRig()),
        renderer_(rig_, withMethod(GetParam())) {}

  std::vector<ToolFrameInput> addTwoTools(float alpha, bool outline) {
    renderer_.addTool(lndParts());
    renderer_.addTool(lndParts());
    return twoToolInputs(alpha, outline);
  }

  GlContext context_;
  camera::StereoRig rig_;
  StereoArRenderer renderer_;
};

// Small camera-facing squares at random points; after the pinhole pass and the distortion, each
// one's centroid must sit where cv::projectPoints puts its centre, in both eyes.
void checkMarkers(StereoArRenderer& renderer_, const camera::StereoRig& rig_) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double half = 0.0004;  // 0.8 mm squares: about 8 px at 8 cm
  std::vector<Vec3> centres;
  Mesh markers;
  // A jittered grid, so that markers never touch.
  for (int gy = 0; gy < 4; ++gy) {
    for (int gx = 0; gx < 5; ++gx) {
      const double z = 0.07 + 0.04 * u01(rng);
      const double x = (-0.7 + 0.35 * gx + 0.1 * (u01(rng) - 0.5)) * z * 0.35;
      const double y = (-0.5 + 0.33 * gy + 0.1 * (u01(rng) - 0.5)) * z * 0.3;
      const Vec3 c(x, y, z);
      centres.push_back(c);
      // Square perpendicular to the ray through its centre.
      const Vec3 n = c.normalized();
      const Vec3 a = n.unitOrthogonal() * half;
      const Vec3 b = n.cross(a);
      const auto base = static_cast<std::uint32_t>(markers.positions.size());
      for (const Vec3& p : std::vector<Vec3>{c - a - b, c + a - b, c + a + b, c - a + b}) {
        markers.positions.push_back(p.cast<float>());
        markers.normals.push_back((-n).cast<float>());
      }
      for (const std::uint32_t i : {0U, 1U, 2U, 0U, 2U, 3U})
        markers.indices.push_back(base + i);
    }
  }
  const std::vector<ToolPartMesh> parts{
      {"markers", kinematics::PsmLink::kTip, markers, std::nullopt}};
  renderer_.addTool(parts);
  ToolFrameInput input;
  input.fk = identityFk();
  input.alpha = 1.0F;
  input.colour_rgb = {1.0F, 1.0F, 1.0F};
  const cv::Mat black(rig_.left.height, rig_.left.width, CV_8UC3, cv::Scalar::all(0));
  renderer_.setImages(black, black);
  const FrameReport report = renderer_.render(std::vector<ToolFrameInput>{input});
  ASSERT_EQ(report.tools[0], ToolStatus::kDrawn);

  std::vector<cv::Point3d> object;
  for (const Vec3& c : centres)
    object.emplace_back(c.x(), c.y(), c.z());
  for (const Eye eye : {Eye::kLeft, Eye::kRight}) {
    const camera::CameraModel& cam = eye == Eye::kLeft ? rig_.left : rig_.right;
    const Pose T = eye == Eye::kLeft ? Pose::Identity() : rig_.T_right_left;
    cv::Mat R;
    cv::Mat K;
    cv::eigen2cv(Eigen::Matrix3d(T.linear()), R);
    cv::eigen2cv(cam.K.matrix(), K);
    cv::Mat rvec;
    cv::Rodrigues(R, rvec);
    const cv::Mat tvec =
        (cv::Mat_<double>(3, 1) << T.translation().x(), T.translation().y(), T.translation().z());
    const cv::Mat D(1, 5, CV_64F, const_cast<double*>(cam.D.k.data()));
    std::vector<cv::Point2d> expected;
    cv::projectPoints(object, rvec, tvec, K, D, expected);
    cv::Mat gray;
    cv::cvtColor(renderer_.readEye(eye), gray, cv::COLOR_BGR2GRAY);
    int checked = 0;
    for (std::size_t i = 0; i < expected.size(); ++i) {
      const cv::Point2d e = expected[i];
      const int r = 14;
      if (e.x < r || e.y < r || e.x >= gray.cols - r || e.y >= gray.rows - r) continue;
      double sum = 0.0;
      double sx = 0.0;
      double sy = 0.0;
      for (int y = static_cast<int>(e.y) - r; y <= static_cast<int>(e.y) + r; ++y) {
        for (int x = static_cast<int>(e.x) - r; x <= static_cast<int>(e.x) + r; ++x) {
          const double v = gray.at<std::uint8_t>(y, x);
          sum += v;
          sx += v * x;
          sy += v * y;
        }
      }
      ASSERT_GT(sum, 255.0 * 20) << "marker " << i << " not rendered near " << e;
      EXPECT_NEAR(sx / sum, e.x, 0.5) << "eye " << static_cast<int>(eye) << " marker " << i;
      EXPECT_NEAR(sy / sum, e.y, 0.5) << "eye " << static_cast<int>(eye) << " marker " << i;
      ++checked;
    }
    EXPECT_GE(checked, 15);
  }
  EXPECT_NO_THROW(checkGl("markers"));
}

TEST_P(RendererTest, MarkersLandWhereOpenCvProjectsThem) {
  checkMarkers(renderer_, rig_);
}

TEST_P(RendererTest, AlphaZeroLeavesTheImageBitExact) {
  auto tools = addTwoTools(0.0F, false);
  const cv::Mat left = noise(rig_.left, 1);
  const cv::Mat right = noise(rig_.right, 2);
  renderer_.setImages(left, right);
  const FrameReport report = renderer_.render(tools);
  ASSERT_EQ(report.tools[0], ToolStatus::kDrawn);
  ASSERT_EQ(report.tools[1], ToolStatus::kDrawn);
  EXPECT_GT(report.composited_pixels, 10000);
  EXPECT_EQ(cv::norm(renderer_.readEye(Eye::kLeft), left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(renderer_.readEye(Eye::kRight), right, cv::NORM_INF), 0.0);
  // The same scene with some opacity does change the image (the tools are in view).
  for (auto& t : tools)
    t.alpha = 0.5F;
  renderer_.render(tools);
  EXPECT_GT(cv::countNonZero(cv::Mat(renderer_.readEye(Eye::kLeft) != left).reshape(1)), 5000);
}

TEST_P(RendererTest, AlphaOneShowsOnlyTheToolWhereItCovers) {
  const auto tools = addTwoTools(1.0F, false);
  const cv::Mat a_left = noise(rig_.left, 3);
  const cv::Mat a_right = noise(rig_.right, 4);
  const cv::Mat b_left = noise(rig_.left, 5);
  const cv::Mat b_right = noise(rig_.right, 6);
  for (const Eye eye : {Eye::kLeft, Eye::kRight}) {
    const cv::Mat& a = eye == Eye::kLeft ? a_left : a_right;
    const cv::Mat& b = eye == Eye::kLeft ? b_left : b_right;
    renderer_.setImages(a_left, a_right);
    renderer_.render(tools);
    const cv::Mat out_a = renderer_.readEye(eye);
    renderer_.setImages(b_left, b_right);
    renderer_.render(tools);
    const cv::Mat out_b = renderer_.readEye(eye);
    // Changed somewhere in either render: the tools' footprint (edges included).
    cv::Mat changed_a;
    cv::Mat changed_b;
    cv::cvtColor(cv::Mat(out_a != a), changed_a, cv::COLOR_BGR2GRAY);
    cv::cvtColor(cv::Mat(out_b != b), changed_b, cv::COLOR_BGR2GRAY);
    const cv::Mat footprint = (changed_a > 0) | (changed_b > 0);
    cv::Mat interior;
    cv::erode(footprint, interior, cv::Mat::ones(5, 5, CV_8U));
    ASSERT_GT(cv::countNonZero(interior), 5000);
    // Inside: the tool only, whatever the image behind it.
    cv::Mat differ;
    cv::cvtColor(cv::Mat(out_a != out_b), differ, cv::COLOR_BGR2GRAY);
    // (Thin gaps inside the footprint, e.g. between the jaws, show the image partly: allow a
    // few pixels in a thousand.)
    EXPECT_LE(cv::countNonZero(differ & interior), cv::countNonZero(interior) / 1000);
    // Outside the footprint: the image itself.
    cv::Mat outside;
    cv::dilate(footprint, outside, cv::Mat::ones(3, 3, CV_8U));
    outside = outside == 0;
    cv::Mat diff_outside;
    cv::cvtColor(cv::Mat(out_a != a), diff_outside, cv::COLOR_BGR2GRAY);
    EXPECT_EQ(cv::countNonZero(diff_outside & outside), 0);
  }
}

TEST_P(RendererTest, OutlineIsDottedRed) {
  auto tools = addTwoTools(0.0F, true);
  const cv::Mat gray(rig_.left.height, rig_.left.width, CV_8UC3, cv::Scalar::all(128));
  renderer_.setImages(gray, gray);
  renderer_.render(tools);
  const cv::Mat out = renderer_.readEye(Eye::kLeft);
  cv::Mat red;
  cv::inRange(out, cv::Scalar(0, 0, 255), cv::Scalar(0, 0, 255), red);
  cv::Mat changed;
  cv::cvtColor(cv::Mat(out != gray), changed, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(red), 200);
  // alpha = 0: only the outline changes anything.
  EXPECT_EQ(cv::countNonZero(changed), cv::countNonZero(red));
  tools[0].outline = false;
  tools[1].outline = false;
  renderer_.render(tools);
  EXPECT_EQ(cv::norm(renderer_.readEye(Eye::kLeft), gray, cv::NORM_INF), 0.0);
}

TEST_P(RendererTest, LayoutsCombineTheEyes) {
  const auto tools = addTwoTools(0.7F, true);
  renderer_.setImages(noise(rig_.left, 7), noise(rig_.right, 8));
  renderer_.render(tools);
  const cv::Mat left = renderer_.readEye(Eye::kLeft);
  const cv::Mat right = renderer_.readEye(Eye::kRight);
  cv::Mat expected;
  cv::hconcat(left, right, expected);
  EXPECT_EQ(cv::norm(renderer_.readLayout(OutputLayout::kSideBySide), expected, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(renderer_.readLayout(OutputLayout::kRightOnly), right, cv::NORM_INF), 0.0);
  std::vector<cv::Mat> l;
  std::vector<cv::Mat> r;
  cv::split(left, l);
  cv::split(right, r);
  cv::Mat anaglyph;
  cv::merge(std::vector<cv::Mat>{r[0], r[1], l[2]}, anaglyph);  // BGR: red from the left eye
  EXPECT_EQ(cv::norm(renderer_.readLayout(OutputLayout::kAnaglyph), anaglyph, cv::NORM_INF), 0.0);
}

TEST_P(RendererTest, HudIsBlendedIntoTheCorner) {
  const cv::Mat black(rig_.left.height, rig_.left.width, CV_8UC3, cv::Scalar::all(0));
  renderer_.setImages(black, black);
  const cv::Mat hud = renderHud({{"delay 250 ms"}, {"fps 60.0"}});
  renderer_.setHud(hud);
  renderer_.render({});
  const cv::Mat out = renderer_.readEye(Eye::kLeft);
  // Premultiplied over black: the HUD's own colour, at (8, 8).
  cv::Mat hud_bgr;
  cv::cvtColor(hud, hud_bgr, cv::COLOR_BGRA2BGR);
  const cv::Mat corner = out(cv::Rect(8, 8, hud.cols, hud.rows));
  EXPECT_EQ(cv::norm(corner, hud_bgr, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::countNonZero(out(cv::Rect(0, 200, 720, 376)).reshape(1)), 0);
  renderer_.setHud(cv::Mat());
  renderer_.render({});
  EXPECT_EQ(cv::countNonZero(renderer_.readEye(Eye::kLeft).reshape(1)), 0);
}

TEST_P(RendererTest, GoldenImages) {
  const auto tools = addTwoTools(0.6F, true);
  // A smooth test pattern, so the golden PNGs stay small.
  cv::Mat pattern(rig_.left.height, rig_.left.width, CV_8UC3);
  for (int y = 0; y < pattern.rows; ++y) {
    for (int x = 0; x < pattern.cols; ++x) {
      pattern.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<std::uint8_t>(x / 3), static_cast<std::uint8_t>(y / 3),
                    static_cast<std::uint8_t>(((x / 40 + y / 40) % 2) * 60 + 40));
    }
  }
  renderer_.setImages(pattern, pattern);
  renderer_.render(tools);
  const bool regenerate = std::getenv("SARPD_REGENERATE_GOLDEN") != nullptr;
  for (const Eye eye : {Eye::kLeft, Eye::kRight}) {
    const fs::path file =
        kGolden / fmt::format("two_tools_{}_{}.png", eye == Eye::kLeft ? "left" : "right",
                              distortionMethodName(GetParam()));
    const cv::Mat out = renderer_.readEye(eye);
    if (regenerate) {
      fs::create_directories(kGolden);
      ASSERT_TRUE(cv::imwrite(file.string(), out));
      continue;
    }
    const cv::Mat golden = cv::imread(file.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(golden.empty()) << file
                                 << " missing: run with SARPD_REGENERATE_GOLDEN=1 to write it";
    ASSERT_EQ(golden.size(), out.size());
    cv::Mat diff;
    cv::absdiff(golden, out, diff);
    // Drivers may differ in the last bit of filtering: allow small differences, few large ones.
    EXPECT_LT(cv::mean(diff)[0] + cv::mean(diff)[1] + cv::mean(diff)[2], 1.0) << file;
    cv::Mat large;
    cv::cvtColor(diff, large, cv::COLOR_BGR2GRAY);
    EXPECT_LT(cv::countNonZero(large > 24), out.total() / 500) << file;
  }
  if (regenerate) GTEST_SKIP() << "golden images written to " << kGolden;
}

TEST_P(RendererTest, BadImagesAreClearErrors) {
  const cv::Mat good = noise(rig_.left, 1);
  const cv::Mat small(100, 100, CV_8UC3, cv::Scalar::all(0));
  try {
    renderer_.setImages(good, small);
    FAIL() << "accepted a 100x100 right image";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("right image is 100x100"), std::string::npos) << e.what();
  }
  EXPECT_THROW(renderer_.setImages(cv::Mat(), good), Error);
  EXPECT_THROW(renderer_.setImages(good, cv::Mat(good.size(), CV_16UC1)), Error);
  EXPECT_NO_THROW(checkGl("after bad images"));
}

// A grey camera's pair is drawn as it is: with no tool in sight, each eye is the grey image.
TEST_P(RendererTest, AGreyPairIsDrawnGrey) {
  cv::Mat left = noise(rig_.left, 1), right = noise(rig_.right, 2);
  cv::cvtColor(left, left, cv::COLOR_BGR2GRAY);
  cv::cvtColor(right, right, cv::COLOR_BGR2GRAY);
  renderer_.setImages(left, right);
  (void)renderer_.render({});
  cv::Mat as_bgr;
  cv::cvtColor(left, as_bgr, cv::COLOR_GRAY2BGR);
  EXPECT_EQ(cv::norm(renderer_.readEye(Eye::kLeft), as_bgr, cv::NORM_INF), 0.0);
  cv::cvtColor(right, as_bgr, cv::COLOR_GRAY2BGR);
  EXPECT_EQ(cv::norm(renderer_.readEye(Eye::kRight), as_bgr, cv::NORM_INF), 0.0);
}

TEST_P(RendererTest, RenderBeforeImagesIsAnError) {
  EXPECT_THROW(renderer_.render({}), Error);
}

TEST_P(RendererTest, NanPoseSkipsThatToolOnly) {
  auto tools = addTwoTools(1.0F, true);
  tools[0].fk.T_base_link[static_cast<std::size_t>(kinematics::PsmLink::kJaw1)].translation().x() =
      std::numeric_limits<double>::quiet_NaN();
  tools.push_back(tools[1]);  // a third input with no tool behind it
  renderer_.setImages(noise(rig_.left, 1), noise(rig_.right, 2));
  const FrameReport report = renderer_.render(tools);
  EXPECT_EQ(report.tools[0], ToolStatus::kInvalidPose);
  EXPECT_EQ(report.tools[1], ToolStatus::kDrawn);
  EXPECT_EQ(report.tools[2], ToolStatus::kUnknownTool);
  tools[1].visible = false;
  tools[0].T_cam_base.translation().z() = std::numeric_limits<double>::infinity();
  const FrameReport hidden = renderer_.render(tools);
  EXPECT_EQ(hidden.tools[0], ToolStatus::kInvalidPose);
  EXPECT_EQ(hidden.tools[1], ToolStatus::kHidden);
  EXPECT_NO_THROW(checkGl("after NaN poses"));
}

TEST_P(RendererTest, ToolBehindTheCameraIsOutOfView) {
  auto tools = addTwoTools(1.0F, false);
  tools[0].T_cam_base = kinematics::cameraFromBasePlacingWrist(tools[0].fk, Vec3(0.0, 0.0, -0.5),
                                                               Vec3(0.0, 0.0, -1.0));
  const cv::Mat left = noise(rig_.left, 1);
  renderer_.setImages(left, noise(rig_.right, 2));
  tools.resize(1);
  const FrameReport report = renderer_.render(tools);
  EXPECT_EQ(report.tools[0], ToolStatus::kOutOfView);
  EXPECT_EQ(report.composited_pixels, 0);
  EXPECT_EQ(cv::norm(renderer_.readEye(Eye::kLeft), left, cv::NORM_INF), 0.0);
}

TEST_P(RendererTest, BadMeshesFailAtLoadTime) {
  Mesh broken;
  broken.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  broken.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  broken.indices = {0, 1, 7};  // out of range
  const std::vector<ToolPartMesh> parts{
      {"broken_jaw", kinematics::PsmLink::kJaw1, broken, std::nullopt}};
  try {
    renderer_.addTool(parts);
    FAIL() << "accepted a bad mesh";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken_jaw"), std::string::npos) << e.what();
  }
  const std::vector<ToolPartMesh> empty{
      {"nothing", kinematics::PsmLink::kJaw1, Mesh{}, std::nullopt}};
  EXPECT_THROW(renderer_.addTool(empty), Error);
  EXPECT_THROW((void)loadMesh(kData / "meshes" / "corrupt_garbage.stl"), Error);
  EXPECT_EQ(renderer_.toolCount(), 0U);
  EXPECT_NO_THROW(checkGl("after bad meshes"));
}

/// The sum of an image's levels over a rectangle.
double levelSum(const cv::Mat& image, const cv::Rect& r = cv::Rect()) {
  const cv::Scalar s = cv::sum(r.empty() ? image : image(r));
  return s[0] + s[1] + s[2];
}

// Issue 31's occluded overlay: a tool behind what the left camera sees keeps a quarter of its
// opacity; behind nothing (or with the depth removed) it is drawn as before, bit for bit.
TEST_P(RendererTest, AToolBehindTheOccluderDepthIsFaded) {
  const auto tools = addTwoTools(1.0F, false);
  const cv::Mat black_left = cv::Mat::zeros(rig_.left.height, rig_.left.width, CV_8UC3);
  const cv::Mat black_right = cv::Mat::zeros(rig_.right.height, rig_.right.width, CV_8UC3);
  renderer_.setImages(black_left, black_right);
  renderer_.render(tools);
  const cv::Mat plain_left = renderer_.readEye(Eye::kLeft);
  const cv::Mat plain_right = renderer_.readEye(Eye::kRight);
  ASSERT_GT(levelSum(plain_left), 1e6);

  // The map at half the image's size, as the console's depth is.
  const cv::Size half(rig_.left.width / 2, rig_.left.height / 2);
  OccluderDepth depth{.z_left_m = cv::Mat(half, CV_32FC1, cv::Scalar(0.9)),
                      .margin_m = 0.003,
                      .occluded_alpha = 0.25};
  renderer_.setOccluderDepth(depth);  // everything 0.9 m away: behind the tools
  renderer_.render(tools);
  EXPECT_EQ(cv::norm(renderer_.readEye(Eye::kLeft), plain_left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(renderer_.readEye(Eye::kRight), plain_right, cv::NORM_INF), 0.0);

  depth.z_left_m.setTo(0.02);  // tissue 2 cm from the lens: in front of both tools
  renderer_.setOccluderDepth(depth);
  renderer_.render(tools);
  for (const Eye eye : {Eye::kLeft, Eye::kRight}) {
    const double ratio =
        levelSum(renderer_.readEye(eye)) / levelSum(eye == Eye::kLeft ? plain_left : plain_right);
    EXPECT_NEAR(ratio, 0.25, 0.03) << "eye " << static_cast<int>(eye);
  }

  // In front over the left half of the left image only: tool 1 (left of the centre) fades,
  // tool 0 (right of it) does not.
  depth.z_left_m.setTo(0.0);  // 0: unknown, never in front
  depth.z_left_m(cv::Rect(0, 0, half.width / 2, half.height)).setTo(0.02);
  renderer_.setOccluderDepth(depth);
  renderer_.render(tools);
  const cv::Mat split = renderer_.readEye(Eye::kLeft);
  const cv::Rect left_half(0, 0, rig_.left.width / 2, rig_.left.height);
  const cv::Rect right_half(rig_.left.width / 2, 0, rig_.left.width / 2, rig_.left.height);
  ASSERT_GT(levelSum(plain_left, left_half), 1e5);
  ASSERT_GT(levelSum(plain_left, right_half), 1e5);
  EXPECT_NEAR(levelSum(split, left_half) / levelSum(plain_left, left_half), 0.25, 0.05);
  EXPECT_NEAR(levelSum(split, right_half) / levelSum(plain_left, right_half), 1.0, 0.02);

  // A NaN is unknown too; an empty map draws on top again.
  depth.z_left_m.setTo(std::numeric_limits<float>::quiet_NaN());
  renderer_.setOccluderDepth(depth);
  renderer_.render(tools);
  EXPECT_EQ(cv::norm(renderer_.readEye(Eye::kLeft), plain_left, cv::NORM_INF), 0.0);
  renderer_.setOccluderDepth({});
  renderer_.render(tools);
  EXPECT_EQ(cv::norm(renderer_.readEye(Eye::kLeft), plain_left, cv::NORM_INF), 0.0);
}

TEST_P(RendererTest, ABadOccluderDepthIsRefused) {
  const cv::Size half(rig_.left.width / 2, rig_.left.height / 2);
  EXPECT_THROW(renderer_.setOccluderDepth({.z_left_m = cv::Mat(half, CV_8UC1, cv::Scalar(0))}),
               Error);
  EXPECT_THROW(renderer_.setOccluderDepth({.z_left_m = cv::Mat(100, 300, CV_32FC1, cv::Scalar(0))}),
               Error);
  try {
    renderer_.setOccluderDepth(
        {.z_left_m = cv::Mat(half, CV_32FC1, cv::Scalar(0)), .margin_m = -1.0});
    FAIL() << "accepted a negative margin";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("OccluderDepth.margin_m"), std::string::npos) << e.what();
  }
  EXPECT_THROW(renderer_.setOccluderDepth(
                   {.z_left_m = cv::Mat(half, CV_32FC1, cv::Scalar(0)), .occluded_alpha = 1.5}),
               Error);
}

INSTANTIATE_TEST_SUITE_P(Methods, RendererTest,
                         ::testing::Values(DistortionMethod::kVertexWarp,
                                           DistortionMethod::kMapComposite),
                         [](const ::testing::TestParamInfo<DistortionMethod>& param) {
                           return param.param == DistortionMethod::kVertexWarp ? "VertexWarp"
                                                                               : "MapComposite";
                         });

/// The tools' footprint (alpha 1, white over black) in both eyes.
std::array<cv::Mat, 2> footprints(DistortionMethod method, const camera::StereoRig& rig,
                                  std::vector<ToolFrameInput> tools) {
  StereoArRenderer renderer(rig, withMethod(method));
  for (std::size_t i = 0; i < tools.size(); ++i)
    renderer.addTool(lndParts());
  for (auto& t : tools)
    t.colour_rgb = {1.0F, 1.0F, 1.0F};
  const cv::Mat black(rig.left.height, rig.left.width, CV_8UC3, cv::Scalar::all(0));
  renderer.setImages(black, black);
  renderer.render(tools);
  std::array<cv::Mat, 2> out;
  for (const Eye eye : {Eye::kLeft, Eye::kRight}) {
    cv::Mat gray;
    cv::cvtColor(renderer.readEye(eye), gray, cv::COLOR_BGR2GRAY);
    out[static_cast<std::size_t>(eye)] = gray > 0;
  }
  return out;
}

/// warp_px: how far the warp's edge may lie outside the map composite's (its straight segments
/// against the exact curve).
void expectSameFootprints(const camera::StereoRig& rig, const std::vector<ToolFrameInput>& tools,
                          int warp_px = 1) {
  const auto warp = footprints(DistortionMethod::kVertexWarp, rig, tools);
  const auto map = footprints(DistortionMethod::kMapComposite, rig, tools);
  for (std::size_t eye = 0; eye < 2; ++eye) {
    SCOPED_TRACE(eye);
    ASSERT_GT(cv::countNonZero(map[eye]), 5000);
    cv::Mat map_grown;
    cv::Mat warp_grown;
    cv::dilate(map[eye], map_grown, cv::Mat::ones(2 * warp_px + 1, 2 * warp_px + 1, CV_8U));
    cv::dilate(warp[eye], warp_grown, cv::Mat::ones(5, 5, CV_8U));
    // The warp lands nowhere more than warp_px outside the map composite's footprint; the map
    // composite's own footprint has a one-pixel fringe of its bilinear filter, so it may reach
    // two pixels beyond the warp's.
    EXPECT_EQ(cv::countNonZero(warp[eye] & ~map_grown), 0);
    EXPECT_EQ(cv::countNonZero(map[eye] & ~warp_grown), 0);
    // ...and the pixels that differ at all are a thin seam, not a shifted shape.
    const int differ = cv::countNonZero(warp[eye] ^ map[eye]);
    EXPECT_LT(differ, cv::countNonZero(map[eye]) / 50) << differ;
  }
}

// The vertex warp distorts vertices and draws straight edges between them; the map composite
// distorts every pixel. With the built-in tools' tessellation their footprints must agree along
// the edge to within the map composite's filter fringe, in both eyes of the strongly distorted
// da Vinci rig.
TEST(StereoArRendererMethods, VertexWarpMatchesTheMapCompositeWithinAPixel) {
  GlContext context({.width = 16, .height = 16});
  const camera::StereoRig rig = davinciRig();
  expectSameFootprints(rig, twoToolInputs(1.0F, false));
}

// A shaft that runs back past the camera crosses the near plane, which GL cannot clip for the
// warp (its clip coordinates are not linear in the point): the warp cuts it short instead.
// Without the cut it drew a band across the whole image.
TEST(StereoArRendererMethods, VertexWarpCutsAShaftThatPassesBehindTheCamera) {
  GlContext context({.width = 16, .height = 16});
  const camera::StereoRig rig = davinciRig();
  auto tools = twoToolInputs(1.0F, false);
  tools.resize(1);
  tools[0].T_cam_base = kinematics::cameraFromBasePlacingWrist(
      tools[0].fk, Vec3(0.004, 0.002, 0.05), Vec3(0.25, 0.15, -0.95));
  // Next to the lens the shaft's rings span hundreds of pixels: its edge may stray 2 px.
  expectSameFootprints(rig, tools, 2);
}

TEST(StereoArRendererMono, OneEye) {
  GlContext context({.width = 16, .height = 16});
  const camera::StereoRig rig = davinciRig();
  StereoArRenderer renderer(rig.left);
  EXPECT_EQ(renderer.eyeCount(), 1);
  const cv::Mat left = noise(rig.left, 9);
  renderer.setImages(left);
  renderer.render({});
  EXPECT_EQ(cv::norm(renderer.readEye(Eye::kLeft), left, cv::NORM_INF), 0.0);
  EXPECT_THROW((void)renderer.readEye(Eye::kRight), Error);
  // The paper's point: one camera and one display are enough. Tools are drawn in that eye.
  renderer.addTool(lndParts());
  auto tools = twoToolInputs(0.8F, true);
  tools.resize(1);
  const FrameReport report = renderer.render(tools);
  EXPECT_EQ(report.tools[0], ToolStatus::kDrawn);
  EXPECT_GT(cv::countNonZero(cv::Mat(renderer.readEye(Eye::kLeft) != left).reshape(1)), 5000);
}

TEST(StereoArRendererOptions, ValidateNamesTheField) {
  StereoArRendererOptions options;
  options.far_m = options.near_m;
  try {
    options.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("far_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace sarpd::render
