// The world's measurements (world_meter.hpp): the lag as the shift that best aligns the measured
// joints to the setpoints, the RMS tracking error, the kinematic tip error and the lens shift.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/sim/world_meter.hpp>

namespace sarpd::sim {
namespace {

constexpr TimeNs kFrame = 33'333'333;

/// A setpoint that moves every joint (a sine each, of its own phase), measured `lag_s` late.
JointSeries laggingSeries(double lag_s, int frames, double amplitude = 0.2) {
  JointSeries s;
  const auto at = [&](double t) {
    kinematics::PsmJoints q{};
    for (std::size_t j = 0; j < 6; ++j)
      q[j] = (j == 2 ? 0.1 : 1.0) * amplitude *
             std::sin(2.0 * std::numbers::pi * 0.4 * t + static_cast<double>(j));
    return q;
  };
  for (int i = 0; i < frames; ++i) {
    const double t = i * 1e-9 * static_cast<double>(kFrame);
    s.stamp.push_back(i * kFrame);
    s.setpoint.push_back(at(t));
    s.measured.push_back(at(t - lag_s));
  }
  return s;
}

TEST(WorldMeter, BestAligningShiftFindsTheLag) {
  for (const double lag : {0.0, 0.012, 0.037, 0.080}) {
    const std::optional<double> shift = bestAligningShift({laggingSeries(lag, 300)});
    ASSERT_TRUE(shift.has_value());
    EXPECT_NEAR(*shift, lag, 0.0015) << lag;
  }
  // Two arms share the shift.
  const std::optional<double> two =
      bestAligningShift({laggingSeries(0.045, 300), laggingSeries(0.045, 300, 0.05)});
  ASSERT_TRUE(two.has_value());
  EXPECT_NEAR(*two, 0.045, 0.0015);
}

TEST(WorldMeter, NoShiftWithoutEnoughSamplesOrMotion) {
  EXPECT_FALSE(bestAligningShift({laggingSeries(0.03, 5)}).has_value());
  EXPECT_FALSE(bestAligningShift({laggingSeries(0.03, 300, 0.0)}).has_value());
  EXPECT_FALSE(bestAligningShift({}).has_value());
}

WorldSetup oneArmWorld() {
  WorldSetup w;
  w.scenario = "peg-transfer";
  w.kind = WorldKind::kRealistic;
  ArmSetup arm;
  arm.name = "PSM1";
  arm.T_cam_base_true.translation() = Vec3(0.01, 0.0, 0.1);
  w.arms.push_back(arm);
  w.rig_calibrated = camera::readOpenCvStereoCalibration(davinciCalibrationFile(), 1e-3);
  w.rig = w.rig_calibrated;
  return w;
}

TEST(WorldMeter, MeasuresTrackingErrorTipErrorAndLensShift) {
  WorldSetup world = oneArmWorld();
  world.rig.left.K.fx *= 1.01;
  world.rig.left.K.fy *= 1.01;
  WorldMeter meter(world);
  const kinematics::Psm psm = world.arms[0].psm();
  const JointSeries series = laggingSeries(0.04, 200);
  for (std::size_t i = 0; i < series.stamp.size(); ++i) {
    RobotFrame f;
    f.stamp = series.stamp[i];
    f.q = {series.measured[i]};
    f.jaw = {0.0};
    f.q_setpoint = {series.setpoint[i]};
    // The true tip 1 mm off (along x in the camera) of where the nominal kinematics put it.
    const Vec3 p = world.arms[0].T_cam_base_true * psm.tipPose(series.measured[i]).translation();
    f.truth.p_tip_cam = {p + Vec3(0.001, 0.0, 0.0)};
    meter.observe(f);
  }
  const WorldInfo w = meter.summary(42);
  EXPECT_EQ(w.name, "realistic");
  EXPECT_EQ(w.seed, 42U);
  ASSERT_TRUE(w.slave_lag && w.kinematic_tip_error_rms && w.lens_reprojection_shift_px);
  EXPECT_NEAR(*w.slave_lag, 0.04, 0.0015);
  EXPECT_NEAR(*w.kinematic_tip_error_rms, 0.001, 1e-9);
  EXPECT_GT(*w.lens_reprojection_shift_px, 0.3);
  // The RMS of sin(x) - sin(x - phi) is sqrt(2) |sin(phi / 2)| times the amplitude.
  const double phi = 2.0 * std::numbers::pi * 0.4 * 0.04;
  ASSERT_TRUE(w.joint_tracking_error_rms && w.insertion_tracking_error_rms);
  EXPECT_NEAR(*w.joint_tracking_error_rms, 0.2 * std::sqrt(2.0) * std::sin(phi / 2), 0.002);
  EXPECT_NEAR(*w.insertion_tracking_error_rms, 0.02 * std::sqrt(2.0) * std::sin(phi / 2), 0.0005);
}

TEST(WorldMeter, NothingMeasuredWithoutSetpointsOrTruth) {
  WorldMeter meter(oneArmWorld());
  RobotFrame f;
  f.q = {kinematics::PsmJoints{}};
  f.jaw = {0.0};
  for (int i = 0; i < 50; ++i) {
    f.stamp = i * kFrame;
    meter.observe(f);
  }
  const WorldInfo w = meter.summary(1);
  EXPECT_FALSE(w.slave_lag.has_value());
  EXPECT_FALSE(w.joint_tracking_error_rms.has_value());
  EXPECT_FALSE(w.kinematic_tip_error_rms.has_value());
  EXPECT_FALSE(w.lens_reprojection_shift_px.has_value());
}

}  // namespace
}  // namespace sarpd::sim
