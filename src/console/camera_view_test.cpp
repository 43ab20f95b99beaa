#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/console/camera_view.hpp>
#include <sarpd/kinematics/ecm.hpp>

namespace sarpd::console {
namespace {

using geometry::Pose;
using geometry::Vec3;

ConsoleEcm classicEcm() {
  return ConsoleEcm{kinematics::builtinEcm("ECM-Classic"), Pose::Identity(), {0.0, 0.0, 0.05, 0.0}};
}

// A frame's camera comes from its ECM joints; a frame without them, or with NaN, keeps the last
// good ones' camera and says which.
TEST(EcmViewpoint, AFrameWithoutGoodJointsKeepsTheLastGoodCamera) {
  EcmViewpoint viewpoint(classicEcm());
  const FrameCamera first = viewpoint.frame(std::nullopt);
  EXPECT_EQ(first.status, FrameCameraStatus::kJointsMissing);
  EXPECT_TRUE(first.T_cam_camref.isApprox(Pose::Identity(), 1e-12));
  const kinematics::EcmJoints q{0.1, -0.05, 0.06, 0.2};
  const FrameCamera measured = viewpoint.frame(q);
  EXPECT_EQ(measured.status, FrameCameraStatus::kMeasured);
  EXPECT_TRUE(measured.T_cam_camref.isApprox(viewpoint.cameraFromReference(q), 1e-12));
  EXPECT_FALSE(measured.T_cam_camref.isApprox(Pose::Identity(), 1e-3));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const FrameCamera bad = viewpoint.frame(kinematics::EcmJoints{nan, 0.0, 0.05, 0.0});
  EXPECT_EQ(bad.status, FrameCameraStatus::kJointsNotFinite);
  EXPECT_TRUE(bad.T_cam_camref.isApprox(measured.T_cam_camref, 1e-12));
  EXPECT_EQ(viewpoint.frame(std::nullopt).status, FrameCameraStatus::kJointsMissing);
}

TEST(EcmViewpoint, ABadEcmIsNamed) {
  ConsoleEcm ecm = classicEcm();
  ecm.q_reference[2] = 5.0;  // 5 m of insertion
  EXPECT_THROW(EcmViewpoint{ecm}, Error);
  try {
    ecm.validate();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ConsoleEcm.q_reference"), std::string::npos);
  }
  ecm = classicEcm();
  ecm.T_tip_cam.translation().x() = std::nan("");
  EXPECT_THROW(ecm.validate(), Error);
}

// The predicted camera is drawn from unless the option says delayed, none was commanded, it has
// not moved, or it would put a tool behind it.
TEST(ChooseView, ThePredictedCameraUnlessItCannotBe) {
  const EcmViewpoint viewpoint(classicEcm());
  const Pose T_frame = viewpoint.cameraFromReference({0.0, 0.0, 0.05, 0.0});
  const Pose T_pred = viewpoint.cameraFromReference({0.08, -0.04, 0.06, 0.0});
  const std::vector<Vec3> tips{Vec3(0.01, 0.0, 0.09), Vec3(-0.02, 0.01, 0.1)};
  CameraViewOptions options;
  const ViewChoice predicted = chooseView(options, T_frame, T_pred, tips);
  EXPECT_EQ(predicted.status, ViewStatus::kPredicted);
  EXPECT_TRUE(predicted.T_view_frame.isApprox(T_pred * T_frame.inverse(), 1e-12));
  EXPECT_NEAR(predicted.ahead_rad, Eigen::AngleAxisd(predicted.T_view_frame.linear()).angle(),
              1e-12);
  EXPECT_GT(predicted.ahead_m, 0.001);

  EXPECT_EQ(chooseView(options, T_frame, std::nullopt, tips).status, ViewStatus::kDelayed);
  const ViewChoice still = chooseView(options, T_frame, T_frame, tips);
  EXPECT_EQ(still.status, ViewStatus::kStill);
  EXPECT_TRUE(still.T_view_frame.isApprox(Pose::Identity(), 1e-12));
  // 15 mm more insertion brings the camera within 5 mm of a tip 2 cm ahead of it.
  const Pose T_in = viewpoint.cameraFromReference({0.0, 0.0, 0.065, 0.0});
  const std::vector<Vec3> near_tip{Vec3(0.0, 0.0, 0.02)};
  const ViewChoice behind = chooseView(options, T_frame, T_in, near_tip);
  EXPECT_EQ(behind.status, ViewStatus::kBehindTools);
  EXPECT_TRUE(behind.T_view_frame.isApprox(Pose::Identity(), 1e-12));
  options.view = CameraView::kDelayed;
  EXPECT_EQ(chooseView(options, T_frame, T_pred, tips).status, ViewStatus::kDelayed);
}

TEST(CameraViewOptions, ValidateNamesTheField) {
  EXPECT_EQ(cameraViewFromName("delayed"), CameraView::kDelayed);
  EXPECT_EQ(cameraViewFromName("predicted"), CameraView::kPredicted);
  EXPECT_FALSE(cameraViewFromName("ahead"));
  const auto with = [](auto change) {
    CameraViewOptions o;
    change(o);
    return o;
  };
  for (const auto& [field, options] : std::vector<std::pair<std::string, CameraViewOptions>>{
           {"min_tool_depth_m", with([](CameraViewOptions& o) { o.min_tool_depth_m = 0.0; })},
           {"still_below_m", with([](CameraViewOptions& o) { o.still_below_m = -1.0; })},
           {"warp", with([](CameraViewOptions& o) { o.warp.iterations = 0; })}}) {
    try {
      options.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("CameraViewOptions." + field), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace sarpd::console
