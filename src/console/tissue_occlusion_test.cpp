#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/console/tissue_occlusion.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/kinematics/tool_placement.hpp>
#include <sarpd/render/tool_mesh.hpp>
#include <sarpd/testing/stereo_scene.hpp>

namespace sarpd::console {
namespace {

using geometry::Vec3;
using sarpd::testing::FrontoPlane;
using sarpd::testing::StereoScene;

camera::StereoRig davinciRig() {
  return camera::readOpenCvStereoCalibration(
      sarpd::shippedDataDir() / "davinci-tooltrack" / "out_camera_data.xml", 1e-3);
}

/// A board 12 cm away; tissue 6 cm away over the left half of the view (x < 0 in the left
/// camera's normalised coordinates) when `tissue`.
std::vector<FrontoPlane> scene(bool tissue) {
  std::vector<FrontoPlane> planes{{0.12}};
  if (tissue) planes.push_back({0.06, 0.0});
  return planes;
}

class TissueOcclusionTest : public ::testing::Test {
 protected:
  TissueOcclusionTest()
      : psm_(kinematics::builtinArm("PSM-Classic"), kinematics::builtinTool("LND400006")),
        stereo_(davinciRig()) {}

  /// The tool with its wrist at p_wrist_cam, its shaft running back up and to the right.
  [[nodiscard]] ToolPlacement toolAt(const Vec3& p_wrist_cam) const {
    ToolPlacement t;
    t.fk = psm_.fk(std::vector<double>{0.1, -0.1, 0.12, 0.3, 0.2, -0.1}, 0.4);
    t.T_cam_base = kinematics::cameraFromBasePlacingWrist(t.fk, p_wrist_cam, Vec3(0.7, -0.3, -0.4));
    return t;
  }

  [[nodiscard]] TissueOcclusion occlusion(TissueOcclusionOptions o = {}) const {
    o.enabled = true;
    return TissueOcclusion(stereo_.rig(), {render::buildToolMeshes(psm_.tool().geometry)}, o);
  }

