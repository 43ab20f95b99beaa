#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include <gtest/gtest.h>

#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/render/gl_context.hpp>
#include <sarpd/study/trials_csv.hpp>
#include <sarpd/testing/files.hpp>
#include <sarpd/viewer/viewer_session.hpp>

namespace sarpd::viewer {
namespace {

ViewerOptions smallSession(double delay_s) {
  ViewerOptions o;
  o.delay_s = delay_s;
  o.tracking = false;  // the tracker's worker is not what these tests are about
  o.calibration = sarpd::davinciCalibrationFile();
  o.image_width = 180;
  o.image_height = 144;
  return o;
}

struct Moves {
  std::optional<double> press_s;      ///< when the key went down
  std::optional<double> predicted_s;  ///< the first displayed frame whose prediction had moved
  std::optional<double> shown_s;      ///< the first displayed frame whose (delayed) tool had moved
};

/// Steps the session every 5 ms from `from_s` for `seconds`, holding `key` from press_at_s for
/// 0.3 s, and finds when the selected arm's predicted and shown tips first moved 0.2 mm.
Moves pressAndWatch(ViewerSession& s, double from_s, double seconds, double press_at_s,
                    HeldAction key) {
  Moves m;
  std::optional<Vec3> predicted0;
  std::optional<Vec3> shown0;
  const std::size_t arm = s.master().selectedArm();
  for (double t = from_s; t <= from_s + seconds + 1e-9; t += 0.005) {
    DeviceInput in;
    if (t >= press_at_s && t < press_at_s + 0.3) {
      in.hold(key);
      if (!m.press_s) m.press_s = t;
    }
    const ViewerStep step = s.step(teleop::secondsToNs(t), in);
    if (!step.displayed) continue;
    const Vec3& p = step.p_tip_base_predicted.at(arm);
    const Vec3& q = step.p_tip_base_shown.at(arm);
    if (!predicted0) predicted0 = p;
    if (!shown0) shown0 = q;
    if (!m.predicted_s && (p - *predicted0).norm() > 2e-4) m.predicted_s = t;
    if (!m.shown_s && (q - *shown0).norm() > 2e-4) m.shown_s = t;
  }
  return m;
}

class ViewerSessionTest : public ::testing::Test {
 protected:
  render::GlContext context_{render::GlContextOptions{.width = 360, .height = 144}};
};

TEST_F(ViewerSessionTest, ThePredictionMovesAtOnceAndTheToolAfterTheRoundTrip) {
  ViewerSession s(smallSession(1.0));
  const Moves m = pressAndWatch(s, 0.0, 3.0, 1.2, HeldAction::kRight);
  ASSERT_TRUE(m.press_s && m.predicted_s && m.shown_s);
  // At once: the next displayed frame (30 Hz) after the first control tick with the key down.
  EXPECT_LT(*m.predicted_s - *m.press_s, 0.1);
  // The robot's tool moves d later: the same servo on the same targets, one round trip apart,
  // give or take a camera frame.
  EXPECT_NEAR(*m.shown_s - *m.predicted_s, 1.0, 1.0 / 30.0);
}

TEST_F(ViewerSessionTest, TheDelaySetLiveIsTheOneTheToolAnswersWith) {
  ViewerSession s(smallSession(1.0));
  (void)pressAndWatch(s, 0.0, 0.5, 10.0, HeldAction::kRight);  // runs 0.5 s, nothing pressed
  s.setDelay(0.4);
  EXPECT_DOUBLE_EQ(s.delayS(), 0.4);
  EXPECT_DOUBLE_EQ(s.console().options().delay_s, 0.4);
  const Moves m = pressAndWatch(s, 0.505, 2.5, 1.5, HeldAction::kDown);
  ASSERT_TRUE(m.press_s && m.predicted_s && m.shown_s);
  EXPECT_LT(*m.predicted_s - *m.press_s, 0.1);
  EXPECT_NEAR(*m.shown_s - *m.predicted_s, 0.4, 1.0 / 30.0);
  EXPECT_THROW(s.setDelay(-1.0), Error);
}

TEST_F(ViewerSessionTest, WithoutDelayTheToolAndThePredictionMoveTogether) {
  ViewerSession s(smallSession(0.0));
  const Moves m = pressAndWatch(s, 0.0, 2.0, 0.6, HeldAction::kLeft);
  ASSERT_TRUE(m.predicted_s && m.shown_s);
  EXPECT_NEAR(*m.shown_s - *m.predicted_s, 0.0, 1.0 / 30.0);
}

/// A pilot at the master that steers the selected arm's grasp point to goals by what the
/// predictive display shows (the prediction, through the true hand-eye: where the tool will be),
/// as a mouse drag; it sees the task's state (the rings) only through what the robot reports.
class Pilot {
 public:
  explicit Pilot(ViewerSession& s) : s_(s) {}

