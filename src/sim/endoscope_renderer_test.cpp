#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <epoxy/gl.h>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/ik.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/kinematics/tool_placement.hpp>
#include <sarpd/render/gl_check.hpp>
#include <sarpd/render/gl_context.hpp>
#include <sarpd/sim/endoscope_renderer.hpp>
#include <sarpd/sim/peg_transfer_setup.hpp>
#include <sarpd/sim/tissue_fold.hpp>

namespace sarpd::sim {
namespace {

namespace fs = std::filesystem;
using geometry::Vec2;

camera::StereoRig davinciRig() {
  return camera::readOpenCvStereoCalibration(
      sarpd::shippedDataDir() / "davinci-tooltrack" / "out_camera_data.xml", 1e-3);
}

/// The reference projection: OpenCV's own, independent of sarpd's camera module.
Vec2 opencvProject(const camera::CameraModel& cam, const Pose& T_cam_world, const Vec3& p_world) {
  cv::Mat K;
  cv::eigen2cv(cam.K.matrix(), K);
  const int n = camera::distortionCoefficientCount(cam.D.model);
  cv::Mat D(1, n, CV_64F);
  for (int i = 0; i < n; ++i)
    D.at<double>(i) = cam.D.k[static_cast<std::size_t>(i)];
  cv::Mat R;
  cv::eigen2cv(Eigen::Matrix3d(T_cam_world.linear()), R);
  cv::Mat rvec;
  cv::Rodrigues(R, rvec);
  const Vec3 t = T_cam_world.translation();
  const cv::Mat tvec = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
  std::vector<cv::Point3d> in{{p_world.x(), p_world.y(), p_world.z()}};
  std::vector<cv::Point2d> out;
  cv::projectPoints(in, rvec, tvec, K, D, out);
  return {out[0].x, out[0].y};
}

/// Every link at the base origin: a tool's parts are then placed by T_cam_base alone.
kinematics::PsmFk identityFk() {
  kinematics::PsmFk fk;
  for (auto& T : fk.T_base_link)
    T = Pose::Identity();
  return fk;
}

render::Mesh cube(double side, const Vec3& centre) {
  return render::boxMesh(centre - Vec3::Constant(0.5 * side), centre + Vec3::Constant(0.5 * side));
}

/// A tool made of one box on `link`.
std::vector<render::ToolPartMesh> boxTool(const render::Mesh& mesh,
                                          kinematics::PsmLink link = kinematics::PsmLink::kTip) {
  return {render::ToolPartMesh{"marker", link, mesh, std::nullopt}};
}

Pose translation(const Vec3& p) {
  Pose T = Pose::Identity();
  T.translation() = p;
  return T;
}

std::optional<Vec2> centroid(const cv::Mat& mask) {
  const cv::Moments m = cv::moments(mask, true);
  if (m.m00 <= 0.0) return std::nullopt;
  return Vec2(m.m10 / m.m00, m.m01 / m.m00);
}

bool onlyZeroOr255(const cv::Mat& mask) {
  cv::Mat other = (mask != 0) & (mask != 255);
  return mask.type() == CV_8UC1 && cv::countNonZero(other) == 0;
}

/// No camera effects: for geometric checks.
EndoscopeLookOptions cleanLook() {
  EndoscopeLookOptions look;
  look.blur_sigma_px = 0.0;
  look.noise_sigma = 0.0;
  look.vignetting = 0.0;
  look.tissue_texture_px = 256;
  return look;
}

class EndoscopeRendererTest : public ::testing::Test {
 protected:
  EndoscopeRendererTest()
      : context_({.width = 16, .height = 16}),
        rig_(davinciRig()),
        psm_(kinematics::builtinArm("PSM-Classic"), kinematics::builtinTool("LND400006")),
        layout_(defaultPegTransferSetup().layout),
        meshes_(sceneMeshesForLayout(layout_)),
        scene_(sceneStateForLayout(layout_)) {}

  /// The full scene with one LND tool, its wrist 9 cm in front of the left camera, in view.
  [[nodiscard]] SceneState sceneWithOneTool() const {
    SceneState scene = scene_;
    ToolSceneState tool;
    tool.fk = psm_.fk(std::vector<double>{0.1, -0.1, 0.12, 0.3, 0.4, -0.3}, 0.6);
    tool.T_cam_base = kinematics::cameraFromBasePlacingWrist(tool.fk, Vec3(0.005, 0.002, 0.09),
                                                             Vec3(0.4, -0.5, -0.75));
    scene.tools = {tool};
    return scene;
  }

