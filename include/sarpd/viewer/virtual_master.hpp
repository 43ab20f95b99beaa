#pragma once

// A person at a keyboard, mouse or gamepad as the master console (issue 9): the device's input,
// turned into actions, moves one virtual master per arm in the display frame (x right, y down,
// z into the scene: the camera's axes under sarpd's identity registration), and the virtual
// masters give the MasterSamples the dVRK-style teleop mapping (eq. 1-2) turns into slave
// targets. Rates, not positions: a key held moves the master at a speed, as a joystick would.
//
// Keyboard and mouse drive the selected arm; a gamepad drives both at once (left stick the
// first arm, right stick the second), so a hand-off can be done with both hands.

#include <array>
#include <bitset>
#include <cstddef>
#include <vector>

#include <sarpd/geometry/types.hpp>
#include <sarpd/teleop/messages.hpp>

namespace sarpd::viewer {

using teleop::TimeNs;

using geometry::Pose;
using geometry::Vec3;

/// What a key (or button) held does. Held actions move the selected arm while held.
enum class HeldAction : std::size_t {
  kLeft = 0,
  kRight,
  kUp,
  kDown,
  kIn,   ///< away from the camera (+z)
  kOut,  ///< towards the camera (-z)
  kPitchUp,
  kPitchDown,
  kYawLeft,
  kYawRight,
  kRollLeft,
  kRollRight,
  kClutch,  ///< the clutch pedal: every arm's master moves without its tool (eq. 1-2 re-engage)
  kCount
};
/// What a key press does once.
enum class PressAction { kToggleGrip, kNextArm, kSelectArm1, kSelectArm2 };

/// One gamepad's state (GLFW's standard mapping: axes in [-1, 1], triggers -1 released .. 1).
struct GamepadInput {
  std::array<float, 6> axes{};  ///< left x, left y, right x, right y, left trigger, right trigger
  std::array<bool, 15>
      buttons{};  ///< A, B, X, Y, LB, RB, back, start, guide, LS, RS, up, right, down, left
};

/// The devices' input for one update.
struct DeviceInput {
  std::bitset<static_cast<std::size_t>(HeldAction::kCount)> held;
  std::vector<PressAction> pressed;    ///< in the order pressed
  Vec3 mouse_drag_m = Vec3::Zero();    ///< master displacement from the mouse this update (display)
  std::vector<GamepadInput> gamepads;  ///< the first one is used

  void hold(HeldAction a) { held.set(static_cast<std::size_t>(a)); }
  [[nodiscard]] bool holds(HeldAction a) const { return held.test(static_cast<std::size_t>(a)); }
};

struct VirtualMasterOptions {
  double speed_m_s = 0.08;  ///< master speed at full deflection (x scale 0.2: 16 mm/s at the tool)
  double turn_rad_s = 0.8;  ///< master turn rate at full deflection
  /// Gripper angle when open (jaw = gripper: the mapping's 1:1). Under the jaw's range: opened
  /// wide (0.8 rad) across a rim, the inner jaw's end reaches into the peg inside the ring.
  double gripper_open_rad = 0.5;
  double gripper_closed_rad = 0.0;  ///< when closed on a ring
  double gripper_rate_rad_s = 3.0;  ///< how fast the gripper moves to its toggled state
  /// Each master stays within this of its home: 0.4 m of master is 80 mm at the tool, the board
  /// and the rest poses beside it without clutching (the clutch re-centres, as on a console).
  double workspace_radius_m = 0.4;
  float gamepad_dead_zone = 0.15F;  ///< stick deflections below this are zero
  /// Throws sarpd::Error::inOptions("VirtualMasterOptions", field, ...).
  void validate() const;
};

class VirtualMaster {
 public:
  /// One master per arm, starting at its home pose (the scenario's T_display_master_home) with
  /// the gripper open.
  VirtualMaster(VirtualMasterOptions options, std::vector<Pose> T_display_master_home);

  /// Integrates dt seconds of the devices' input.
  void update(const DeviceInput& input, double dt_s);

  /// Arm a's master as the console reads it at time t.
  [[nodiscard]] teleop::MasterSample sample(std::size_t arm, TimeNs t) const;

  [[nodiscard]] std::size_t armCount() const { return arms_.size(); }
  [[nodiscard]] std::size_t selectedArm() const { return selected_; }
  void selectArm(std::size_t arm);
  [[nodiscard]] bool gripClosed(std::size_t arm) const { return arms_.at(arm).grip_closed; }
  [[nodiscard]] const Pose& pose(std::size_t arm) const { return arms_.at(arm).T_display_master; }

 private:
  struct Arm {
    Pose T_display_master_home = Pose::Identity();
    Pose T_display_master = Pose::Identity();
    double gripper = 0.0;
    bool grip_closed = false;
    bool gamepad_trigger_down = false;  ///< the trigger was pressed at the last update
  };
  void move(Arm& arm, const Vec3& rate, const Vec3& turn_rate, double dt_s);

  VirtualMasterOptions options_;
  std::vector<Arm> arms_;
  std::size_t selected_ = 0;
  bool clutch_ = false;
};

}  // namespace sarpd::viewer