  /// Steps until the selected arm's predicted grasp point is within 0.3 mm of goal_cam; false
  /// after `timeout_s`.
  bool moveTo(const Vec3& goal_cam, double timeout_s = 4.0) {
    for (double waited = 0.0; waited < timeout_s; waited += kStep) {
      const Vec3 error = goal_cam - graspPoint(s_.master().selectedArm());
      if (error.norm() < 3e-4) return true;
      // The mapping scales master motion by 0.2 (identity registration: display = camera).
      DeviceInput in;
      // A fraction of the error per step: the servo follows the target with a lag, and a pilot
      // who jumps the whole error each step overshoots into a limit cycle.
      const double step_m = std::min(0.2 * error.norm(), kSlaveSpeed * kStep);
      in.mouse_drag_m = (step_m / 0.2) * error.normalized();
      advance(in);
    }
    return false;
  }
  /// Toggles the selected arm's grip, then steps until `done` holds; false after `timeout_s`.
  template <typename Done>
  bool toggleGripUntil(Done done, double timeout_s = 3.0) {
    DeviceInput in;
    in.pressed.push_back(PressAction::kToggleGrip);
    advance(in);
    return waitUntil(done, timeout_s);
  }
  template <typename Done>
  bool waitUntil(Done done, double timeout_s) {
    for (double waited = 0.0; waited < timeout_s; waited += kStep) {
      if (done()) return true;
      advance({});
    }
    return done();
  }
  /// Holds a turn key for `seconds`.
  void turn(HeldAction action, double seconds) {
    for (double held = 0.0; held < seconds; held += kStep) {
      DeviceInput in;
      in.hold(action);
      advance(in);
    }
  }
  void select(std::size_t arm) {
    DeviceInput in;
    in.pressed.push_back(arm == 0 ? PressAction::kSelectArm1 : PressAction::kSelectArm2);
    advance(in);
  }
  [[nodiscard]] Vec3 graspPoint(std::size_t arm) const {
    const Pose T_cam_tip =
        s_.world().arms[arm].T_cam_base_true * s_.console().prediction(arm).T_base_tip;
    return T_cam_tip * Vec3(0.0, 0.0, s_.task().options().grasp_depth);
  }
  void advance(const DeviceInput& in) {
    t_ += kStep;
    const ViewerStep step = s_.step(teleop::secondsToNs(t_), in);
    events.insert(events.end(), step.events.begin(), step.events.end());
  }

  std::vector<sim::TaskEvent> events;

