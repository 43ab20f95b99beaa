#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/ik.hpp>
#include <sarpd/sim/peg_transfer_operator.hpp>
#include <sarpd/teleop/teleop_mapping.hpp>

namespace sarpd::sim {
namespace {

using teleop::MasterSample;

const PegTransferOperator& defaultOperator() {
  static const PegTransferOperator op(defaultPegTransferSetup());
  return op;
}

double rotationBetween(const Mat3& A, const Mat3& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

TEST(PegTransferOperator, DefaultTaskTakesAboutThirtySecondsWithSeveralClutches) {
  const PegTransferOperator& op = defaultOperator();
  const double seconds = teleop::nsToSeconds(op.duration());
  std::cout << "default peg transfer: " << seconds << " s, " << op.clutches().size()
            << " clutches, " << op.events().size() << " grasp/release events\n";
  EXPECT_GT(seconds, 25.0);
  EXPECT_LT(seconds, 35.0);
  EXPECT_GE(op.clutches().size(), 3u);
}

TEST(PegTransferOperator, MastersMoveContinuouslyWithinTheirWorkspace) {
  const PegTransferOperator& op = defaultOperator();
  const double half = op.options().master_workspace_half_extent;
  for (const PegArm arm : {PegArm::kA, PegArm::kB}) {
    const std::vector<MasterSample> s = op.samples(arm);
    ASSERT_GT(s.size(), 2500u);
    const Vec3 home = op.setup().arm(arm).T_display_master_home.translation();
    double worst_step = 0.0, worst_turn = 0.0, worst_gripper = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const Vec3 p = s[i].T_display_master.translation();
      EXPECT_LE((p - home).cwiseAbs().maxCoeff(), half + 1e-9) << "sample " << i;
      if (i == 0) continue;
      EXPECT_EQ(s[i].stamp - s[i - 1].stamp, 10'000'000);
      worst_step = std::max(worst_step, (p - s[i - 1].T_display_master.translation()).norm());
      worst_turn = std::max(worst_turn, rotationBetween(s[i - 1].T_display_master.linear(),
                                                        s[i].T_display_master.linear()));
      worst_gripper = std::max(worst_gripper, std::abs(s[i].gripper - s[i - 1].gripper));
    }
    // A hand at 1 m/s moves 10 mm in 10 ms; the script stays well below that.
    EXPECT_LT(worst_step, 0.01);
    EXPECT_LT(worst_turn, 0.02);
    EXPECT_LT(worst_gripper, 0.05);
    std::cout << "arm " << index(arm) << ": largest master step per 10 ms " << worst_step * 1e3
              << " mm, " << worst_turn << " rad, gripper " << worst_gripper << " rad\n";
  }
}

struct PlannedTrack {
  std::vector<TimeNs> t;
  std::vector<Vec3> grip;
  std::vector<double> jaw;
};

PlannedTrack track(const PegTransferOperator& op, PegArm arm) {
  PlannedTrack out;
  const double depth = op.options().grip_depth;
  for (TimeNs t = 0; t <= op.duration(); t += 10'000'000) {
    const ToolState s = op.plannedTool(arm, t);
    out.t.push_back(t);
    out.grip.push_back(s.T_cam_tip * Vec3(0.0, 0.0, depth));  // along the jaws (z_tip)
    out.jaw.push_back(s.jaw);
  }
  return out;
}

/// The first sample indices after `from` at which the jaw, staying within `tol` of `point` the
/// whole time, goes from open (>= jaw_open - 0.05) to closed (<= jaw_closed + 0.05), or the
/// reverse when `closing` is false: {the last sample in the old state, the first in the new}.
std::optional<std::pair<std::size_t, std::size_t>> jawChangeAt(const PlannedTrack& tr,
                                                               const Vec3& point, bool closing,
                                                               std::size_t from, double open,
                                                               double closed, double tol = 1e-3) {
  std::optional<std::size_t> armed;
  for (std::size_t i = from; i < tr.t.size(); ++i) {
    if ((tr.grip[i] - point).norm() > tol) {
      armed.reset();
      continue;
    }
    const bool is_open = tr.jaw[i] >= open - 0.05;
    const bool is_closed = tr.jaw[i] <= closed + 0.05;
    if (closing ? is_open : is_closed) armed = i;
    if (armed && (closing ? is_closed : is_open)) return std::pair{*armed, i};
  }
  return std::nullopt;
}

TEST(PegTransferOperator, EveryRingIsGraspedHandedOverAndPlaced) {
  const PegTransferOperator& op = defaultOperator();
  const PegTransferLayout& L = op.setup().layout;
  const double open = op.options().jaw_open;
  const double closed = op.options().jaw_closed;
  const PlannedTrack A = track(op, PegArm::kA);
  const PlannedTrack B = track(op, PegArm::kB);
  // The points, from the layout by hand: the rim's centre line, on A's side (grasp_direction)
  // or B's (the opposite); the target ring centre sits on its peg as it sat on the start peg.
  const double r = 0.5 * (L.ring_inner_radius + L.ring_outer_radius);
  const Vec3 e = L.grasp_direction_cam;
  std::size_t at = 0;
  for (std::size_t ring = 0; ring < L.ring_start_cam.size(); ++ring) {
    SCOPED_TRACE(ring);
    const Vec3 target = L.pegs_cam[L.ring_target_peg[ring]] +
                        (L.ring_start_cam[ring] - L.pegs_cam[L.ring_start_peg[ring]]);
    const auto a_grasp = jawChangeAt(A, L.ring_start_cam[ring] + r * e, true, at, open, closed);
    ASSERT_TRUE(a_grasp) << "A never closes on the ring at its start";
    const auto b_grasp = jawChangeAt(B, L.handoff_cam - r * e, true, a_grasp->second, open, closed);
    ASSERT_TRUE(b_grasp) << "B never closes on the ring at the hand-off";
    const auto a_release =
        jawChangeAt(A, L.handoff_cam + r * e, false, b_grasp->second, open, closed);
    ASSERT_TRUE(a_release) << "A never lets go at the hand-off";
    const auto b_place = jawChangeAt(B, target - r * e, false, a_release->second, open, closed);
    ASSERT_TRUE(b_place) << "B never lets go on the target peg";
    // The ring is held all the way: A from its grasp until B holds it, B until the place.
    for (std::size_t i = a_grasp->second; i <= a_release->first; ++i)
      ASSERT_LE(A.jaw[i], closed + 0.05) << i;
    for (std::size_t i = b_grasp->second; i <= b_place->first; ++i)
      ASSERT_LE(B.jaw[i], closed + 0.05) << i;
    // Lifted off the start peg: the grip point rises above the peg top on the way.
    double highest = -1.0;
    for (std::size_t i = a_grasp->second; i < b_grasp->first; ++i)
      highest = std::max(highest, (A.grip[i] - L.pegs_cam[L.ring_start_peg[ring]]).dot(L.up_cam));
    EXPECT_GT(highest, 0.5 * L.ring_thickness);
    at = b_place->second;
  }
  EXPECT_EQ(op.events().size(), 4 * L.ring_start_cam.size());
}

TEST(PegTransferOperator, MappedTargetsFollowThePlanHoldWhileClutchedAndAreReachable) {
  const PegTransferOperator& op = defaultOperator();
  std::size_t ik_calls = 0;
  for (const PegArm arm : {PegArm::kA, PegArm::kB}) {
    SCOPED_TRACE(index(arm));
    const PegTransferArm& config = op.setup().arm(arm);
    const kinematics::Psm psm(kinematics::builtinArm(config.arm_model),
                              kinematics::builtinTool(config.tool_model));
    teleop::TeleopMapping mapping(config.mapping, op.initialTarget(arm));
    std::optional<teleop::SlaveTarget> held;
    std::size_t clutches = 0;
    bool was_clutched = false;
    double worst_follow = 0.0, worst_margin = 1e9;
    std::size_t worst_joint = 0;
    kinematics::PsmJoints seed{};
    bool have_seed = false;
    for (const MasterSample& s : op.samples(arm)) {
      const teleop::MappingStatus status = mapping.update(s);
      ASSERT_FALSE(teleop::isRejected(status));
      const teleop::SlaveTarget& target = mapping.target();
      const bool clutched = status == teleop::MappingStatus::kClutched;
      if (clutched && !was_clutched) {
        ++clutches;
        held = target;
      }
      if (clutched) {
        // The slave target holds exactly while the pedal is down.
        EXPECT_TRUE(target.T_base_tip.isApprox(held->T_base_tip, 1e-15)) << s.stamp;
        EXPECT_EQ(target.jaw, held->jaw);
      }
      was_clutched = clutched;
      // Through the mapping the master samples reproduce the planned tip (via the calibrated
      // hand-eye): the operator inverted eq. 1-2 correctly.
      const Pose planned = config.T_cam_base.inverse() * op.plannedTool(arm, s.stamp).T_cam_tip;
      worst_follow =
          std::max(worst_follow, (planned.translation() - target.T_base_tip.translation()).norm() +
                                     rotationBetween(planned.linear(), target.T_base_tip.linear()));
      const kinematics::IkResult r = have_seed ? kinematics::ik(psm, target.T_base_tip, seed)
                                               : kinematics::ik(psm, target.T_base_tip, {});
      ++ik_calls;
      ASSERT_EQ(r.status, kinematics::IkStatus::kOk)
          << "t = " << s.stamp << " position error " << r.position_error_m;
      seed = r.q;
      have_seed = true;
      for (std::size_t j = 0; j < 6; ++j) {
        const double margin =
            std::min(r.q[j] - psm.lowerLimits()[j], psm.upperLimits()[j] - r.q[j]);
        if (margin < worst_margin) {
          worst_margin = margin;
          worst_joint = j + 1;
        }
      }
    }
    EXPECT_GE(clutches, 3u);
    EXPECT_EQ(clutches, op.clutches().size());
    EXPECT_LT(worst_follow, 1e-9);
    std::cout << config.name << ": " << clutches << " clutches, mapped target vs plan "
              << worst_follow << ", smallest joint-limit margin " << worst_margin << " (joint "
              << worst_joint << ")\n";
  }
  EXPECT_GT(ik_calls, 5000u);
}

TEST(PegTransferOperator, SameSeedSameSamplesOtherSeedSlightlyDifferent) {
  const PegTransferOperator a(defaultPegTransferSetup(), {});
  const PegTransferOperator b(defaultPegTransferSetup(), {});
  PegTransferOperatorOptions other;
  other.seed = 2;
  const PegTransferOperator c(defaultPegTransferSetup(), other);
  ASSERT_EQ(a.duration(), b.duration());
  for (const PegArm arm : {PegArm::kA, PegArm::kB}) {
    const auto sa = a.samples(arm);
    const auto sb = b.samples(arm);
    ASSERT_EQ(sa.size(), sb.size());
    for (std::size_t i = 0; i < sa.size(); ++i) {
      ASSERT_EQ(sa[i].T_display_master.matrix(), sb[i].T_display_master.matrix()) << i;
      ASSERT_EQ(sa[i].gripper, sb[i].gripper);
      ASSERT_EQ(sa[i].clutch_pressed, sb[i].clutch_pressed);
    }
  }
  // Another seed: the same task (same events in the same order, grip points within 1.5 mm,
  // times within 10 %), but not the same numbers.
  EXPECT_NE(a.duration(), c.duration());
  EXPECT_NEAR(teleop::nsToSeconds(c.duration()), teleop::nsToSeconds(a.duration()),
              0.1 * teleop::nsToSeconds(a.duration()));
  ASSERT_EQ(a.events().size(), c.events().size());
  double largest = 0.0;
  for (std::size_t i = 0; i < a.events().size(); ++i) {
    EXPECT_EQ(a.events()[i].kind, c.events()[i].kind);
    EXPECT_EQ(a.events()[i].arm, c.events()[i].arm);
    EXPECT_EQ(a.events()[i].ring, c.events()[i].ring);
    const double d = (a.events()[i].p_grip_cam - c.events()[i].p_grip_cam).norm();
    EXPECT_LT(d, 1.5e-3);
    largest = std::max(largest, d);
  }
  EXPECT_GT(largest, 1e-5);
}

TEST(PegTransferOperator, NoVariationIsTheNominalScriptForEverySeed) {
  PegTransferOperatorOptions o1;
  o1.variation = 0.0;
  PegTransferOperatorOptions o2 = o1;
  o2.seed = 12345;
  const PegTransferOperator a(defaultPegTransferSetup(), o1);
  const PegTransferOperator b(defaultPegTransferSetup(), o2);
  ASSERT_EQ(a.duration(), b.duration());
  for (TimeNs t = 0; t <= a.duration(); t += 37'000'000)
    ASSERT_EQ(a.sample(PegArm::kA, t).T_display_master.matrix(),
              b.sample(PegArm::kA, t).T_display_master.matrix());
  // Nominal grip points sit exactly on the layout's points.
  const PegTransferLayout& L = a.setup().layout;
  EXPECT_LT((a.events()[0].p_grip_cam - L.graspPointCam(PegArm::kA, L.ring_start_cam[0])).norm(),
            1e-12);

  // Twice the speed: the same script in half the time.
  PegTransferOperatorOptions fast = o1;
  fast.speed = 2.0;
  const PegTransferOperator f(defaultPegTransferSetup(), fast);
  EXPECT_EQ(f.clutches().size(), a.clutches().size());
  EXPECT_NEAR(static_cast<double>(f.duration()), 0.5 * static_cast<double>(a.duration()), 1e3);
}

TEST(PegTransferOperator, BadOptionsAndLayoutsNameTheField) {
  const auto expectField = [](const auto& make, const std::string& text) {
    try {
      make();
      ADD_FAILURE() << "no error, expected " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  PegTransferOperatorOptions o;
  o.speed = 0.0;
  expectField([&] { PegTransferOperator(defaultPegTransferSetup(), o); },
              "PegTransferOperatorOptions.speed");
  o = {};
  o.sample_rate_hz = 50.0;
  expectField([&] { PegTransferOperator(defaultPegTransferSetup(), o); },
              "PegTransferOperatorOptions.sample_rate_hz");
  o = {};
  o.jaw_open = o.jaw_closed;
  expectField([&] { PegTransferOperator(defaultPegTransferSetup(), o); },
              "PegTransferOperatorOptions.jaw_open");
  PegTransferSetup s = defaultPegTransferSetup();
  s.layout.ring_target_peg[1] = 17;
  expectField([&] { PegTransferOperator(s, {}); }, "PegTransferLayout.ring_target_peg[1]");
  s = defaultPegTransferSetup();
  s.arms[1].mapping.R_base_cam = Mat3::Identity();
  expectField([&] { PegTransferOperator(s, {}); }, "PegTransferSetup.arms[1].mapping.R_base_cam");
}

}  // namespace
}  // namespace sarpd::sim