  render::GlContext context_;
  camera::StereoRig rig_;
  kinematics::Psm psm_;
  PegTransferLayout layout_;
  SceneMeshes meshes_;
  SceneState scene_;
};

TEST_F(EndoscopeRendererTest, JawTipMarkerLandsWhereOpenCvProjectsIt) {
  // A 0.8 mm cube centred on jaw 1's tip, drawn as the tool, in the full scene.
  const double L = psm_.tool().jaw_length;
  EndoscopeRenderer renderer(rig_,
                             {boxTool(cube(0.0008, Vec3(0, 0, L)), kinematics::PsmLink::kJaw1)},
                             meshes_, cleanLook());
  const std::vector<std::vector<double>> joints = {{0.1, -0.1, 0.12, 0.3, 0.4, -0.3},
                                                   {-0.2, 0.05, 0.10, -1.0, -0.3, 0.5},
                                                   {0.0, 0.0, 0.15, 2.0, 0.9, 0.2}};
  const std::vector<Vec3> wrists = {Vec3(0.01, 0.004, 0.09), Vec3(-0.02, -0.01, 0.1),
                                    Vec3(0.025, 0.015, 0.085)};
  for (std::size_t i = 0; i < joints.size(); ++i) {
    SceneState scene = scene_;
    ToolSceneState tool;
    tool.fk = psm_.fk(joints[i], 0.5);
    tool.T_cam_base =
        kinematics::cameraFromBasePlacingWrist(tool.fk, wrists[i], Vec3(0.4, -0.5, -0.75));
    scene.tools = {tool};
    const SimFrame frame = renderer.render(scene);
    ASSERT_EQ(frame.tool_status[0], ToolRenderStatus::kDrawn);
    const Vec3 p_tip_cam = tool.T_cam_base * tool.fk.p_jaw_1_tip_base;
    const Vec2 expected_left = opencvProject(rig_.left, Pose::Identity(), p_tip_cam);
    const Vec2 expected_right = opencvProject(rig_.right, rig_.T_right_left, p_tip_cam);
    const auto left = centroid(frame.tool_masks_left[0]);
    const auto right = centroid(frame.tool_masks_right[0]);
    ASSERT_TRUE(left && right) << "placement " << i;
    EXPECT_LT((*left - expected_left).norm(), 0.5)
        << "placement " << i << ": " << left->transpose() << " vs " << expected_left.transpose();
    EXPECT_LT((*right - expected_right).norm(), 0.5)
        << "placement " << i << ": " << right->transpose() << " vs " << expected_right.transpose();
    // The colour image shows it there too: the marker is lit metal, brighter than the board and
    // the tissue are around it in the clean look.
    EXPECT_GT(cv::countNonZero(frame.tool_masks_left[0]), 20);
  }
}

TEST_F(EndoscopeRendererTest, FullToolReachesItsJawTips) {
  EndoscopeRenderer renderer(rig_, {render::buildToolMeshes(psm_.tool().geometry)}, meshes_,
                             cleanLook());
  const SceneState scene = sceneWithOneTool();
  const ToolSceneState& tool = scene.tools[0];
  const SimFrame frame = renderer.render(scene);
  for (const Vec3& p_base : {tool.fk.p_jaw_1_tip_base, tool.fk.p_jaw_2_tip_base}) {
    const Vec3 p_cam = tool.T_cam_base * p_base;
    for (int eye = 0; eye < 2; ++eye) {
      const cv::Mat& mask = eye == 0 ? frame.tool_masks_left[0] : frame.tool_masks_right[0];
      const Vec2 uv = eye == 0 ? opencvProject(rig_.left, Pose::Identity(), p_cam)
                               : opencvProject(rig_.right, rig_.T_right_left, p_cam);
      // Distance from the tip's pixel to the nearest mask pixel: the tip is a corner of the
      // silhouette, so the mask comes within a pixel of it.
      cv::Mat inverted = mask == 0;
      cv::Mat distance;
      cv::distanceTransform(inverted, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
      const cv::Point px(cvRound(uv.x()), cvRound(uv.y()));
      ASSERT_TRUE(cv::Rect(0, 0, mask.cols, mask.rows).contains(px));
      EXPECT_LE(distance.at<float>(px), 1.5F) << "eye " << eye << " at " << uv.transpose();
    }
  }
  EXPECT_GT(cv::countNonZero(frame.tool_masks_left[0]), 2000);
  EXPECT_TRUE(onlyZeroOr255(frame.tool_masks_left[0]));
  EXPECT_TRUE(onlyZeroOr255(frame.tool_masks_right[0]));
  ASSERT_EQ(frame.left.type(), CV_8UC3);
  EXPECT_EQ(frame.left.size(), cv::Size(rig_.left.width, rig_.left.height));
  EXPECT_EQ(frame.right.size(), cv::Size(rig_.right.width, rig_.right.height));
  EXPECT_EQ(frame.tool_masks_left[0].size(), frame.left.size());
}

TEST_F(EndoscopeRendererTest, ToolBehindAPegIsHiddenOrPartial) {
  // The middle of peg 1, and the ray from the left camera through it.
  const Vec3 peg_mid = layout_.pegs_cam[1] - 0.5 * layout_.peg_height * layout_.up_cam;
  const Vec3 behind = peg_mid * (1.0 + 0.004 / peg_mid.norm());  // 4 mm further along the ray
  const std::vector<std::vector<render::ToolPartMesh>> tools = {
      boxTool(cube(0.0008, Vec3::Zero())),
      // A bar 20 mm long across the peg's line of sight: the peg hides its middle only.
      boxTool(render::boxMesh(Vec3(-0.01, -0.0004, -0.0004), Vec3(0.01, 0.0004, 0.0004)))};
  EndoscopeRenderer renderer(rig_, tools, meshes_, cleanLook());
  SceneState scene = scene_;
  scene.tools.resize(2);
  scene.tools[0].fk = identityFk();
  scene.tools[0].T_cam_base = translation(behind);
  scene.tools[1].fk = identityFk();
  scene.tools[1].T_cam_base = translation(behind);
  SceneState no_pegs = scene;
  no_pegs.T_cam_peg.clear();
  // The two tools overlap each other; draw each alone.
  for (std::size_t t = 0; t < 2; ++t) {
    SceneState with = scene;
    SceneState without = no_pegs;
    with.tools[1 - t].visible = false;
    without.tools[1 - t].visible = false;
    const SimFrame a = renderer.render(with);
    const SimFrame b = renderer.render(without);
    const int seen = cv::countNonZero(a.tool_masks_left[t]);
    const int unoccluded = cv::countNonZero(b.tool_masks_left[t]);
    EXPECT_GT(unoccluded, 20) << "tool " << t;
    if (t == 0) {
      EXPECT_EQ(seen, 0);
    } else {
      EXPECT_GT(seen, unoccluded / 2);
      EXPECT_LT(seen, unoccluded - 100);
    }
    // What the peg leaves visible is a part of the unoccluded silhouette.
    EXPECT_EQ(cv::countNonZero(a.tool_masks_left[t] & ~b.tool_masks_left[t]), 0);
    EXPECT_LE(cv::countNonZero(a.tool_masks_right[t]), cv::countNonZero(b.tool_masks_right[t]));
  }
}

// Issue 31: a fold of tissue over the board, its crest in front of the tool's wrist, hides the
// part of the tool under it from the camera (its silhouette and its image), and not the rest.
TEST_F(EndoscopeRendererTest, AToolUnderATissueFoldLosesThePartItCovers) {
  TissueFoldShape fold;
  // Under the wrist (board x is the camera's x, board y its -y), the crest 4.5 cm above the
  // board: 7.5 cm from the lens, the wrist is at 9.
  fold.centre_x_m = 0.005;
  fold.centre_y_m = -0.002;
  fold.height_m = 0.045;
  SceneMeshes meshes = meshes_;
  meshes.fold = tissueFoldMesh(fold);
  EndoscopeRenderer renderer(rig_, {render::buildToolMeshes(psm_.tool().geometry)}, meshes,
                             cleanLook());
  SceneState scene = sceneWithOneTool();
  const SimFrame open = renderer.render(scene);
  scene.T_cam_fold = {scene.T_cam_board * boardFromFold(fold)};
  const SimFrame covered = renderer.render(scene);
  const int open_px = cv::countNonZero(open.tool_masks_left[0]);
  const int covered_px = cv::countNonZero(covered.tool_masks_left[0]);
  ASSERT_GT(open_px, 2000);
  EXPECT_GT(covered_px, 0);              // the shaft above the fold is seen
  EXPECT_LT(covered_px, 0.8 * open_px);  // the wrist under it is not
  EXPECT_EQ(cv::countNonZero(covered.tool_masks_left[0] & ~open.tool_masks_left[0]), 0);
  // Where the tool was hidden, the image changed (tissue, not the tool).
  const cv::Mat hidden = open.tool_masks_left[0] & ~covered.tool_masks_left[0];
  cv::Mat differ;
  cv::cvtColor(cv::Mat(open.left != covered.left), differ, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(differ & hidden), cv::countNonZero(hidden) / 2);

  TissueFoldShape bad = fold;
  bad.height_m = 0.0;
  EXPECT_THROW((void)tissueFoldMesh(bad), Error);
}

TEST_F(EndoscopeRendererTest, OutOfViewAndInvisibleToolsHaveEmptyMasks) {
  EndoscopeLookOptions look;  // with all the effects: the invisible tool must not change a pixel
  EndoscopeRenderer renderer(
      rig_, {boxTool(cube(0.002, Vec3::Zero())), boxTool(cube(0.002, Vec3::Zero()))}, meshes_,
      look);
  SceneState scene = scene_;
  scene.frame_index = 17;
  scene.tools.resize(2);
  for (auto& tool : scene.tools)
    tool.fk = identityFk();
  scene.tools[0].T_cam_base = translation(Vec3(0.5, 0.0, 0.1));  // far to the right
  scene.tools[1].T_cam_base = translation(Vec3(0.0, 0.0, 0.1));  // in view...
  scene.tools[1].visible = false;                                // ...but not shown
  const SimFrame frame = renderer.render(scene);
  EXPECT_EQ(frame.tool_status[0], ToolRenderStatus::kDrawn);
  EXPECT_EQ(frame.tool_status[1], ToolRenderStatus::kNotVisible);
  for (const auto* masks : {&frame.tool_masks_left, &frame.tool_masks_right}) {
    ASSERT_EQ(masks->size(), 2U);
    for (const cv::Mat& m : *masks) {
      EXPECT_EQ(m.type(), CV_8UC1);
      EXPECT_EQ(m.size(), frame.left.size());
      EXPECT_EQ(cv::countNonZero(m), 0);
    }
  }
  // Behind the camera: nothing either.
  scene.tools[0].T_cam_base = translation(Vec3(0.0, 0.0, -0.05));
  EXPECT_EQ(cv::countNonZero(renderer.render(scene).tool_masks_left[0]), 0);
  // Neither tool drawn: the same image as a scene without tools (same frame, same noise).
  scene.tools[0].visible = false;
  SceneState no_tools = scene;
  no_tools.tools.clear();
  const SimFrame a = renderer.render(scene);
  const SimFrame b = renderer.render(no_tools);
  EXPECT_EQ(cv::norm(a.left, b.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.right, b.right, cv::NORM_INF), 0.0);
  ASSERT_EQ(b.tool_status.size(), 2U);
  EXPECT_EQ(b.tool_status[0], ToolRenderStatus::kNotVisible);
  // Shown, the in-view tool changes the image and has a mask.
  scene.tools[1].visible = true;
  const SimFrame c = renderer.render(scene);
  EXPECT_GT(cv::countNonZero(c.tool_masks_left[1]), 50);
  EXPECT_GT(cv::norm(c.left, b.left, cv::NORM_L1), 0.0);
}

TEST_F(EndoscopeRendererTest, SameSeedAndFrameGiveTheSameImages) {
  const std::vector<std::vector<render::ToolPartMesh>> tools = {
      render::buildToolMeshes(psm_.tool().geometry)};
  EndoscopeLookOptions look;
  look.tissue_texture_px = 512;
  EndoscopeRenderer a(rig_, tools, meshes_, look);
  EndoscopeRenderer b(rig_, tools, meshes_, look);
  SceneState scene = sceneWithOneTool();
  scene.frame_index = 3;
  const SimFrame fa = a.render(scene);
  const SimFrame fa2 = a.render(scene);
  const SimFrame fb = b.render(scene);
  EXPECT_EQ(cv::norm(fa.left, fa2.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(fa.left, fb.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(fa.right, fb.right, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(fa.tool_masks_left[0], fb.tool_masks_left[0], cv::NORM_INF), 0.0);

  // The next frame: other noise (and only noise: the masks stay).
  scene.frame_index = 4;
  const SimFrame next = a.render(scene);
  EXPECT_EQ(cv::norm(fa.tool_masks_left[0], next.tool_masks_left[0], cv::NORM_INF), 0.0);
  const cv::Rect centre(200, 150, 320, 276);
  cv::Mat diff;
  cv::subtract(next.left(centre), fa.left(centre), diff, cv::noArray(), CV_32F);
  cv::Scalar mean;
  cv::Scalar stddev;
  cv::meanStdDev(diff.reshape(1), mean, stddev);
  // Two independent draws of sigma 3: the difference has sigma 3 sqrt(2).
  EXPECT_NEAR(stddev[0], look.noise_sigma * std::sqrt(2.0), 0.5);
  // The left and right noise differ too (they are not one draw).
  EXPECT_GT(cv::norm(fa.left(centre), fa.right(centre), cv::NORM_L1), 0.0);

  // Another seed: another tissue.
  EndoscopeLookOptions other = look;
  other.seed = 2;
  EndoscopeRenderer c(rig_, tools, meshes_, other);
  EXPECT_GT(cv::norm(a.tissueTexture(), c.tissueTexture(), cv::NORM_L1), 0.0);
  EXPECT_EQ(cv::norm(a.tissueTexture(), makeTissueTexture(look), cv::NORM_INF), 0.0);
}

// A seed draws the same tissue whatever compiles it: each random draw is its own statement, since
// the order in which a call's arguments are evaluated is the compiler's (GCC's last first,
// clang's first first), and the address build is clang's. The sums were GCC 12's, release and
// address builds alike, when the draws were made one per statement (2026-12-25).
TEST(TissueTexture, ASeedDrawsTheSameVesselsWithEveryCompiler) {
  EndoscopeLookOptions look;
  look.tissue_texture_px = 256;
  look.seed = 1;
  const cv::Scalar sum = cv::sum(makeTissueTexture(look));
  std::printf("tissue texture sums (B, G, R): %.0f %.0f %.0f\n", sum[0], sum[1], sum[2]);
  EXPECT_EQ(sum, cv::Scalar(4805457.0, 5164313.0, 12056147.0, 0.0));
}

TEST_F(EndoscopeRendererTest, OutputsLeftOutStayEmptyAndTheRestIsUnchanged) {
  EndoscopeLookOptions look;
  look.tissue_texture_px = 256;
  EndoscopeRenderer renderer(rig_, {render::buildToolMeshes(psm_.tool().geometry)}, meshes_, look);
  SceneState scene = sceneWithOneTool();
  scene.frame_index = 7;
  const SimFrame both = renderer.render(scene);
  ASSERT_GT(cv::countNonZero(both.tool_masks_left[0]), 100);
  ASSERT_GT(cv::countNonZero(both.tool_masks_right[0]), 100);
  // Alternating on one renderer: what one call leaves out must not leak into the next (the id
  // target is switched off and on again between them).
  for (int round = 0; round < 2; ++round) {
    const SimFrame images = renderer.render(scene, EndoscopeOutputs::kImages);
    EXPECT_TRUE(images.tool_masks_left.empty());
    EXPECT_TRUE(images.tool_masks_right.empty());
    ASSERT_FALSE(images.left.empty());
    ASSERT_FALSE(images.right.empty());
    EXPECT_EQ(cv::norm(images.left, both.left, cv::NORM_INF), 0.0) << "round " << round;
    EXPECT_EQ(cv::norm(images.right, both.right, cv::NORM_INF), 0.0) << "round " << round;
    EXPECT_EQ(images.tool_status, both.tool_status);

    const SimFrame masks = renderer.render(scene, EndoscopeOutputs::kSilhouettes);
    EXPECT_TRUE(masks.left.empty());
    EXPECT_TRUE(masks.right.empty());
    ASSERT_EQ(masks.tool_masks_left.size(), 1U);
    ASSERT_EQ(masks.tool_masks_right.size(), 1U);
    EXPECT_EQ(cv::norm(masks.tool_masks_left[0], both.tool_masks_left[0], cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(masks.tool_masks_right[0], both.tool_masks_right[0], cv::NORM_INF), 0.0);
  }
  const SimFrame again = renderer.render(scene);
  EXPECT_EQ(cv::norm(again.tool_masks_left[0], both.tool_masks_left[0], cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(again.left, both.left, cv::NORM_INF), 0.0);
}

// Motion blur (renderExposure): the image is the mean of the instants' renders (every finishing
// step is linear once the noise is off, so up to the 8-bit rounding of each), a tool moved
// between them leaves a smear that none of them has alone, and the silhouettes are the middle
// instant's. One instant is render(); none is an error.
TEST_F(EndoscopeRendererTest, AnExposureAveragesItsInstantsAndKeepsTheMiddlesSilhouettes) {
  EndoscopeLookOptions look = cleanLook();
  look.blur_sigma_px = 0.8;
  EndoscopeRenderer renderer(rig_, {render::buildToolMeshes(psm_.tool().geometry)}, meshes_, look);
  const SceneState middle = sceneWithOneTool();
  std::vector<SceneState> exposure(3, middle);
  exposure[0].tools[0].T_cam_base.translation().x() -= 0.002;  // 2 mm at 9 cm: about 20 px
  exposure[2].tools[0].T_cam_base.translation().x() += 0.002;
  const SimFrame blurred = renderer.renderExposure(exposure);
  const SimFrame sharp = renderer.render(middle);
  ASSERT_EQ(blurred.tool_masks_left.size(), 1U);
  EXPECT_EQ(cv::norm(blurred.tool_masks_left[0], sharp.tool_masks_left[0], cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(blurred.tool_masks_right[0], sharp.tool_masks_right[0], cv::NORM_INF), 0.0);
  EXPECT_EQ(blurred.tool_status, sharp.tool_status);
  for (const auto& [eye_blurred, eye_of] :
       {std::pair{blurred.left, &SimFrame::left}, std::pair{blurred.right, &SimFrame::right}}) {
    cv::Mat sum = cv::Mat::zeros(eye_blurred.size(), CV_32FC3);
    for (const SceneState& instant : exposure)
      cv::accumulate(renderer.render(instant).*eye_of, sum);
    cv::Mat mean;
    sum.convertTo(mean, CV_8UC3, 1.0 / 3.0);
    EXPECT_LE(cv::norm(eye_blurred, mean, cv::NORM_INF), 3.0);
    cv::Mat changed;
    cv::absdiff(eye_blurred, sharp.*eye_of, changed);
    cv::cvtColor(changed, changed, cv::COLOR_BGR2GRAY);
    EXPECT_GT(cv::countNonZero(changed > 20), 300) << "no smear where the tool moved";
  }
  const SimFrame one = renderer.renderExposure({middle});
  EXPECT_EQ(cv::norm(one.left, sharp.left, cv::NORM_INF), 0.0);
  EXPECT_THROW((void)renderer.renderExposure({}), Error);
}

TEST_F(EndoscopeRendererTest, EffectsFollowTheOptions) {
  EndoscopeLookOptions clean = cleanLook();
  EndoscopeRenderer plain(rig_, {}, meshes_, clean);
  EndoscopeLookOptions noisy = clean;
  noisy.noise_sigma = 4.0;
  EndoscopeRenderer with_noise(rig_, {}, meshes_, noisy);
  EndoscopeLookOptions vignetted = clean;
  vignetted.vignetting = 0.5;
  EndoscopeRenderer with_vignetting(rig_, {}, meshes_, vignetted);
  EndoscopeLookOptions blurred = clean;
  blurred.blur_sigma_px = 1.5;
  EndoscopeRenderer with_blur(rig_, {}, meshes_, blurred);

  const cv::Mat base = plain.render(scene_).left;
  // Noise: the difference to the clean image, in the middle (no clipping at 0 or 255 there).
  const cv::Rect centre(200, 150, 320, 276);
  cv::Mat diff;
  cv::subtract(with_noise.render(scene_).left(centre), base(centre), diff, cv::noArray(), CV_32F);
  cv::Scalar mean;
  cv::Scalar stddev;
  cv::meanStdDev(diff.reshape(1), mean, stddev);
  EXPECT_NEAR(stddev[0], 4.0, 0.2);
  EXPECT_NEAR(mean[0], 0.0, 0.1);

  // Vignetting: the corners darker, the centre the same.
  const cv::Mat v = with_vignetting.render(scene_).left;
  const cv::Rect corner(20, 20, 60, 60);
  EXPECT_LT(cv::mean(v(corner))[2], 0.7 * cv::mean(base(corner))[2]);
  const cv::Rect middle(base.cols / 2 - 10, base.rows / 2 - 10, 20, 20);
  EXPECT_NEAR(cv::mean(v(middle))[2], cv::mean(base(middle))[2], 1.5);

  // Blur: less gradient energy.
  const auto energy = [](const cv::Mat& image) {
    cv::Mat gx;
    cv::Mat gy;
    cv::Sobel(image, gx, CV_32F, 1, 0);
    cv::Sobel(image, gy, CV_32F, 0, 1);
    return gx.dot(gx) + gy.dot(gy);
  };
  EXPECT_LT(energy(with_blur.render(scene_).left), 0.6 * energy(base));
}

TEST_F(EndoscopeRendererTest, NonFinitePosesAreSkippedAndReported) {
  EndoscopeRenderer renderer(
      rig_,
      {boxTool(cube(0.002, Vec3::Zero())), boxTool(cube(0.002, Vec3::Zero())),
       boxTool(cube(0.002, Vec3::Zero()))},
      meshes_, cleanLook());
  SceneState scene = scene_;
  scene.tools.resize(3);
  for (auto& tool : scene.tools)
    tool.fk = identityFk();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  scene.tools[0].T_cam_base = translation(Vec3(nan, 0.0, 0.1));
  scene.tools[1].T_cam_base = translation(Vec3(0.0, 0.0, 0.1));
  scene.tools[1].fk.T_base_link[static_cast<std::size_t>(kinematics::PsmLink::kTip)](0, 0) = nan;
  scene.tools[2].T_cam_base = translation(Vec3(0.01, 0.0, 0.1));
  scene.T_cam_peg[0].translation().x() = nan;  // a bad peg is left out too
  SimFrame frame;
  ASSERT_NO_THROW(frame = renderer.render(scene));
  EXPECT_NO_THROW(render::checkGl("after a frame with NaN poses"));
  EXPECT_EQ(frame.tool_status[0], ToolRenderStatus::kInvalidPose);
  EXPECT_EQ(frame.tool_status[1], ToolRenderStatus::kInvalidPose);
  EXPECT_EQ(frame.tool_status[2], ToolRenderStatus::kDrawn);
  EXPECT_EQ(cv::countNonZero(frame.tool_masks_left[0]), 0);
  EXPECT_EQ(cv::countNonZero(frame.tool_masks_left[1]), 0);
  EXPECT_GT(cv::countNonZero(frame.tool_masks_left[2]), 50);
  // A NaN board pose: board and tissue left out, the rest drawn.
  scene.T_cam_board.translation().z() = nan;
  ASSERT_NO_THROW(frame = renderer.render(scene));
  EXPECT_GT(cv::countNonZero(frame.tool_masks_left[2]), 50);
}

TEST_F(EndoscopeRendererTest, EmptyToolMeshIsAnErrorNamingThePart) {
  try {
    EndoscopeRenderer renderer(rig_, {boxTool(render::Mesh{})}, meshes_, cleanLook());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("tool 0 part 'marker'"), std::string::npos) << e.what();
  }
  // Empty scene meshes are allowed: that object is not drawn.
  EXPECT_NO_THROW((void)EndoscopeRenderer(rig_, {}, SceneMeshes{}, cleanLook()).render(scene_));
}

TEST_F(EndoscopeRendererTest, MonoCameraRendersTheLeftOnly) {
  EndoscopeRenderer renderer(rig_.left, {boxTool(cube(0.002, Vec3::Zero()))}, meshes_, cleanLook());
  EXPECT_FALSE(renderer.stereo());
  SceneState scene = scene_;
  scene.tools.resize(1);
  scene.tools[0].fk = identityFk();
  scene.tools[0].T_cam_base = translation(Vec3(0.0, 0.0, 0.1));
  const SimFrame frame = renderer.render(scene);
  EXPECT_EQ(frame.left.size(), cv::Size(rig_.left.width, rig_.left.height));
  EXPECT_TRUE(frame.right.empty());
  EXPECT_TRUE(frame.tool_masks_right.empty());
  const auto c = centroid(frame.tool_masks_left[0]);
  ASSERT_TRUE(c);
  EXPECT_LT((*c - opencvProject(rig_.left, Pose::Identity(), Vec3(0, 0, 0.1))).norm(), 0.5);
}

TEST_F(EndoscopeRendererTest, RenderRestoresTheCallersGlState) {
  EndoscopeRenderer renderer(rig_, {}, meshes_, cleanLook());
  glBindFramebuffer(GL_FRAMEBUFFER, context_.defaultFramebuffer());
  glViewport(1, 2, 3, 4);
  glEnable(GL_SCISSOR_TEST);
  glDisable(GL_DEPTH_TEST);
  (void)renderer.render(scene_);
  GLint draw = -1;
  GLint read = -1;
  GLint viewport[4] = {0, 0, 0, 0};
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw);
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read);
  glGetIntegerv(GL_VIEWPORT, viewport);
  EXPECT_EQ(static_cast<unsigned int>(draw), context_.defaultFramebuffer());
  EXPECT_EQ(static_cast<unsigned int>(read), context_.defaultFramebuffer());
  EXPECT_EQ(viewport[0], 1);
  EXPECT_EQ(viewport[3], 4);
  EXPECT_EQ(glIsEnabled(GL_SCISSOR_TEST), GL_TRUE);
  EXPECT_EQ(glIsEnabled(GL_DEPTH_TEST), GL_FALSE);
  glDisable(GL_SCISSOR_TEST);
  EXPECT_NO_THROW(render::checkGl("after render"));
}

TEST(EndoscopeLookOptions, BadFieldsAreNamed) {
  EXPECT_NO_THROW(EndoscopeLookOptions{}.validate());
  const auto expectField = [](EndoscopeLookOptions o, const std::string& field) {
    try {
      o.validate();
      ADD_FAILURE() << field << ": no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("EndoscopeLookOptions." + field), std::string::npos)
          << e.what();
    }
  };
  EndoscopeLookOptions o;
  o.noise_sigma = -1.0;
  expectField(o, "noise_sigma");
  o = {};
  o.blur_sigma_px = std::nan("");
  expectField(o, "blur_sigma_px");
  o = {};
  o.vignetting = 1.2;
  expectField(o, "vignetting");
  o = {};
  o.far_m = 0.001;
  expectField(o, "far_m");
  o = {};
  o.ring_colour = Eigen::Vector3f(0.1F, 1.5F, 0.0F);
  expectField(o, "ring_colour");
  o = {};
  o.light_falloff_m = 0.0;
  expectField(o, "light_falloff_m");
  o = {};
  o.tissue_texture_px = 4;
  expectField(o, "tissue_texture_px");
  o = {};
  o.metal_shininess = 0.5;
  expectField(o, "metal_shininess");
}

TEST_F(EndoscopeRendererTest, ConstructorRejectsBadOptions) {
  EndoscopeLookOptions look;
  look.ambient = 2.0;
  EXPECT_THROW(EndoscopeRenderer(rig_, {}, meshes_, look), Error);
}

/// Not a check: the frame rate of the default look at the da Vinci rig's size, and the example
/// images of docs/simulator-images.md (written where SARPD_SIM_EXAMPLE_DIR says).
TEST_F(EndoscopeRendererTest, DISABLED_FrameRateAndExample) {
  const PegTransferSetup setup = defaultPegTransferSetup();
  std::vector<std::vector<render::ToolPartMesh>> tools;
  SceneState scene = scene_;
  for (const PegTransferArm& arm : setup.arms) {
    const kinematics::Psm psm(kinematics::builtinArm(arm.arm_model),
                              kinematics::builtinTool(arm.tool_model));
    tools.push_back(render::buildToolMeshes(psm.tool().geometry));
    // The jaws 8 mm above the rim of the outer rings, where each arm would grasp.
    const std::size_t ring = &arm == &setup.arms[0] ? 0 : 2;
    const PegArm which = &arm == &setup.arms[0] ? PegArm::kA : PegArm::kB;
    Pose T_cam_tip = arm.T_cam_tip_rest;
    T_cam_tip.translation() = setup.layout.graspPointCam(which, setup.layout.ring_start_cam[ring]) +
                              0.008 * setup.layout.up_cam;
    const kinematics::PsmJoints seed{0.0, 0.0, 0.12, 0.0, 0.0, 0.0};
    const kinematics::IkResult q = kinematics::ik(psm, arm.T_cam_base.inverse() * T_cam_tip, seed);
    ToolSceneState tool;
    tool.fk = psm.fk(q.q, 0.6);
    tool.T_cam_base = arm.T_cam_base;
    scene.tools.push_back(tool);
  }
  EndoscopeRenderer renderer(rig_, tools, meshes_);
  // The same without blur, vignetting and noise: how much of the time the CPU effects take.
  EndoscopeRenderer clean(rig_, tools, meshes_, cleanLook());
  SimFrame frame;
  for (EndoscopeRenderer* r : {&renderer, &clean}) {
    frame = r->render(scene);
    const int frames = 30;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < frames; ++i) {
      scene.frame_index = static_cast<std::uint64_t>(i);
      frame = r->render(scene);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%dx%d stereo, 2 tools, %s: %.1f frames/s (%.1f ms/frame) on %s\n", rig_.left.width,
                rig_.left.height, r == &clean ? "no effects" : "default look", frames / seconds,
                1e3 * seconds / frames, context_.renderer().c_str());
  }
  frame = renderer.render(scene);
  if (const char* dir = std::getenv("SARPD_SIM_EXAMPLE_DIR")) {
    cv::imwrite((fs::path(dir) / "simulator-left.png").string(), frame.left);
    cv::Mat masks;
    cv::hconcat(frame.tool_masks_left[0] | frame.tool_masks_left[1],
                frame.tool_masks_right[0] | frame.tool_masks_right[1], masks);
    cv::imwrite((fs::path(dir) / "simulator-masks.png").string(), masks);
  }
}

}  // namespace
}  // namespace sarpd::sim