  kinematics::Psm psm_;
  StereoScene stereo_;
};

TEST_F(TissueOcclusionTest, ThePartOfAToolUnderTissueIsJudgedBehindIt) {
  const auto [left, right] = stereo_.images(scene(true));
  // The wrist 9 cm away just left of the centre: the jaws under the tissue, the shaft out to the
  // right, where only the board is.
  const std::vector<ToolPlacement> predicted{toolAt(Vec3(-0.006, 0.0, 0.09))};
  const std::vector<ToolPlacement> measured{toolAt(Vec3(0.03, 0.03, 0.09))};  // elsewhere
  const TissueOcclusion o = occlusion();
  const TissueCover cover = o.measure(left, right, predicted, measured);
  ASSERT_EQ(cover.status, TissueDepthStatus::kMeasured);
  ASSERT_EQ(cover.tools.size(), 1U);
  ASSERT_TRUE(cover.tools[0]);
  const ToolCover& tool = *cover.tools[0];
  EXPECT_GT(tool.tool_pixels, 500U);
  EXPECT_GT(tool.share(), 0.05);
  EXPECT_LT(tool.share(), 0.8);
  EXPECT_GT(cover.valid_share, 0.7);
  // Every pixel judged behind lies under the tissue: left of the left camera's centre line
  // (its principal point, at the depth's scale), give or take the block by which the matcher
  // fattens the nearer surface.
  const double cx = o.options().depth.scale * stereo_.rig().left.K.cx;
  cv::Mat occluded_right_of_centre = tool.occluded_mask.clone();
  occluded_right_of_centre.colRange(0, static_cast<int>(cx) + o.options().depth.block_size + 3)
      .setTo(0);
  EXPECT_EQ(cv::countNonZero(occluded_right_of_centre), 0);
  EXPECT_EQ(static_cast<std::size_t>(cv::countNonZero(tool.occluded_mask)), tool.occluded_pixels);
  EXPECT_EQ(cover.z_left_m.type(), CV_32FC1);
  EXPECT_DOUBLE_EQ(cover.scale, 0.5);
}

TEST_F(TissueOcclusionTest, NothingInFrontMeansNothingBehind) {
  const auto [left, right] = stereo_.images(scene(false));
  const std::vector<ToolPlacement> predicted{toolAt(Vec3(-0.006, 0.0, 0.09))};
  const TissueCover cover =
      occlusion().measure(left, right, predicted, std::vector<ToolPlacement>{predicted});
  ASSERT_EQ(cover.status, TissueDepthStatus::kMeasured);
  ASSERT_TRUE(cover.tools[0]);
  EXPECT_LT(cover.tools[0]->share(), 0.01);
}

TEST_F(TissueOcclusionTest, TheDelayedToolItselfIsNotTissue) {
  // Tissue over the left half; the delayed tool where the prediction is but nearer than the
  // tissue: what the pair sees there is the delayed tool's, never in front of the prediction.
  const auto [left, right] = stereo_.images(scene(true));
  const std::vector<ToolPlacement> predicted{toolAt(Vec3(-0.006, 0.0, 0.09))};
  TissueOcclusionOptions no_fill;
  no_fill.fill_holes_px = 0;  // what the clearing leaves, not what the fill makes of it
  const TissueOcclusion o = occlusion(no_fill);
  const double behind_nothing =
      o.measure(left, right, predicted, std::vector<ToolPlacement>{toolAt(Vec3(0.03, 0.03, 0.09))})
          .tools[0]
          ->share();
  const double delayed_in_front =
      o.measure(left, right, predicted,
                std::vector<ToolPlacement>{toolAt(Vec3(-0.003, 0.0, 0.045))})
          .tools[0]
          ->share();
  EXPECT_LT(delayed_in_front, 0.5 * behind_nothing);
  // The delayed tool behind the tissue (as a real one under it would be) keeps the tissue.
  const double delayed_behind =
      o.measure(left, right, predicted, std::vector<ToolPlacement>{toolAt(Vec3(-0.006, 0.0, 0.1))})
          .tools[0]
          ->share();
  EXPECT_NEAR(delayed_behind, behind_nothing, 0.1 * behind_nothing);

  // The fill carries the tissue on behind the delayed tool that hides it (here 2 cm across, so
  // the fill reaches far): the prediction, behind both, is behind the tissue there too.
  TissueOcclusionOptions far_fill;
  far_fill.fill_holes_px = 200;
  const double filled = occlusion(far_fill)
                            .measure(left, right, predicted,
                                     std::vector<ToolPlacement>{toolAt(Vec3(-0.003, 0.0, 0.045))})
                            .tools[0]
                            ->share();
  EXPECT_GT(filled, delayed_in_front + 0.05);
}

TEST_F(TissueOcclusionTest, BadInputsAreStatuses) {
  const auto [left, right] = stereo_.images(scene(true));
  const std::vector<ToolPlacement> predicted{toolAt(Vec3(-0.006, 0.0, 0.09))};
  const TissueOcclusion o = occlusion();
  // No right image.
  TissueCover cover = o.measure(left, cv::Mat(), predicted, predicted);
  EXPECT_EQ(cover.status, TissueDepthStatus::kMonoCamera);
  EXPECT_FALSE(cover.tools[0]);
  // A pair without texture: no depth anywhere.
  const cv::Mat flat(left.size(), CV_8UC3, cv::Scalar(90, 90, 90));
  cover = o.measure(flat, flat, predicted, predicted);
  EXPECT_EQ(cover.status, TissueDepthStatus::kNoValidPixels);
  EXPECT_TRUE(cover.z_left_m.empty());
  EXPECT_FALSE(cover.tools[0]);
  // The predicted tool hidden, or behind the camera.
  std::vector<ToolPlacement> hidden = predicted;
  hidden[0].visible = false;
  EXPECT_EQ(o.measure(left, right, hidden, predicted).status, TissueDepthStatus::kNoToolInView);
  EXPECT_EQ(
      o.measure(left, right, std::vector<ToolPlacement>{toolAt(Vec3(0.0, 0.0, -0.2))}, predicted)
          .status,
      TissueDepthStatus::kNoToolInView);
}

TEST_F(TissueOcclusionTest, OptionsAreValidatedByName) {
  const auto message = [&](TissueOcclusionOptions o) {
    try {
      (void)occlusion(o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  TissueOcclusionOptions o;
  o.margin_m = -0.001;
  EXPECT_NE(message(o).find("TissueOcclusionOptions.margin_m"), std::string::npos);
  o = {};
  o.occluded_alpha = 2.0;
  EXPECT_NE(message(o).find("TissueOcclusionOptions.occluded_alpha"), std::string::npos);
  o = {};
  o.behind_tissue_share = 0.0;
  EXPECT_NE(message(o).find("TissueOcclusionOptions.behind_tissue_share"), std::string::npos);
  o = {};
  o.fill_holes_px = -1;
  EXPECT_NE(message(o).find("TissueOcclusionOptions.fill_holes_px"), std::string::npos);
  o = {};
  o.depth.scale = 2.0;
  EXPECT_NE(message(o).find("StereoDepthOptions.scale"), std::string::npos);
  EXPECT_EQ(toString(TissueDepthStatus::kNoValidPixels), "no valid depth");
}

}  // namespace
}  // namespace sarpd::console
