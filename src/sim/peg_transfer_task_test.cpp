#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/tool_geometry.hpp>
#include <sarpd/sim/peg_transfer_operator.hpp>
#include <sarpd/sim/peg_transfer_task.hpp>
#include <sarpd/sim/scene_state.hpp>
#include <sarpd/testing/errors.hpp>

namespace sarpd::sim {
namespace {

using study::ErrorKind;

constexpr double kOpen = 0.8;
constexpr double kClosed = 0.05;
constexpr TimeNs kFrame = 33'333'333;  // 30 Hz
constexpr std::size_t kA = 0;
constexpr std::size_t kB = 1;

const PegTransferLayout& layout() {
  static const PegTransferLayout L = defaultPegTransferSetup().layout;
  return L;
}

const Vec3& up() {
  return layout().up_cam;
}

/// A tool whose grasp point (grasp_depth along its jaws) is at p_grasp_cam, jaws straight down
/// into the board (tip frame = camera axes), with no volume: it grasps and releases, touches
/// nothing.
ToolContact toolAt(const Vec3& p_grasp_cam, double jaw) {
  ToolContact tool;
  tool.T_cam_tip.translation() = p_grasp_cam - PegTransferTaskOptions{}.grasp_depth * Vec3::UnitZ();
  tool.jaw = jaw;
  return tool;
}

/// A tool that is only a capsule, jaws open (it grasps nothing).
ToolContact probe(const Vec3& a_cam, const Vec3& b_cam, double radius) {
  ToolContact tool = toolAt(Vec3(0.0, 0.0, 0.05), kOpen);
  tool.capsules.push_back({a_cam, b_cam, radius});
  return tool;
}

ToolContact parked(std::size_t arm) {
  return toolAt(Vec3(arm == kA ? -0.06 : 0.06, 0.0, 0.07), kOpen);
}

Vec3 ringCentre(const PegTransferTask& task, std::size_t r) {
  return task.rings()[r].T_cam_ring.translation();
}

/// Drives a task at 30 Hz, collecting its events and notices.
struct Driver {
  PegTransferTask task{layout()};
  std::array<ToolContact, 2> tools{parked(kA), parked(kB)};
  TimeNs t = 0;
  std::vector<TaskEvent> events;
  std::vector<TaskNotice> notices;

  void step() {
    task.step(t, tools);
    for (const TaskEvent& e : task.takeEvents())
      events.push_back(e);
    for (const TaskNotice& n : task.takeNotices())
      notices.push_back(n);
    t += kFrame;
  }
  /// Steps for about `seconds` (one step at the start, one at the end).
  void stepFor(double seconds) {
    const auto n = static_cast<int>(std::llround(seconds * 1e9 / static_cast<double>(kFrame)));
    for (int i = 0; i <= n; ++i)
      step();
  }
  [[nodiscard]] long count(ErrorKind kind) const {
    return std::count_if(events.begin(), events.end(),
                         [kind](const TaskEvent& e) { return e.kind == kind; });
  }
  [[nodiscard]] long count(TaskNoticeKind kind) const {
    return std::count_if(notices.begin(), notices.end(),
                         [kind](const TaskNotice& n) { return n.kind == kind; });
  }

