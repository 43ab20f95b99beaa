#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/so3.hpp>
#include <sarpd/sim/peg_transfer_operator.hpp>

namespace sarpd::sim {

namespace {

constexpr const char* kOptions = "PegTransferOperatorOptions";

void requirePositive(double value, const char* field) {
  if (!std::isfinite(value) || value <= 0.0)
    throw Error::inOptions(kOptions, field, fmt::format("must be finite and > 0, got {}", value));
}

/// SplitMix64: a tiny generator whose output is the same on every platform and standard
/// library (std::uniform_real_distribution is not), so a seed means the same script everywhere.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  /// Uniform in [-1, 1).
  double symmetric() {
    state_ += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    z ^= z >> 31U;
    return static_cast<double>(z >> 11U) * 0x1.0p-52 - 1.0;
  }
  Vec3 symmetric3() {
    const double x = symmetric();
    const double y = symmetric();
    return {x, y, symmetric()};
  }

 private:
  std::uint64_t state_;
};

// Nominal human-like timing (s, at speed 1) and variations at variation = 1.
constexpr double kTimingVariation = 0.08;
constexpr double kPositionVariation = 0.0003;
constexpr double kOrientationVariation = 0.6 * std::numbers::pi / 180.0;
constexpr double kClutchReady = 0.1;     // tools at rest, pedal still up (the slave catches up)
constexpr double kClutchPress = 0.15;    // pedal down, masters still
constexpr double kClutchMove = 0.5;      // masters travel back towards home
constexpr double kClutchSettle = 0.1;    // masters still, pedal still down
constexpr double kClutchRelease = 0.15;  // pedal up, masters and tools still, then go on
// A single move may span at most this fraction of the workspace; longer ones are split.
constexpr double kMaxMoveFraction = 0.9;

}  // namespace

void PegTransferOperatorOptions::validate() const {
  requirePositive(speed, "speed");
  if (!std::isfinite(variation) || variation < 0.0 || variation > 3.0)
    throw Error::inOptions(kOptions, "variation",
                           fmt::format("must be in [0, 3], got {}", variation));
  requirePositive(master_workspace_half_extent, "master_workspace_half_extent");
  if (!std::isfinite(jaw_open) || !std::isfinite(jaw_closed) || jaw_open <= jaw_closed)
    throw Error::inOptions(
        kOptions, "jaw_open",
        fmt::format("must be finite and > jaw_closed, got {} and {}", jaw_open, jaw_closed));
  if (!std::isfinite(grip_depth) || grip_depth < 0.0)
    throw Error::inOptions(kOptions, "grip_depth",
                           fmt::format("must be finite and >= 0, got {}", grip_depth));
  requirePositive(approach_height, "approach_height");
  requirePositive(lift_clearance, "lift_clearance");
  if (!std::isfinite(sample_rate_hz) || sample_rate_hz < 100.0 || sample_rate_hz > 100000.0)
    throw Error::inOptions(kOptions, "sample_rate_hz",
                           fmt::format("must be in [100, 100000] Hz, got {}", sample_rate_hz));
}

/// Builds the spans of a PegTransferOperator: the script of the task, with clutches inserted
/// wherever a move would take a master out of its workspace.
class PegTransferPlanner {
 public:
  explicit PegTransferPlanner(PegTransferOperator& op)
      : op_(op),
        setup_(op.setup_),
        options_(op.options_),
        rng_(op.options_.seed),
        variation_(op.options_.variation) {
    for (std::size_t a = 0; a < kPegArmCount; ++a) {
      const PegTransferArm& arm = setup_.arms[a];
      const Mat3 R_bd = arm.mapping.R_base_cam * arm.mapping.R_cam_display;
      op_.R_base_display_[a] = R_bd;
      tool_[a].T_cam_tip = arm.T_cam_tip_rest;
      tool_[a].jaw = options_.jaw_closed;
      master_[a] = arm.T_display_master_home.translation();
      R_master_[a] = arm.T_display_master_home.linear();
      // The mapping's alignment offset at the first engage (eq. 2); the masters never turn while
      // clutched, so every later engage finds the same offset.
      op_.R_align_[a] = (R_bd * R_master_[a]).transpose() * baseTip(a, tool_[a]).linear();
      engage(a);
    }
  }

