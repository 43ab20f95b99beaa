#include <gtest/gtest.h>

#include <sarpd/console/overlay_rule.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/teleop/opacity.hpp>

namespace sarpd::console {
namespace {

using geometry::Vec3;

Pose shifted(double x_m) {
  Pose T = Pose::Identity();
  T.translation() = Vec3(x_m, 0.02, 0.1);
  return T;
}

TEST(OverlayHandEye, TrackerThenExternalThenCalibration) {
  const Pose calibrated = shifted(0.0);
  // No tracker and nothing from elsewhere: the calibration.
  OverlayHandEye h = overlayHandEye(calibrated, nullptr, 0);
  EXPECT_TRUE(h.T_cam_base.isApprox(calibrated));
  EXPECT_EQ(h.text, "off (calibrated hand-eye)");
  EXPECT_EQ(h.source, HandEyeSource::kCalibration);
  // Another node's (sarpd_tracker's), when the console has no tracker result.
  h = overlayHandEye(calibrated, nullptr, 0, shifted(0.01), "sarpd_tracker");
  EXPECT_TRUE(h.T_cam_base.isApprox(shifted(0.01)));
  EXPECT_EQ(h.text, "sarpd_tracker");
  EXPECT_EQ(h.source, HandEyeSource::kExternal);
  // The console's own tracker wins over the external one.
  TrackerSnapshot snapshot;
  snapshot.results.resize(2);
  snapshot.results[1].status = tracking::TrackStatus::kTracking;
  snapshot.results[1].confidence = 0.874;
  snapshot.results[1].T_cam_base = shifted(0.02);
  h = overlayHandEye(calibrated, &snapshot, 1, shifted(0.01), "sarpd_tracker");
  EXPECT_TRUE(h.T_cam_base.isApprox(shifted(0.02)));
  EXPECT_EQ(h.text, "tracking 87%");
  EXPECT_EQ(h.source, HandEyeSource::kTracker);
  // A tracker that failed: the calibration, and the HUD says so.
  snapshot.error = "boom";
  h = overlayHandEye(calibrated, &snapshot, 1, shifted(0.01), "sarpd_tracker");
  EXPECT_TRUE(h.T_cam_base.isApprox(calibrated));
  EXPECT_EQ(h.text, "failed (calibrated hand-eye)");
  EXPECT_EQ(h.source, HandEyeSource::kTrackerFailed);
}

TEST(ToolOverlay, OpacityOfEq7And8AndTheArmsColours) {
  const kinematics::Psm psm(kinematics::builtinArm("PSM-Classic"),
                            kinematics::builtinTool("LND400006"));
  const kinematics::PsmJoints q_shown{0.1, -0.1, 0.12, 0.3, 0.4, -0.3};
  const Pose T_base_tip_shown = psm.tipPose(q_shown);
  teleop::Prediction p;
  p.q = q_shown;
  p.q[2] += 0.02;  // 20 mm further in: past the 5.3 mm threshold
  p.jaw = 0.3;
  p.T_base_tip = psm.tipPose(p.q);
  const ToolOverlay a = toolOverlay(psm, p, T_base_tip_shown, shifted(0.0), 0, true);
  EXPECT_DOUBLE_EQ(a.opacity,
                   teleop::opacity(p.T_base_tip.translation(), psm.tipPose(q_shown).translation()));
  EXPECT_GT(a.opacity, 0.0);
  EXPECT_EQ(a.input.alpha, static_cast<float>(a.opacity));
  EXPECT_TRUE(a.input.fk.T_base_tip().isApprox(p.T_base_tip));
  EXPECT_TRUE(a.input.T_cam_base.isApprox(shifted(0.0)));
  EXPECT_TRUE(a.input.outline);
  EXPECT_TRUE(a.input.visible);
  // The prediction where the image is: no overlay to see.
  p.q = q_shown;
  p.T_base_tip = psm.tipPose(q_shown);
  EXPECT_LT(toolOverlay(psm, p, T_base_tip_shown, shifted(0.0), 0, true).opacity, a.opacity);
  const ToolOverlay b = toolOverlay(psm, p, T_base_tip_shown, shifted(0.0), 1, false);
  EXPECT_FALSE(b.input.visible);
  EXPECT_NE(a.input.colour_rgb, b.input.colour_rgb);
  EXPECT_EQ(toolOverlay(psm, p, T_base_tip_shown, shifted(0.0), 2, true).input.colour_rgb,
            a.input.colour_rgb);
}

}  // namespace
}  // namespace sarpd::console
