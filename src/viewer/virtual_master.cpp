#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/so3.hpp>
#include <sarpd/viewer/virtual_master.hpp>

namespace sarpd::viewer {

namespace {

double axis(const DeviceInput& in, HeldAction minus, HeldAction plus) {
  return (in.holds(plus) ? 1.0 : 0.0) - (in.holds(minus) ? 1.0 : 0.0);
}

double stick(float value, float dead_zone) {
  if (std::abs(value) < dead_zone) return 0.0;
  // Rescaled so that the rate starts at 0 at the dead zone's edge, not with a jump.
  const double sign = value < 0.0F ? -1.0 : 1.0;
  return sign * (std::abs(static_cast<double>(value)) - dead_zone) / (1.0 - dead_zone);
}

// GLFW's standard gamepad layout (GLFW_GAMEPAD_AXIS_*, GLFW_GAMEPAD_BUTTON_*).
constexpr std::size_t kLeftX = 0, kLeftY = 1, kRightX = 2, kRightY = 3, kLeftTrigger = 4,
                      kRightTrigger = 5;
constexpr std::size_t kButtonA = 0, kButtonY = 3, kLeftBumper = 4, kDpadUp = 11, kDpadDown = 13;

}  // namespace

void VirtualMasterOptions::validate() const {
  const auto positive = [](double v, const char* field) {
    if (!std::isfinite(v) || v <= 0.0)
      throw Error::inOptions("VirtualMasterOptions", field,
                             fmt::format("must be finite and > 0, got {}", v));
  };
  positive(speed_m_s, "speed_m_s");
  positive(turn_rad_s, "turn_rad_s");
  positive(gripper_rate_rad_s, "gripper_rate_rad_s");
  positive(workspace_radius_m, "workspace_radius_m");
  if (!std::isfinite(gripper_open_rad) || !std::isfinite(gripper_closed_rad) ||
      gripper_open_rad <= gripper_closed_rad)
    throw Error::inOptions("VirtualMasterOptions", "gripper_open_rad",
                           fmt::format("must be finite and above gripper_closed_rad ({}), got {}",
                                       gripper_closed_rad, gripper_open_rad));
  if (!(gamepad_dead_zone >= 0.0F && gamepad_dead_zone < 1.0F))
    throw Error::inOptions("VirtualMasterOptions", "gamepad_dead_zone",
                           fmt::format("must be in [0, 1), got {}", gamepad_dead_zone));
}

VirtualMaster::VirtualMaster(VirtualMasterOptions options, std::vector<Pose> T_display_master_home)
    : options_(std::move(options)) {
  options_.validate();
  if (T_display_master_home.empty()) throw Error("VirtualMaster: no arm");
  for (const Pose& home : T_display_master_home)
    arms_.push_back({.T_display_master_home = home,
                     .T_display_master = home,
                     .gripper = options_.gripper_open_rad,
                     .grip_closed = false,
                     .gamepad_trigger_down = false});
}

void VirtualMaster::selectArm(std::size_t arm) {
  if (arm >= arms_.size())
    throw Error(fmt::format("VirtualMaster: no arm {} (there are {})", arm, arms_.size()));
  selected_ = arm;
}

void VirtualMaster::move(Arm& arm, const Vec3& rate, const Vec3& turn_rate, double dt_s) {
  Pose& T = arm.T_display_master;
  T.translation() += options_.speed_m_s * dt_s * rate;
  // The workspace: a ball about home, as a real master's links bound it.
  const Vec3 from_home = T.translation() - arm.T_display_master_home.translation();
  if (from_home.norm() > options_.workspace_radius_m)
    T.translation() = arm.T_display_master_home.translation() +
                      from_home.normalized() * options_.workspace_radius_m;
  // Turns about the display axes through the master's own origin (a wrist, not an orbit).
  const Vec3 omega = options_.turn_rad_s * dt_s * turn_rate;
  if (omega.squaredNorm() > 0.0) T.linear() = geometry::so3Exp(omega) * T.linear();
}

void VirtualMaster::update(const DeviceInput& in, double dt_s) {
  if (!std::isfinite(dt_s) || dt_s < 0.0)
    throw Error(fmt::format("VirtualMaster::update: dt must be finite and >= 0, got {}", dt_s));
  for (PressAction p : in.pressed) {
    switch (p) {
      case PressAction::kToggleGrip:
        arms_[selected_].grip_closed = !arms_[selected_].grip_closed;
        break;
      case PressAction::kNextArm:
        selected_ = (selected_ + 1) % arms_.size();
        break;
      case PressAction::kSelectArm1:
        selected_ = 0;
        break;
      case PressAction::kSelectArm2:
        selected_ = std::min<std::size_t>(1, arms_.size() - 1);
        break;
    }
  }
  clutch_ = in.holds(HeldAction::kClutch);

  // Keyboard and mouse: the selected arm.
  const Vec3 rate(axis(in, HeldAction::kLeft, HeldAction::kRight),
                  axis(in, HeldAction::kUp, HeldAction::kDown),
                  axis(in, HeldAction::kOut, HeldAction::kIn));
  const Vec3 turn(axis(in, HeldAction::kPitchDown, HeldAction::kPitchUp),
                  axis(in, HeldAction::kYawLeft, HeldAction::kYawRight),
                  axis(in, HeldAction::kRollLeft, HeldAction::kRollRight));
  Arm& selected = arms_[selected_];
  move(selected, rate, turn, dt_s);
  selected.T_display_master.translation() += in.mouse_drag_m;

  // A gamepad: both arms at once. Triggers toggle the grip on each press (so that a ring stays
  // held without keeping the trigger down); the left bumper is the clutch.
  if (!in.gamepads.empty()) {
    const GamepadInput& g = in.gamepads.front();
    const float dz = options_.gamepad_dead_zone;
    clutch_ = clutch_ || g.buttons[kLeftBumper];
    const std::array<Vec3, 2> pad_rate{
        Vec3(stick(g.axes[kLeftX], dz), stick(g.axes[kLeftY], dz),
             (g.buttons[kDpadDown] ? 1.0 : 0.0) - (g.buttons[kDpadUp] ? 1.0 : 0.0)),
        Vec3(stick(g.axes[kRightX], dz), stick(g.axes[kRightY], dz),
             (g.buttons[kButtonA] ? 1.0 : 0.0) - (g.buttons[kButtonY] ? 1.0 : 0.0))};
    const std::array<float, 2> trigger{g.axes[kLeftTrigger], g.axes[kRightTrigger]};
    for (std::size_t a = 0; a < std::min<std::size_t>(2, arms_.size()); ++a) {
      move(arms_[a], pad_rate[a], Vec3::Zero(), dt_s);
      const bool down = trigger[a] > 0.5F;
      if (down && !arms_[a].gamepad_trigger_down) arms_[a].grip_closed = !arms_[a].grip_closed;
      arms_[a].gamepad_trigger_down = down;
    }
  }

  // The gripper moves towards its toggled state at a finite rate, as a hand closes.
  for (Arm& arm : arms_) {
    const double goal = arm.grip_closed ? options_.gripper_closed_rad : options_.gripper_open_rad;
    const double step = options_.gripper_rate_rad_s * dt_s;
    arm.gripper += std::clamp(goal - arm.gripper, -step, step);
  }
}

teleop::MasterSample VirtualMaster::sample(std::size_t arm, TimeNs t) const {
  const Arm& a = arms_.at(arm);
  teleop::MasterSample s;
  s.stamp = t;
  s.T_display_master = a.T_display_master;
  s.gripper = a.gripper;
  s.clutch_pressed = clutch_;
  s.operator_present = true;
  return s;
}

}  // namespace sarpd::viewer
