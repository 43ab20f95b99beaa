#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/viewer/virtual_master.hpp>

namespace sarpd::viewer {
namespace {

std::vector<Pose> twoHomes() {
  Pose a = Pose::Identity();
  a.translation() = Vec3(-0.05, 0.0, 0.3);
  Pose b = Pose::Identity();
  b.translation() = Vec3(0.05, 0.0, 0.3);
  return {a, b};
}

DeviceInput holding(HeldAction action) {
  DeviceInput in;
  in.hold(action);
  return in;
}

TEST(VirtualMaster, HeldKeyMovesTheSelectedArmAtItsSpeedAlongTheDisplayAxis) {
  VirtualMasterOptions o;
  o.speed_m_s = 0.1;
  VirtualMaster m(o, twoHomes());
  m.update(holding(HeldAction::kRight), 0.5);
  EXPECT_NEAR(m.pose(0).translation().x(), -0.05 + 0.05, 1e-12);
  EXPECT_NEAR(m.pose(1).translation().x(), 0.05, 1e-12);  // not selected: still
  m.update(holding(HeldAction::kDown), 0.2);              // display y points down
  EXPECT_NEAR(m.pose(0).translation().y(), 0.02, 1e-12);
  m.update(holding(HeldAction::kOut), 0.1);  // towards the camera: -z
  EXPECT_NEAR(m.pose(0).translation().z(), 0.3 - 0.01, 1e-12);
  // Opposite keys cancel.
  DeviceInput both = holding(HeldAction::kLeft);
  both.hold(HeldAction::kRight);
  const Vec3 before = m.pose(0).translation();
  m.update(both, 1.0);
  EXPECT_TRUE(m.pose(0).translation().isApprox(before, 1e-15));
}

TEST(VirtualMaster, TurnsAboutTheDisplayAxesThroughItsOwnOrigin) {
  VirtualMasterOptions o;
  o.turn_rad_s = 1.0;
  VirtualMaster m(o, twoHomes());
  m.update(holding(HeldAction::kRollRight), 0.25);
  const Eigen::AngleAxisd aa(m.pose(0).linear());
  EXPECT_NEAR(aa.angle(), 0.25, 1e-12);
  EXPECT_TRUE(aa.axis().isApprox(Vec3::UnitZ(), 1e-9));
  EXPECT_TRUE(m.pose(0).translation().isApprox(twoHomes()[0].translation(), 1e-15));
}

TEST(VirtualMaster, StaysInItsWorkspace) {
  VirtualMasterOptions o;
  o.speed_m_s = 1.0;
  o.workspace_radius_m = 0.1;
  VirtualMaster m(o, twoHomes());
  m.update(holding(HeldAction::kRight), 5.0);
  EXPECT_NEAR((m.pose(0).translation() - twoHomes()[0].translation()).norm(), 0.1, 1e-12);
}

TEST(VirtualMaster, GripTogglesAndMovesAtItsRate) {
  VirtualMasterOptions o;
  o.gripper_open_rad = 0.8;
  o.gripper_closed_rad = 0.0;
  o.gripper_rate_rad_s = 2.0;
  VirtualMaster m(o, twoHomes());
  EXPECT_DOUBLE_EQ(m.sample(0, 0).gripper, 0.8);
  DeviceInput toggle;
  toggle.pressed.push_back(PressAction::kToggleGrip);
  m.update(toggle, 0.1);
  EXPECT_TRUE(m.gripClosed(0));
  EXPECT_NEAR(m.sample(0, 0).gripper, 0.6, 1e-12);
  m.update({}, 1.0);
  EXPECT_NEAR(m.sample(0, 0).gripper, 0.0, 1e-12);
  // Switching arms keeps the first one's grip: a ring stays held while the other arm moves.
  DeviceInput next;
  next.pressed.push_back(PressAction::kNextArm);
  m.update(next, 0.0);
  EXPECT_EQ(m.selectedArm(), 1u);
  m.update(holding(HeldAction::kLeft), 0.5);
  EXPECT_TRUE(m.gripClosed(0));
  EXPECT_FALSE(m.gripClosed(1));
  EXPECT_NEAR(m.sample(0, 0).gripper, 0.0, 1e-12);
}

TEST(VirtualMaster, ClutchIsInEverySampleWhileHeld) {
  VirtualMaster m({}, twoHomes());
  m.update(holding(HeldAction::kClutch), 0.01);
  EXPECT_TRUE(m.sample(0, 5).clutch_pressed);
  EXPECT_TRUE(m.sample(1, 5).clutch_pressed);
  EXPECT_EQ(m.sample(1, 5).stamp, 5);
  m.update({}, 0.01);
  EXPECT_FALSE(m.sample(0, 6).clutch_pressed);
}

TEST(VirtualMaster, GamepadDrivesBothArmsWithADeadZone) {
  VirtualMasterOptions o;
  o.speed_m_s = 0.1;
  o.gamepad_dead_zone = 0.2F;
  VirtualMaster m(o, twoHomes());
  GamepadInput g;
  g.axes[0] = 0.6F;   // left stick x: arm 1 right, (0.6 - 0.2) / 0.8 = half speed
  g.axes[3] = -0.1F;  // right stick y inside the dead zone
  g.axes[2] = -1.0F;  // right stick x: arm 2 full left
  g.axes[5] = 1.0F;   // right trigger: arm 2's grip
  DeviceInput in;
  in.gamepads.push_back(g);
  m.update(in, 1.0);
  EXPECT_NEAR(m.pose(0).translation().x(), -0.05 + 0.05, 1e-7);  // float axes
  EXPECT_NEAR(m.pose(1).translation().x(), 0.05 - 0.1, 1e-7);
  EXPECT_NEAR(m.pose(1).translation().y(), 0.0, 1e-15);
  EXPECT_FALSE(m.gripClosed(0));
  EXPECT_TRUE(m.gripClosed(1));
  m.update(in, 0.1);  // the trigger still down: no second toggle
  EXPECT_TRUE(m.gripClosed(1));
}

TEST(VirtualMaster, OptionsNameTheBadField) {
  VirtualMasterOptions o;
  o.speed_m_s = 0.0;
  try {
    VirtualMaster m(o, twoHomes());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("VirtualMasterOptions.speed_m_s"), std::string::npos);
  }
  VirtualMasterOptions g;
  g.gripper_closed_rad = 1.0;
  EXPECT_THROW(g.validate(), Error);
  EXPECT_THROW(VirtualMaster({}, {}), Error);
  VirtualMaster m({}, twoHomes());
  EXPECT_THROW(m.selectArm(2), Error);
  EXPECT_THROW(m.update({}, -1.0), Error);
}

}  // namespace
}  // namespace sarpd::viewer