  void run() {
    const PegTransferLayout& L = setup_.layout;
    const Vec3 up = L.up_cam;
    const double open = options_.jaw_open;
    const double closed = options_.jaw_closed;
    const Vec3 dir_A = L.grasp_direction_cam;
    hold(0.3);
    for (std::size_t ring = 0; ring < L.ring_start_cam.size(); ++ring) {
      const Vec3 c_start = L.ring_start_cam[ring];
      const Vec3 c_target = L.ringTargetCam(ring);
      const Vec3 h = L.handoff_cam;
      const Vec3 a_start = L.graspPointCam(PegArm::kA, c_start);
      const Vec3 a_hand = L.graspPointCam(PegArm::kA, h);
      const Vec3 b_hand = L.graspPointCam(PegArm::kB, h);
      const Vec3 b_target = L.graspPointCam(PegArm::kB, c_target);
      const Vec3 above = options_.approach_height * up;

      // A reaches above its rim point; B goes to wait beside the hand-off point.
      move({gripPose(PegArm::kA, a_start + above, open),
            gripPose(PegArm::kB, b_hand + above - 0.01 * dir_A, open)},
           1.2);
      move({gripPose(PegArm::kA, a_start, open), std::nullopt}, 0.6);
      grasp(PegArm::kA, ring, closed, 0.4);
      move({gripPose(PegArm::kA,
                     L.graspPointCam(PegArm::kA, lifted(c_start, L.ring_start_peg[ring])), closed),
            std::nullopt},
           0.7);
      // A carries the ring to the hand-off point; B comes over it.
      move({gripPose(PegArm::kA, a_hand, closed), gripPose(PegArm::kB, b_hand + above, open)}, 1.0);
      move({std::nullopt, gripPose(PegArm::kB, b_hand, open)}, 0.5);
      grasp(PegArm::kB, ring, closed, 0.4);
      release(PegArm::kA, ring, open, 0.4);
      // A backs off up and out; B carries the ring over its target peg, lowers and lets go.
      move({gripPose(PegArm::kA, a_hand + above + 0.01 * dir_A, open),
            gripPose(PegArm::kB,
                     L.graspPointCam(PegArm::kB, lifted(c_target, L.ring_target_peg[ring])),
                     closed)},
           1.0);
      move({std::nullopt, gripPose(PegArm::kB, b_target, closed)}, 0.6);
      release(PegArm::kB, ring, open, 0.4);
      move({std::nullopt, gripPose(PegArm::kB, b_target + above, open)}, 0.5);
    }
    ToolState rest_A{setup_.arms[0].T_cam_tip_rest, closed};
    ToolState rest_B{setup_.arms[1].T_cam_tip_rest, closed};
    move({rest_A, rest_B}, 1.2);
    hold(0.3);
    op_.duration_ = now_;
  }

 private:
  using Targets = std::array<std::optional<ToolState>, kPegArmCount>;

  const PegTransferArm& arm(std::size_t a) const { return setup_.arms[a]; }

  Pose baseTip(std::size_t a, const ToolState& s) const {
    return arm(a).T_cam_base.inverse() * s.T_cam_tip;
  }

  /// The master position that makes the mapping put the tip at s (eq. 1 inverted).
  Vec3 masterFor(std::size_t a, const ToolState& s) const {
    const Vec3 dp_base = baseTip(a, s).translation() - T_base_tip_engage_[a].translation();
    return p_master_engage_[a] +
           op_.R_base_display_[a].transpose() * dp_base / arm(a).mapping.scale;
  }

  bool inWorkspace(std::size_t a, const Vec3& p_master) const {
    const Vec3 d = p_master - arm(a).T_display_master_home.translation();
    return d.cwiseAbs().maxCoeff() <= options_.master_workspace_half_extent;
  }

  void engage(std::size_t a) {
    p_master_engage_[a] = master_[a];
    T_base_tip_engage_[a] = baseTip(a, tool_[a]);
  }

  TimeNs seconds(double nominal) {
    const double jitter = 1.0 + variation_ * kTimingVariation * rng_.symmetric();
    return std::max<TimeNs>(1, teleop::secondsToNs(nominal * jitter / options_.speed));
  }

  /// The tool pose whose jaws close on p_grip_cam (plus a little human imprecision).
  ToolState gripPose(PegArm which, const Vec3& p_grip_cam, double jaw) {
    const std::size_t a = index(which);
    const Mat3 R =
        arm(a).R_cam_tip * geometry::so3Exp(variation_ * kOrientationVariation * rng_.symmetric3());
    const Vec3 p = p_grip_cam + variation_ * kPositionVariation * rng_.symmetric3();
    ToolState s;
    s.T_cam_tip.linear() = R;
    s.T_cam_tip.translation() = p - options_.grip_depth * R.col(2);
    s.jaw = jaw;
    return s;
  }

  /// The ring centre lifted so its bottom clears the top of `peg`.
  Vec3 lifted(const Vec3& c_ring, std::size_t peg) const {
    const PegTransferLayout& L = setup_.layout;
    const double to_top = (L.pegs_cam[peg] - c_ring).dot(L.up_cam);
    return c_ring + (to_top + 0.5 * L.ring_thickness + options_.lift_clearance) * L.up_cam;
  }