  /// Arm `arm` opens at `p`, then closes there.
  void graspAt(std::size_t arm, const Vec3& p) {
    tools[arm] = toolAt(p, kOpen);
    step();
    tools[arm] = toolAt(p, kClosed);
    step();
  }
  /// Arm `arm` grasps ring r on its rim (A on one side, B on the other).
  void graspRing(std::size_t arm, std::size_t r) {
    graspAt(arm, layout().graspPointCam(arm == kA ? PegArm::kA : PegArm::kB, ringCentre(task, r)));
  }
  /// Moves arm's tool (jaw unchanged) by d_cam.
  void move(std::size_t arm, const Vec3& d_cam) {
    tools[arm].T_cam_tip.translation() += d_cam;
    step();
  }
  void open(std::size_t arm) {
    tools[arm].jaw = kOpen;
    step();
  }
};

void expectNear(const Vec3& actual, const Vec3& expected, double tol = 1e-12) {
  EXPECT_LT((actual - expected).norm(), tol)
      << "actual " << actual.transpose() << ", expected " << expected.transpose();
}

TEST(PegTransferTask, StartsWithEveryRingOnItsStartPegAndEveryPegUpright) {
  const PegTransferTask task(layout());
  const SceneState scene = sceneStateForLayout(layout());
  ASSERT_EQ(task.rings().size(), 3u);
  ASSERT_EQ(task.pegs().size(), 6u);
  for (std::size_t r = 0; r < 3; ++r) {
    EXPECT_EQ(task.rings()[r].state, RingState::kOnPeg);
    EXPECT_EQ(task.rings()[r].peg, layout().ring_start_peg[r]);
    EXPECT_TRUE(task.rings()[r].T_cam_ring.isApprox(scene.T_cam_ring[r]));
  }
  for (std::size_t p = 0; p < 6; ++p) {
    EXPECT_EQ(task.pegs()[p].state, PegState::kUpright);
    EXPECT_TRUE(task.pegs()[p].T_cam_peg.isApprox(scene.T_cam_peg[p]));
  }
  EXPECT_FALSE(task.complete());
}

TEST(PegTransferTask, ClosingJawOnTheRimGraspsAndTheRingFollowsTheLift) {
  Driver d;
  const Vec3 start = ringCentre(d.task, 0);
  d.graspRing(kA, 0);
  const RingStatus& ring = d.task.rings()[0];
  EXPECT_EQ(ring.state, RingState::kHeld);
  EXPECT_EQ(ring.leader, kA);
  EXPECT_EQ(ring.holderCount(), 1u);
  EXPECT_EQ(d.count(TaskNoticeKind::kGrasp), 1);
  d.move(kA, 0.01 * up());
  expectNear(ringCentre(d.task, 0), start + 0.01 * up());
  EXPECT_EQ(d.task.rings()[0].peg, 0u);  // still around its peg, below the top
  d.move(kA, 0.012 * up() + Vec3(0.004, 0.0, 0.0));
  expectNear(ringCentre(d.task, 0), start + 0.022 * up() + Vec3(0.004, 0.0, 0.0));
  EXPECT_FALSE(d.task.rings()[0].peg.has_value());  // lifted clear of the top
  // The other rings did not move; nothing went wrong.
  expectNear(ringCentre(d.task, 1), layout().ring_start_cam[1]);
  EXPECT_TRUE(d.events.empty());
}

TEST(PegTransferTask, JawClosingAwayFromAnyRimGraspsNothing) {
  Driver d;
  // 3 mm outside the rim's centre line: beyond grasp_tolerance (2.5 mm).
  d.graspAt(kA, layout().graspPointCam(PegArm::kA, ringCentre(d.task, 0)) + Vec3(-0.003, 0.0, 0.0));
  EXPECT_EQ(d.task.rings()[0].state, RingState::kOnPeg);
  EXPECT_EQ(d.count(TaskNoticeKind::kGrasp), 0);
  // A jaw that is already closed at the first step grasps nothing either.
  Driver e;
  e.tools[kA] = toolAt(layout().graspPointCam(PegArm::kA, ringCentre(e.task, 0)), kClosed);
  e.step();
  e.step();
  EXPECT_EQ(e.task.rings()[0].state, RingState::kOnPeg);
}

TEST(PegTransferTask, HandOffBothHoldThenTheSecondKeepsIt) {
  Driver d;
  d.graspRing(kA, 0);
  d.move(kA, 0.025 * up());
  d.graspRing(kB, 0);
  const RingStatus& ring = d.task.rings()[0];
  EXPECT_EQ(ring.holderCount(), 2u);
  EXPECT_EQ(ring.leader, kA);
  // Both move together: the ring follows A.
  const Vec3 before = ringCentre(d.task, 0);
  d.tools[kB].T_cam_tip.translation() += Vec3(0.005, 0.0, 0.0);
  d.move(kA, Vec3(0.005, 0.0, 0.0));
  expectNear(ringCentre(d.task, 0), before + Vec3(0.005, 0.0, 0.0));
  d.open(kA);
  EXPECT_EQ(ring.holderCount(), 1u);
  EXPECT_EQ(ring.leader, kB);
  EXPECT_EQ(ring.state, RingState::kHeld);
  d.move(kA, Vec3(-0.02, 0.0, 0.0));  // A leaves: the ring does not follow
  d.move(kB, Vec3(0.0, -0.003, 0.0));
  expectNear(ringCentre(d.task, 0), before + Vec3(0.005, -0.003, 0.0));
  EXPECT_EQ(d.count(TaskNoticeKind::kRelease), 1);
  EXPECT_TRUE(d.events.empty());
}

/// Carries ring r from its start peg to its target with arm A (lift, over the target, lower to
/// 2 mm above the peg's top, open) and steps until it has come to rest.
void carryToTarget(Driver& d, std::size_t r) {
  d.graspRing(kA, r);
  d.move(kA, 0.025 * up());
  const Vec3 over_target = layout().pegs_cam[layout().ring_target_peg[r]] + 0.002 * up();
  d.move(kA, over_target - ringCentre(d.task, r));
  d.open(kA);
  d.move(kA, 0.02 * up());
  d.stepFor(0.5);
}

TEST(PegTransferTask, ReleasedOverTheTargetPegTheRingSlidesDownAndAllPlacedCompletes) {
  Driver d;
  for (std::size_t r = 0; r < 3; ++r) {
    carryToTarget(d, r);
    const RingStatus& ring = d.task.rings()[r];
    EXPECT_EQ(ring.state, RingState::kOnPeg) << "ring " << r;
    EXPECT_EQ(ring.peg, layout().ring_target_peg[r]);
    expectNear(ring.T_cam_ring.translation(), layout().ringTargetCam(r), 1e-12);
    EXPECT_TRUE(
        ring.T_cam_ring.linear().isApprox(sceneStateForLayout(layout()).T_cam_ring[r].linear()));
    EXPECT_EQ(d.task.complete(), r == 2) << "ring " << r;
  }
  EXPECT_EQ(d.count(TaskNoticeKind::kPlaced), 3);
  EXPECT_EQ(d.count(TaskNoticeKind::kCompleted), 1);
  EXPECT_TRUE(d.events.empty());
  d.stepFor(0.2);
  EXPECT_EQ(d.count(TaskNoticeKind::kCompleted), 1);  // once
}

TEST(PegTransferTask, ReleasedAwayFromPegsTheRingDropsToTheBoardOnce) {
  Driver d;
  d.graspRing(kA, 0);
  d.move(kA, 0.02 * up());
  d.move(kA, Vec3(0.0125, 0.0, 0.0));  // between pegs 0 and 1
  const Vec3 released = ringCentre(d.task, 0);
  d.open(kA);
  EXPECT_EQ(d.count(ErrorKind::kDropRing), 1);
  EXPECT_EQ(d.task.rings()[0].state, RingState::kFalling);
  d.move(kA, 0.02 * up());
  d.stepFor(0.5);
  EXPECT_EQ(d.count(ErrorKind::kDropRing), 1);
  EXPECT_EQ(d.events.size(), 1u);
  const RingStatus& ring = d.task.rings()[0];
  EXPECT_EQ(ring.state, RingState::kOnBoard);
  EXPECT_FALSE(ring.peg.has_value());
  // On the board, half its thickness above it, where it was let go.
  expectNear(ring.T_cam_ring.translation(), released - 0.02 * up(), 1e-12);
  // It can be picked up again.
  d.graspRing(kA, 0);
  EXPECT_EQ(d.task.rings()[0].state, RingState::kHeld);
}

/// Both arms hold ring 0 in the air; then B pulls away by `pull` for `seconds` and comes back.
Driver stretchHandoff(double pull, double seconds) {
  Driver d;
  d.graspRing(kA, 0);
  d.move(kA, 0.025 * up());
  d.graspRing(kB, 0);
  d.stepFor(0.2);
  d.tools[kB].T_cam_tip.translation() += Vec3(pull, 0.0, 0.0);
  d.stepFor(seconds);
  d.tools[kB].T_cam_tip.translation() -= Vec3(pull, 0.0, 0.0);
  d.stepFor(0.5);
  return d;
}

TEST(PegTransferTask, HandOffStretchOfHalfASecondCountsOnce) {
  const Driver d = stretchHandoff(0.003, 0.5);
  EXPECT_EQ(d.count(ErrorKind::kStretchHandoff), 1);
  EXPECT_EQ(d.count(ErrorKind::kStretchExtraSecond), 0);
  EXPECT_EQ(d.events.size(), 1u);
  EXPECT_EQ(d.task.rings()[0].holderCount(), 2u);
}

TEST(PegTransferTask, HandOffStretchOfTwoPointFourSecondsCountsOneFullExtraSecond) {
  const Driver d = stretchHandoff(0.003, 2.4);
  EXPECT_EQ(d.count(ErrorKind::kStretchHandoff), 1);
  EXPECT_EQ(d.count(ErrorKind::kStretchExtraSecond), 1);
  EXPECT_EQ(d.events.size(), 2u);
  // 3.1 s: two full extra seconds.
  const Driver e = stretchHandoff(0.003, 3.1);
  EXPECT_EQ(e.count(ErrorKind::kStretchExtraSecond), 2);
}

TEST(PegTransferTask, HandOffWithinTheStretchToleranceIsNoError) {
  const Driver d = stretchHandoff(0.001, 2.0);
  EXPECT_TRUE(d.events.empty());
}

TEST(PegTransferTask, HandOffPulledTooFarSlipsOutOfTheSecondGrasp) {
  Driver d = stretchHandoff(0.007, 0.1);
  EXPECT_EQ(d.count(ErrorKind::kStretchHandoff), 1);
  EXPECT_EQ(d.count(TaskNoticeKind::kSlip), 1);
  const RingStatus& ring = d.task.rings()[0];
  EXPECT_EQ(ring.holderCount(), 1u);
  EXPECT_EQ(ring.leader, kA);
  EXPECT_FALSE(ring.T_tip_ring[kB].has_value());
}

TEST(PegTransferTask, RingPulledAgainstItsPegStretchesThenMovesThenKnocksItDown) {
  Driver d;
  d.graspRing(kA, 0);  // on peg 0; A's rim point is on the -x side
  const double clearance = layout().ring_inner_radius - layout().peg_radius;  // 1.5 mm
  const Vec3 pull(-1.0, 0.0, 0.0);
  // 1 mm past the clearance (tolerance 0.5, move 2) for 2.4 s: one stretch and one full extra
  // second.
  d.move(kA, (clearance + 0.001) * pull);
  d.stepFor(2.4);
  EXPECT_EQ(d.count(ErrorKind::kStretchOnPeg), 1);
  EXPECT_EQ(d.count(ErrorKind::kStretchExtraSecond), 1);
  EXPECT_EQ(d.task.pegs()[0].state, PegState::kUpright);
  EXPECT_EQ(d.count(ErrorKind::kMovePeg), 0);
  // 3 mm past it: the peg moves (once), tilted 0.17 rad towards the pull about its base.
  d.move(kA, 0.002 * pull);
  d.stepFor(0.3);
  EXPECT_EQ(d.count(ErrorKind::kMovePeg), 1);
  const PegStatus& peg = d.task.pegs()[0];
  EXPECT_EQ(peg.state, PegState::kMoved);
  const Pose upright = sceneStateForLayout(layout()).T_cam_peg[0];
  expectNear(peg.T_cam_peg.translation(), upright.translation());
  const Vec3 axis = peg.T_cam_peg.linear().col(2);
  EXPECT_NEAR(std::acos(axis.dot(up())), 0.17, 1e-9);
  EXPECT_NEAR(axis.dot(pull), std::sin(0.17), 1e-9);
  // 6 mm past it: knocked down, lying on the board the way it was pulled; the ring stays held.
  d.move(kA, 0.003 * pull);
  EXPECT_EQ(d.count(ErrorKind::kKnockDownPeg), 1);
  EXPECT_EQ(peg.state, PegState::kKnockedDown);
  expectNear(peg.T_cam_peg.translation(), upright.translation() + layout().peg_radius * up());
  expectNear(peg.T_cam_peg.linear().col(2), pull);
  EXPECT_EQ(d.task.rings()[0].state, RingState::kHeld);
  EXPECT_FALSE(d.task.rings()[0].peg.has_value());
  d.stepFor(0.5);
  EXPECT_EQ(d.count(ErrorKind::kStretchOnPeg), 1);
  EXPECT_EQ(d.count(ErrorKind::kMovePeg), 1);
  EXPECT_EQ(d.count(ErrorKind::kKnockDownPeg), 1);
  EXPECT_EQ(d.events.size(), 4u);
}

TEST(PegTransferTask, LiftingARingStraightOffItsPegIsNoStretch) {
  Driver d;
  d.graspRing(kA, 0);
  for (int i = 0; i < 25; ++i)
    d.move(kA, 0.001 * up());
  EXPECT_TRUE(d.events.empty());
}

/// A vertical probe beside peg 1 (x = 0), from 1 mm above the board (its lowest point) to 2 mm
/// above the peg's top, its axis at `offset` from the peg's axis along -x.
ToolContact probeBesidePeg(double offset, double radius = 0.002) {
  const Vec3 base = layout().pegs_cam[1] - layout().peg_height * up();
  const Vec3 side(-offset, 0.0, 0.0);
  return probe(base + side + (radius + 0.001) * up(),
               base + side + (layout().peg_height + 0.002) * up(), radius);
}

TEST(PegTransferTask, TouchingAPegIsOneEventPerContactEpisode) {
  Driver d;
  const double touching = layout().peg_radius + 0.002 + 0.0001;  // 0.1 mm gap: in contact
  d.tools[kA] = probeBesidePeg(touching);
  d.stepFor(1.0);
  EXPECT_EQ(d.count(ErrorKind::kTouchPeg), 1);
  d.tools[kA] = probeBesidePeg(touching + 0.005);  // away for 0.1 s: the same episode
  d.stepFor(0.1);
  d.tools[kA] = probeBesidePeg(touching);
  d.stepFor(0.5);
  EXPECT_EQ(d.count(ErrorKind::kTouchPeg), 1);
  d.tools[kA] = probeBesidePeg(touching + 0.005);  // away for 0.5 s: a new episode
  d.stepFor(0.5);
  d.tools[kA] = probeBesidePeg(touching);
  d.stepFor(0.5);
  EXPECT_EQ(d.count(ErrorKind::kTouchPeg), 2);
  EXPECT_EQ(d.events.size(), 2u);
  for (const TaskEvent& e : d.events) {
    EXPECT_EQ(e.arm, kA);
    EXPECT_EQ(e.peg, 1u);
  }
  EXPECT_EQ(d.task.pegs()[1].state, PegState::kUpright);
  // Clear of the peg by more than touch_distance: nothing.
  Driver e;
  e.tools[kA] = probeBesidePeg(touching + 0.0005);
  e.stepFor(1.0);
  EXPECT_TRUE(e.events.empty());
}

TEST(PegTransferTask, PushingAPegHardMovesItThenKnocksItDown) {
  Driver d;
  // A shaft-sized probe, so that 5 mm deep still leaves its axis on the -x side of the peg's.
  const double r = 0.004;
  const double contact = layout().peg_radius + r;
  d.tools[kA] = probeBesidePeg(contact - 0.002, r);  // 2 mm deep: moves (> 1.5), not down (< 4)
  d.stepFor(1.0);
  EXPECT_EQ(d.count(ErrorKind::kTouchPeg), 1);
  EXPECT_EQ(d.count(ErrorKind::kMovePeg), 1);
  EXPECT_EQ(d.count(ErrorKind::kKnockDownPeg), 0);
  const Pose upright = sceneStateForLayout(layout()).T_cam_peg[1];
  EXPECT_EQ(d.task.pegs()[1].state, PegState::kMoved);
  // Pushed from -x: its top leans towards +x.
  EXPECT_NEAR(d.task.pegs()[1].T_cam_peg.linear().col(2).x(), std::sin(0.17), 1e-9);
  d.tools[kA] = probeBesidePeg(contact - 0.005, r);  // 5 mm deep: down
  d.stepFor(0.5);
  EXPECT_EQ(d.count(ErrorKind::kKnockDownPeg), 1);
  EXPECT_EQ(d.count(ErrorKind::kMovePeg), 1);
  EXPECT_EQ(d.count(ErrorKind::kTouchPeg), 1);
  EXPECT_EQ(d.events.size(), 3u);
  const PegStatus& peg = d.task.pegs()[1];
  EXPECT_EQ(peg.state, PegState::kKnockedDown);
  expectNear(peg.T_cam_peg.translation(), upright.translation() + layout().peg_radius * up());
  expectNear(peg.T_cam_peg.linear().col(2), Vec3::UnitX());
  EXPECT_NEAR(peg.T_cam_peg.linear().determinant(), 1.0, 1e-12);
  // The ring on peg 1 falls off onto the board: no drop error.
  EXPECT_EQ(d.task.rings()[1].state, RingState::kOnBoard);
  EXPECT_EQ(d.count(ErrorKind::kDropRing), 0);
}

TEST(PegTransferTask, TouchingTheBoardIsOneEventPerEpisodeAndOnlyOnTheBoard) {
  Driver d;
  const Vec3 on_board = layout().board_centre_cam + Vec3(-0.0125, 0.0, 0.0);
  const double r = 0.001;
  // The capsule's lowest point 0.2 mm above the surface: within ground_tolerance (0.3 mm).
  d.tools[kB] = probe(on_board + (r + 0.0002) * up(), on_board + 0.01 * up(), r);
  d.stepFor(1.0);
  EXPECT_EQ(d.count(ErrorKind::kTouchGround), 1);
  d.tools[kB] = probe(on_board + 0.005 * up(), on_board + 0.01 * up(), r);
  d.stepFor(0.5);
  d.tools[kB] = probe(on_board + (r - 0.001) * up(), on_board + 0.01 * up(), r);
  d.stepFor(0.2);
  EXPECT_EQ(d.count(ErrorKind::kTouchGround), 2);
  EXPECT_EQ(d.events.size(), 2u);
  EXPECT_EQ(d.events.back().arm, kB);
  // 1 mm above the surface: no contact; off the board (0.1 m to the side): none either.
  Driver e;
  e.tools[kB] = probe(on_board + (r + 0.001) * up(), on_board + 0.01 * up(), r);
  e.stepFor(0.5);
  const Vec3 off_board = on_board + Vec3(0.1, 0.0, 0.0);
  e.tools[kB] = probe(off_board - 0.002 * up(), off_board + 0.01 * up(), r);
  e.stepFor(0.5);
  EXPECT_TRUE(e.events.empty());
}

TEST(PegTransferTask, TheScriptedOperatorsPlanCompletesTheTaskWithoutErrors) {
  // The operator's planned tips and jaws (no tool volume: its grasps sit low on rings lying on
  // the board, where the real jaws' tips would reach into it) drive the rules on their own.
  const PegTransferOperator op(defaultPegTransferSetup());
  PegTransferTaskOptions grip_as_planned;
  grip_as_planned.grasp_depth = PegTransferOperatorOptions{}.grip_depth;
  PegTransferTask task(op.setup().layout, grip_as_planned);
  std::vector<TaskEvent> events;
  std::vector<TaskNotice> notices;
  for (TimeNs t = 0; t <= op.duration() + 500'000'000; t += kFrame) {
    std::array<ToolContact, 2> tools;
    for (std::size_t a = 0; a < 2; ++a) {
      const ToolState s = op.plannedTool(a == kA ? PegArm::kA : PegArm::kB, t);
      tools[a].T_cam_tip = s.T_cam_tip;
      tools[a].jaw = s.jaw;
    }
    task.step(t, tools);
    for (const TaskEvent& e : task.takeEvents())
      events.push_back(e);
    for (const TaskNotice& n : task.takeNotices())
      notices.push_back(n);
  }
  const auto count = [&](TaskNoticeKind kind) {
    return std::count_if(notices.begin(), notices.end(),
                         [kind](const TaskNotice& n) { return n.kind == kind; });
  };
  EXPECT_TRUE(events.empty()) << events.size() << " errors, the first of kind "
                              << study::index(events.front().kind);
  EXPECT_EQ(count(TaskNoticeKind::kGrasp), 6);
  EXPECT_EQ(count(TaskNoticeKind::kRelease), 6);
  EXPECT_EQ(count(TaskNoticeKind::kPlaced), 3);
  EXPECT_EQ(count(TaskNoticeKind::kCompleted), 1);
  EXPECT_TRUE(task.complete());
}

TEST(PegTransferTask, ToolContactFollowsTheFkFrames) {
  kinematics::PsmFk fk;
  for (Pose& T : fk.T_base_link)
    T = Pose::Identity();
  fk.jaw = 0.4;
  fk.p_jaw_1_tip_base = Vec3(0.0, 0.0, 0.0102);
  fk.p_jaw_2_tip_base = Vec3(0.0, 0.0, 0.0102);
  Pose T_cam_base = Pose::Identity();
  T_cam_base.translation() = Vec3(0.01, 0.02, 0.03);
  const ToolContact tool = toolContact(
      fk, T_cam_base, kinematics::parametricToolGeometry(kinematics::ParametricToolDims{}));
  EXPECT_EQ(tool.jaw, 0.4);
  expectNear(tool.T_cam_tip.translation(), T_cam_base.translation());
  ASSERT_EQ(tool.capsules.size(), 4u);
  expectNear(tool.capsules[0].a_cam, T_cam_base * Vec3(0.0, 0.0, -0.35));
  expectNear(tool.capsules[0].b_cam, T_cam_base.translation());
  EXPECT_EQ(tool.capsules[0].radius, 0.004);
  // The jaws end at the FK's jaw tips (offset half a jaw's thickness to their sides).
  EXPECT_NEAR((tool.capsules[2].b_cam - T_cam_base * fk.p_jaw_1_tip_base).norm(), 0.00065, 1e-9);
  EXPECT_NEAR((tool.capsules[3].b_cam - T_cam_base * fk.p_jaw_2_tip_base).norm(), 0.00065, 1e-9);
}

TEST(PegTransferTask, BadOptionsNameTheFieldAndStepsAreChecked) {
  const auto expectField = [](const auto& make, const std::string& text) {
    EXPECT_THAT(sarpd::testing::errorOf(make), ::testing::HasSubstr(text));
  };
  PegTransferTaskOptions o;
  o.jaw_open_threshold = o.jaw_close_threshold;
  expectField([&] { PegTransferTask(layout(), o); }, "PegTransferTaskOptions.jaw_open_threshold");
  o = {};
  o.handoff_slip_distance = 0.001;
  expectField([&] { PegTransferTask(layout(), o); },
              "PegTransferTaskOptions.handoff_slip_distance");
  o = {};
  o.peg_knock_penetration = 0.001;
  expectField([&] { PegTransferTask(layout(), o); },
              "PegTransferTaskOptions.peg_knock_penetration");
  o = {};
  o.fall_speed = 0.0;
  expectField([&] { PegTransferTask(layout(), o); }, "PegTransferTaskOptions.fall_speed");
  PegTransferTask task(layout());
  const std::array<ToolContact, 1> one{parked(kA)};
  EXPECT_THROW(task.step(0, one), Error);
  const std::array<ToolContact, 2> two{parked(kA), parked(kB)};
  task.step(kFrame, two);
  EXPECT_THROW(task.step(0, two), Error);
}

}  // namespace
}  // namespace sarpd::sim