 private:
  static constexpr double kStep = 0.01;
  static constexpr double kSlaveSpeed = 0.02;  ///< m/s of the grasp point, well within the servo's
  ViewerSession& s_;
  double t_ = 0.0;
};

TEST_F(ViewerSessionTest, APilotGraspsARingHandsItOffAndPlacesItOnItsTargetPeg) {
  ViewerSession s(smallSession(0.3));
  const sim::PegTransferLayout& L = s.task().layout();
  const std::size_t ring = 0;
  const Vec3 up = L.up_cam;
  const Vec3 start = s.task().rings()[ring].T_cam_ring.translation();
  const auto holders = [&] { return s.task().rings()[ring].holderCount(); };
  const auto heldBy = [&](std::size_t arm) {
    return s.task().rings()[ring].T_tip_ring.at(arm).has_value();
  };
  Pilot pilot(s);
  (void)pilot.waitUntil([] { return false; }, 0.5);  // the first frames come back

  // A careful pilot rolls each tool a quarter turn first, so that the jaws open along the rim
  // (tangentially) and neither reaches into the hole, where the peg is; and grasps the rim near
  // its top, so that the jaws' ends stay off the board.
  const double quarter_turn_s = 0.5 * std::numbers::pi / VirtualMasterOptions{}.turn_rad_s;
  const Vec3 rim_top = 0.002 * up;
  for (std::size_t arm : {1, 0}) {
    pilot.select(arm);
    pilot.turn(HeldAction::kRollRight, quarter_turn_s);
  }

  // Arm A: over the rim, down onto it, close, lift to the hand-off.
  ASSERT_TRUE(pilot.moveTo(L.graspPointCam(sim::PegArm::kA, start) + 0.006 * up));
  ASSERT_TRUE(pilot.moveTo(L.graspPointCam(sim::PegArm::kA, start) + rim_top));
  ASSERT_TRUE(pilot.toggleGripUntil([&] { return heldBy(0); }));
  ASSERT_TRUE(pilot.moveTo(L.graspPointCam(sim::PegArm::kA, start) + 0.025 * up));
  ASSERT_TRUE(pilot.moveTo(L.graspPointCam(sim::PegArm::kA, L.handoff_cam)));
  (void)pilot.waitUntil([] { return false; }, 0.5);  // the robot catches up
  EXPECT_EQ(s.task().rings()[ring].state, sim::RingState::kHeld);

  // Arm B: to the opposite rim point where the ring now is, close: both hold it; A lets go.
  const Vec3 at_handoff = s.task().rings()[ring].T_cam_ring.translation();
  pilot.select(1);
  // Up first, clear of the pegs' tops, as a careful pilot travels.
  ASSERT_TRUE(pilot.moveTo(pilot.graspPoint(1) + 0.012 * up));
  ASSERT_TRUE(pilot.moveTo(L.graspPointCam(sim::PegArm::kB, at_handoff) + 0.006 * up));
  ASSERT_TRUE(pilot.moveTo(L.graspPointCam(sim::PegArm::kB, at_handoff)));
  ASSERT_TRUE(pilot.toggleGripUntil([&] { return holders() == 2; }));
  pilot.select(0);
  ASSERT_TRUE(pilot.toggleGripUntil([&] { return !heldBy(0) && heldBy(1); }));
  ASSERT_TRUE(pilot.moveTo(pilot.graspPoint(0) + 0.01 * up));

  // Arm B: over the target peg, down until the ring's hole is around its top, open: it slides
  // down onto the peg.
  pilot.select(1);
  const Vec3 target = L.ringTargetCam(ring);
  const Vec3 above_peg = target + (L.peg_height + 0.006) * up;
  const Vec3 over_top = target + (L.peg_height + 0.001) * up;
  // Where B's grasp point is relative to the ring's centre, as it holds it now.
  const Vec3 grasp_from_centre =
      pilot.graspPoint(1) - s.task().rings()[ring].T_cam_ring.translation();
  ASSERT_TRUE(pilot.moveTo(above_peg + grasp_from_centre));
  ASSERT_TRUE(pilot.moveTo(over_top + grasp_from_centre));
  ASSERT_TRUE(pilot.toggleGripUntil(
      [&] { return s.task().rings()[ring].state == sim::RingState::kOnPeg; }));
  EXPECT_EQ(s.task().rings()[ring].peg, L.ring_target_peg[ring]);
  EXPECT_FALSE(s.task().complete());  // two rings to go
  // A careful pilot makes no error of Table I.
  for (const sim::TaskEvent& e : pilot.events)
    ADD_FAILURE() << "task error " << study::name(e.kind) << " at " << teleop::nsToSeconds(e.stamp)
                  << " s, arm " << e.arm.value_or(9) << ", peg " << e.peg.value_or(9);
}

TEST_F(ViewerSessionTest, ACarelessGraspsErrorsAreCountedInTheRunningTrialAndSaved) {
  ViewerOptions o = smallSession(0.3);
  o.trials_csv = sarpd::testing::testDirectory() / "trials.csv";
  ViewerSession s(o);
  const sim::PegTransferLayout& L = s.task().layout();
  const Vec3 start = s.task().rings()[0].T_cam_ring.translation();
  Pilot pilot(s);
  s.trials().start(0, "P07", "sarpd-d0.3", false);
  // No quarter turn, and down to the rim's middle: the inner jaw reaches into the hole and the
  // jaws' ends into the board.
  pilot.select(0);
  ASSERT_TRUE(pilot.moveTo(L.graspPointCam(sim::PegArm::kA, start) + 0.006 * L.up_cam));
  ASSERT_TRUE(pilot.moveTo(L.graspPointCam(sim::PegArm::kA, start)));
  (void)pilot.waitUntil([] { return false; }, 0.6);  // the robot gets there d/2 later
  const auto count = [&](study::ErrorKind kind) {
    return std::count_if(pilot.events.begin(), pilot.events.end(),
                         [kind](const sim::TaskEvent& e) { return e.kind == kind; });
  };
  ASSERT_GE(count(study::ErrorKind::kTouchGround), 1);
  const std::optional<study::Trial> trial = s.trials().stop(teleop::secondsToNs(20.0));
  ASSERT_TRUE(trial);
  for (study::ErrorKind kind : study::kAllErrorKinds)
    EXPECT_EQ(trial->errors[study::index(kind)], count(kind)) << study::name(kind);
  EXPECT_GE(study::weightedError(*trial), 2);
  const std::vector<study::Trial> saved = study::readTrialsCsv(o.trials_csv);
  ASSERT_EQ(saved.size(), 1u);
  EXPECT_EQ(saved[0].errors, trial->errors);
  EXPECT_EQ(saved[0].condition, "sarpd-d0.3");
}

TEST_F(ViewerSessionTest, TimeMayNotGoBack) {
  ViewerSession s(smallSession(1.0));
  (void)s.step(teleop::secondsToNs(0.1), {});
  EXPECT_THROW((void)s.step(teleop::secondsToNs(0.05), {}), Error);
}

}  // namespace
}  // namespace sarpd::viewer