  void hold(double nominal) { addSpan({std::nullopt, std::nullopt}, seconds(nominal)); }

  void grasp(PegArm which, std::size_t ring, double jaw, double nominal) {
    jawMove(which, jaw, nominal);
    op_.events_.push_back(
        {PegTransferEvent::Kind::kGrasp, which, ring, now_, gripPoint(tool_[index(which)])});
  }
  void release(PegArm which, std::size_t ring, double jaw, double nominal) {
    jawMove(which, jaw, nominal);
    op_.events_.push_back(
        {PegTransferEvent::Kind::kRelease, which, ring, now_, gripPoint(tool_[index(which)])});
  }
  void jawMove(PegArm which, double jaw, double nominal) {
    Targets targets;
    ToolState s = tool_[index(which)];
    s.jaw = jaw;
    targets[index(which)] = s;
    move(targets, nominal);
  }

  Vec3 gripPoint(const ToolState& s) const {
    return s.T_cam_tip * Vec3(0.0, 0.0, options_.grip_depth);
  }

  /// One move of both arms (nullopt: hold), with a clutch first when it would leave a master's
  /// workspace, split in two when it cannot fit even from a centred start.
  void move(const Targets& targets, double nominal, int depth = 0) {
    std::array<Vec3, kPegArmCount> travel;
    travel.fill(Vec3::Zero());
    bool fits = true;
    bool too_long = false;
    for (std::size_t a = 0; a < kPegArmCount; ++a) {
      if (!targets[a]) continue;
      const Vec3 end = masterFor(a, *targets[a]);
      travel[a] = end - master_[a];
      // The master moves along a straight line, so checking the end point is enough.
      fits = fits && inWorkspace(a, end);
      too_long = too_long || travel[a].cwiseAbs().maxCoeff() >
                                 2.0 * kMaxMoveFraction * options_.master_workspace_half_extent;
    }
    if (too_long && depth < 8) {
      Targets half;
      for (std::size_t a = 0; a < kPegArmCount; ++a)
        if (targets[a]) half[a] = minimumJerkBlend(tool_[a], *targets[a], 0.5);
      move(half, 0.6 * nominal, depth + 1);
      move(targets, 0.6 * nominal, depth + 1);
      return;
    }
    if (!fits) clutch(travel);
    addSpan(targets, seconds(nominal));
  }

  void addSpan(const Targets& targets, TimeNs duration) {
    PegTransferOperator::Span span;
    span.start = now_;
    span.duration = duration;
    for (std::size_t a = 0; a < kPegArmCount; ++a) {
      span.tool_from[a] = tool_[a];
      span.tool_to[a] = targets[a] ? *targets[a] : tool_[a];
      span.p_master_engage[a] = p_master_engage_[a];
      span.T_base_tip_engage[a] = T_base_tip_engage_[a];
      span.R_master_hold[a] = R_master_[a];
      tool_[a] = span.tool_to[a];
      master_[a] = masterFor(a, tool_[a]);
      R_master_[a] = op_.R_base_display_[a].transpose() * baseTip(a, tool_[a]).linear() *
                     op_.R_align_[a].transpose();
      span.master_from[a] = master_[a];
      span.master_to[a] = master_[a];
    }
    op_.spans_.push_back(span);
    now_ += duration;
  }

  /// Pedal down, both masters back so that the coming move is centred on home, pedal up.
  void clutch(const std::array<Vec3, kPegArmCount>& travel) {
    PegTransferOperator::Span span;
    span.start = now_;
    span.clutch = true;
    const TimeNs ready = seconds(kClutchReady);
    const TimeNs press = seconds(kClutchPress);
    const TimeNs travel_time = seconds(kClutchMove);
    const TimeNs settle = seconds(kClutchSettle);
    const TimeNs release_hold = seconds(kClutchRelease);
    span.clutch_press = now_ + ready;
    span.clutch_move_start = span.clutch_press + press;
    span.clutch_move_end = span.clutch_move_start + travel_time;
    span.clutch_release = span.clutch_move_end + settle;
    span.duration = ready + press + travel_time + settle + release_hold;
    for (std::size_t a = 0; a < kPegArmCount; ++a) {
      span.tool_from[a] = tool_[a];
      span.tool_to[a] = tool_[a];
      span.p_master_engage[a] = p_master_engage_[a];
      span.T_base_tip_engage[a] = T_base_tip_engage_[a];
      span.R_master_hold[a] = R_master_[a];
      span.master_from[a] = master_[a];
      master_[a] = arm(a).T_display_master_home.translation() - 0.5 * travel[a];
      span.master_to[a] = master_[a];
      engage(a);  // the mapping re-engages at the release, from here
    }
    op_.spans_.push_back(span);
    op_.clutches_.push_back({span.clutch_press, span.clutch_release});
    now_ += span.duration;
  }

  PegTransferOperator& op_;
  const PegTransferSetup& setup_;
  const PegTransferOperatorOptions& options_;
  Random rng_;
  double variation_;
  TimeNs now_ = 0;
  std::array<ToolState, kPegArmCount> tool_{};
  std::array<Vec3, kPegArmCount> master_{};
  std::array<Mat3, kPegArmCount> R_master_{};
  std::array<Vec3, kPegArmCount> p_master_engage_{};
  std::array<Pose, kPegArmCount> T_base_tip_engage_{};
};

PegTransferOperator::PegTransferOperator(PegTransferSetup setup, PegTransferOperatorOptions options)
    : setup_(std::move(setup)), options_(options) {
  setup_.validate();
  options_.validate();
  PegTransferPlanner planner(*this);
  planner.run();
}

const PegTransferOperator::Span& PegTransferOperator::spanAt(TimeNs t) const {
  // The last span starting at or before t (the first one for t < 0).
  auto it = std::upper_bound(spans_.begin(), spans_.end(), t,
                             [](TimeNs value, const Span& s) { return value < s.start; });
  if (it == spans_.begin()) return spans_.front();
  return *std::prev(it);
}

ToolState PegTransferOperator::plannedTool(PegArm arm, TimeNs t) const {
  const Span& span = spanAt(t);
  const std::size_t a = index(arm);
  if (span.clutch) return span.tool_from[a];
  const MinimumJerkSegment segment{span.tool_from[a], span.tool_to[a], span.start, span.duration};
  return segment.at(t);
}

Vec3 PegTransferOperator::plannedGripPoint(PegArm arm, TimeNs t) const {
  return plannedTool(arm, t).T_cam_tip * Vec3(0.0, 0.0, options_.grip_depth);
}

bool PegTransferOperator::clutchPressed(TimeNs t) const {
  const Span& span = spanAt(t);
  return span.clutch && t >= span.clutch_press && t < span.clutch_release;
}

teleop::MasterSample PegTransferOperator::sample(PegArm arm, TimeNs t) const {
  const Span& span = spanAt(t);
  const std::size_t a = index(arm);
  const PegTransferArm& config = setup_.arms[a];
  teleop::MasterSample out;
  out.stamp = t;
  out.operator_present = true;
  const ToolState tool = plannedTool(arm, t);
  out.gripper =
      (tool.jaw - config.mapping.gripper_to_jaw_offset) / config.mapping.gripper_to_jaw_scale;
  if (span.clutch) {
    const double s =
        span.clutch_move_end > span.clutch_move_start
            ? static_cast<double>(std::clamp(t, span.clutch_move_start, span.clutch_move_end) -
                                  span.clutch_move_start) /
                  static_cast<double>(span.clutch_move_end - span.clutch_move_start)
            : 1.0;
    out.T_display_master.linear() = span.R_master_hold[a];
    out.T_display_master.translation() =
        span.master_from[a] + minimumJerkProfile(s) * (span.master_to[a] - span.master_from[a]);
    out.clutch_pressed = t >= span.clutch_press && t < span.clutch_release;
    return out;
  }
  // eq. 1-2 inverted relative to the engage poses:
  //   p_m = p_m0 + R_base_display^T (p_base - p_base0) / scale,
  //   R_m = R_base_display^T R_base_tip R_align^T.
  const Pose T_base_tip = config.T_cam_base.inverse() * tool.T_cam_tip;
  const Mat3& R_bd = R_base_display_[a];
  out.T_display_master.translation() =
      span.p_master_engage[a] +
      R_bd.transpose() * (T_base_tip.translation() - span.T_base_tip_engage[a].translation()) /
          config.mapping.scale;
  out.T_display_master.linear() =
      geometry::so3Orthonormalize(R_bd.transpose() * T_base_tip.linear() * R_align_[a].transpose());
  out.clutch_pressed = false;
  return out;
}

std::vector<teleop::MasterSample> PegTransferOperator::samples(PegArm arm) const {
  std::vector<teleop::MasterSample> out;
  const double period_ns = 1e9 / options_.sample_rate_hz;
  for (std::int64_t k = 0;; ++k) {
    const TimeNs t = static_cast<TimeNs>(std::llround(static_cast<double>(k) * period_ns));
    if (t > duration_) break;
    out.push_back(sample(arm, t));
  }
  return out;
}

teleop::SlaveTarget PegTransferOperator::initialTarget(PegArm arm) const {
  const ToolState tool = plannedTool(arm, 0);
  teleop::SlaveTarget target;
  target.stamp = 0;
  target.T_base_tip = setup_.arms[index(arm)].T_cam_base.inverse() * tool.T_cam_tip;
  target.jaw = tool.jaw;
  return target;
}

}  // namespace sarpd::sim
