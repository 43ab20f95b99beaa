#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <variant>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/peg_transfer_task.hpp>
#include <sarpd/sim/scene_state.hpp>

namespace sarpd::sim {
namespace {

constexpr const char* kOptions = "PegTransferTaskOptions";

void requireAtLeast(double value, double least, const char* field) {
  if (!std::isfinite(value) || value < least)
    throw Error::inOptions(kOptions, field,
                           fmt::format("must be finite and >= {}, got {}", least, value));
}

void requirePositive(double value, const char* field) {
  if (!std::isfinite(value) || value <= 0.0)
    throw Error::inOptions(kOptions, field, fmt::format("must be finite and > 0, got {}", value));
}

void requireAbove(double value, double below, const char* field, const char* below_field) {
  if (!(value > below))
    throw Error::inOptions(kOptions, field,
                           fmt::format("must be > {} ({}), got {}", below_field, below, value));
}

/// The closest points of segments [p1, q1] and [p2, q2] (Ericson, Real-Time Collision
/// Detection, 5.1.9); returns their distance.
double segmentDistance(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2, Vec3& c1,
                       Vec3& c2) {
  constexpr double kEps = 1e-18;
  const Vec3 d1 = q1 - p1;
  const Vec3 d2 = q2 - p2;
  const Vec3 r = p1 - p2;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(r);
  double s = 0.0;
  double t = 0.0;
  if (a <= kEps && e <= kEps) {
    s = t = 0.0;
  } else if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  c1 = p1 + s * d1;
  c2 = p2 + t * d2;
  return (c1 - c2).norm();
}

template <typename Shape>
Shape partShape(const kinematics::ToolGeometry& geometry, const char* name) {
  if (const kinematics::ToolPart* part = geometry.part(name))
    if (const auto* shape = std::get_if<Shape>(&part->shape)) return *shape;
  return Shape{};
}

TimeNs toNs(double seconds) {
  return teleop::secondsToNs(seconds);
}

}  // namespace

ToolContact toolContact(const kinematics::PsmFk& fk, const Pose& T_cam_base,
                        const kinematics::ToolGeometry& geometry) {
  using kinematics::PsmLink;
  ToolContact out;
  out.T_cam_tip = T_cam_base * fk.T_base_tip();
  out.jaw = fk.jaw;

  const auto shaft = partShape<kinematics::ShaftShape>(geometry, "shaft");
  const Pose T_cam_roll = T_cam_base * fk.link(PsmLink::kRoll);
  out.capsules.push_back({T_cam_roll * Vec3(0.0, 0.0, shaft.distal_z - shaft.length),
                          T_cam_roll * Vec3(0.0, 0.0, shaft.distal_z), shaft.radius});

  const auto clevis = partShape<kinematics::ClevisShape>(geometry, "clevis");
  const Pose T_cam_pitch = T_cam_base * fk.link(PsmLink::kWristPitch);
  out.capsules.push_back({T_cam_pitch * Vec3(clevis.x_begin, 0.0, 0.0),
                          T_cam_pitch * Vec3(clevis.x_end, 0.0, 0.0),
                          0.5 * std::max(clevis.width_yaw, clevis.width_pitch)});

  // Each jaw on the axis of its body (half its thickness to its side of the jaw frame), as thick
  // as its tip: the tip is what touches the board or a peg first.
  const std::array<std::pair<PsmLink, Vec3>, 2> jaws{
      std::pair{PsmLink::kJaw1, fk.p_jaw_1_tip_base},
      std::pair{PsmLink::kJaw2, fk.p_jaw_2_tip_base}};
  for (const auto& [link, p_tip_base] : jaws) {
    auto jaw =
        partShape<kinematics::JawShape>(geometry, link == PsmLink::kJaw1 ? "jaw_1" : "jaw_2");
    const Pose& T_base_jaw = fk.link(link);
    const Vec3 offset_base = T_base_jaw.linear() * Vec3(0.0, 0.5 * jaw.side * jaw.thickness, 0.0);
    out.capsules.push_back({T_cam_base * (T_base_jaw.translation() + offset_base),
                            T_cam_base * (p_tip_base + offset_base),
                            0.5 * std::max(jaw.thickness, jaw.tip_width)});
  }
  return out;
}

void PegTransferTaskOptions::validate() const {
  requireAtLeast(jaw_close_threshold, 0.0, "jaw_close_threshold");
  requireAtLeast(jaw_open_threshold, 0.0, "jaw_open_threshold");
  requireAbove(jaw_open_threshold, jaw_close_threshold, "jaw_open_threshold",
               "jaw_close_threshold");
  requireAtLeast(grasp_depth, 0.0, "grasp_depth");
  requirePositive(grasp_tolerance, "grasp_tolerance");
  requirePositive(handoff_stretch_tolerance, "handoff_stretch_tolerance");
  requirePositive(handoff_slip_distance, "handoff_slip_distance");
  requireAbove(handoff_slip_distance, handoff_stretch_tolerance, "handoff_slip_distance",
               "handoff_stretch_tolerance");
  requireAtLeast(place_radial_margin, 0.0, "place_radial_margin");
  requireAtLeast(place_height_margin, 0.0, "place_height_margin");
  requirePositive(peg_stretch_tolerance, "peg_stretch_tolerance");
  requirePositive(peg_stretch_move, "peg_stretch_move");
  requireAbove(peg_stretch_move, peg_stretch_tolerance, "peg_stretch_move",
               "peg_stretch_tolerance");
  requirePositive(peg_stretch_knock, "peg_stretch_knock");
  requireAbove(peg_stretch_knock, peg_stretch_move, "peg_stretch_knock", "peg_stretch_move");
  requireAtLeast(touch_distance, 0.0, "touch_distance");
  requirePositive(peg_move_penetration, "peg_move_penetration");
  requirePositive(peg_knock_penetration, "peg_knock_penetration");
  requireAbove(peg_knock_penetration, peg_move_penetration, "peg_knock_penetration",
               "peg_move_penetration");
  requirePositive(peg_move_tilt, "peg_move_tilt");
  if (peg_move_tilt >= 0.5 * std::numbers::pi)
    throw Error::inOptions(
        kOptions, "peg_move_tilt",
        fmt::format("must be < pi/2 rad (a moved peg still stands), got {}", peg_move_tilt));
  requireAtLeast(ground_tolerance, 0.0, "ground_tolerance");
  requireAtLeast(board_margin, 0.0, "board_margin");
  requireAtLeast(episode_gap, 0.0, "episode_gap");
  requirePositive(stretch_period, "stretch_period");
  requirePositive(fall_speed, "fall_speed");
}

std::size_t RingStatus::holderCount() const {
  return static_cast<std::size_t>(std::count_if(T_tip_ring.begin(), T_tip_ring.end(),
                                                [](const auto& T) { return T.has_value(); }));
}

PegTransferTask::PegTransferTask(PegTransferLayout layout, PegTransferTaskOptions options,
                                 std::size_t arm_count)
    : layout_(std::move(layout)), options_(options), arm_count_(arm_count) {
  layout_.validate();
  options_.validate();
  if (arm_count_ == 0) throw Error("PegTransferTask: needs at least one arm");
  const SceneState scene = sceneStateForLayout(layout_);
  T_cam_board_ = scene.T_cam_board;
  T_cam_peg_upright_ = scene.T_cam_peg;
  // The board's extent as sceneMeshesForLayout draws it: the pegs' extent plus a margin.
  const Pose T_board_cam = T_cam_board_.inverse();
  for (const Vec3& p : layout_.pegs_cam) {
    const Vec3 p_board = T_board_cam * p;
    board_half_x_ = std::max(board_half_x_, std::abs(p_board.x()));
    board_half_y_ = std::max(board_half_y_, std::abs(p_board.y()));
  }
  board_half_x_ += options_.board_margin;
  board_half_y_ += options_.board_margin;
  for (const Pose& T : scene.T_cam_peg)
    pegs_.push_back({PegState::kUpright, T});
  for (std::size_t r = 0; r < scene.T_cam_ring.size(); ++r) {
    RingStatus ring;
    ring.state = RingState::kOnPeg;
    ring.peg = layout_.ring_start_peg[r];
    ring.T_tip_ring.assign(arm_count_, std::nullopt);
    ring.T_cam_ring = scene.T_cam_ring[r];
    rings_.push_back(std::move(ring));
  }
  ring_internal_.resize(rings_.size());
  jaw_closed_.assign(arm_count_, std::nullopt);
  held_ring_.assign(arm_count_, std::nullopt);
  touch_peg_.assign(arm_count_, std::vector<Episode>(pegs_.size()));
  touch_ground_.assign(arm_count_, Episode{});
}

Vec3 PegTransferTask::graspPoint(const ToolContact& tool) const {
  return tool.T_cam_tip * Vec3(0.0, 0.0, options_.grasp_depth);
}

std::vector<Pose> PegTransferTask::ringPoses() const {
  std::vector<Pose> out;
  for (const RingStatus& r : rings_)
    out.push_back(r.T_cam_ring);
  return out;
}

std::vector<Pose> PegTransferTask::pegPoses() const {
  std::vector<Pose> out;
  for (const PegStatus& p : pegs_)
    out.push_back(p.T_cam_peg);
  return out;
}

bool PegTransferTask::complete() const {
  for (std::size_t r = 0; r < rings_.size(); ++r)
    if (rings_[r].state != RingState::kOnPeg || rings_[r].peg != layout_.ring_target_peg[r])
      return false;
  return std::none_of(held_ring_.begin(), held_ring_.end(),
                      [](const auto& h) { return h.has_value(); });
}

std::vector<TaskEvent> PegTransferTask::takeEvents() {
  return std::exchange(events_, {});
}

std::vector<TaskNotice> PegTransferTask::takeNotices() {
  return std::exchange(notices_, {});
}

void PegTransferTask::emit(study::ErrorKind kind, TimeNs t, std::optional<std::size_t> arm,
                           std::optional<std::size_t> ring, std::optional<std::size_t> peg) {
  events_.push_back({kind, t, arm, ring, peg});
  ++counts_[study::index(kind)];
}

void PegTransferTask::notice(TaskNoticeKind kind, TimeNs t, std::optional<std::size_t> arm,
                             std::optional<std::size_t> ring, std::optional<std::size_t> peg) {
  notices_.push_back({kind, t, arm, ring, peg});
}

bool PegTransferTask::standing(std::size_t peg) const {
  return pegs_[peg].state != PegState::kKnockedDown;
}

void PegTransferTask::relativeToPeg(const Vec3& p_cam, std::size_t peg, double& height,
                                    Vec3& radial) const {
  // From the peg's upright axis: its base does not move, and a moved peg's tilt is drawn, not
  // simulated (a ring's pull is judged against where the peg stands).
  const Vec3 d = p_cam - T_cam_peg_upright_[peg].translation();
  height = layout_.up_cam.dot(d);
  radial = d - height * layout_.up_cam;
}

bool PegTransferTask::updateEpisode(Episode& e, bool present, TimeNs t) const {
  const TimeNs gap = toNs(options_.episode_gap);
  if (present) {
    const bool fresh = !e.active || t - e.last_seen > gap;
    if (fresh) {
      e = Episode{};
      e.active = true;
      e.start = t;
    }
    e.last_seen = t;
    return fresh;
  }
  if (e.active && t - e.last_seen > gap) e.active = false;
  return false;
}

void PegTransferTask::step(TimeNs t, std::span<const ToolContact> tools) {
  if (tools.size() != arm_count_)
    throw Error(
        fmt::format("PegTransferTask::step: {} tools for {} arms", tools.size(), arm_count_));
  if (last_t_ && t < *last_t_)
    throw Error(
        fmt::format("PegTransferTask::step: time {} ns before the last step's {} ns", t, *last_t_));
  const double dt = last_t_ ? teleop::nsToSeconds(t - *last_t_) : 0.0;
  last_t_ = t;

  // The held rings follow their leaders' tips first, so that a release or a second grasp in this
  // step sees the ring where the tools now hold it.
  for (RingStatus& ring : rings_)
    if (ring.leader)
      ring.T_cam_ring = tools[*ring.leader].T_cam_tip * *ring.T_tip_ring[*ring.leader];

  // Jaws, with hysteresis; an arm's state before its first step is unknown, so a jaw that starts
  // closed grasps nothing.
  std::vector<bool> closing(arm_count_, false);
  std::vector<bool> opening(arm_count_, false);
  for (std::size_t a = 0; a < arm_count_; ++a) {
    const double jaw = tools[a].jaw;
    std::optional<bool>& was = jaw_closed_[a];
    const bool closed =
        was && *was ? !(jaw > options_.jaw_open_threshold) : jaw < options_.jaw_close_threshold;
    if (was) {
      closing[a] = !*was && closed;
      opening[a] = *was && !closed;
    }
    was = closed;
  }
  for (std::size_t a = 0; a < arm_count_; ++a)
    if (opening[a] && held_ring_[a]) release(t, a, *held_ring_[a], tools);
  for (std::size_t a = 0; a < arm_count_; ++a)
    if (closing[a] && !held_ring_[a]) grasp(t, a, tools);

  for (std::size_t r = 0; r < rings_.size(); ++r) {
    handoffStretch(t, r, tools);
    pegStretch(t, r);
  }

  // Falling and sliding rings move straight to where they come to rest.
  for (std::size_t r = 0; r < rings_.size(); ++r) {
    RingStatus& ring = rings_[r];
    if (ring.state != RingState::kFalling) continue;
    const Pose& rest = ring_internal_[r].T_cam_rest;
    const Vec3 to_rest = rest.translation() - ring.T_cam_ring.translation();
    const double reach = options_.fall_speed * dt;
    ring.T_cam_ring.linear() = rest.linear();
    if (to_rest.norm() <= reach) {
      ring.T_cam_ring = rest;
      ring.state = ring.peg ? RingState::kOnPeg : RingState::kOnBoard;
      if (ring.peg) notice(TaskNoticeKind::kPlaced, t, std::nullopt, r, ring.peg);
    } else {
      ring.T_cam_ring.translation() += reach * to_rest.normalized();
    }
  }

  toolContacts(t, tools);

  if (!completed_ && complete()) {
    completed_ = true;
    notice(TaskNoticeKind::kCompleted, t, std::nullopt, std::nullopt, std::nullopt);
  }
}

void PegTransferTask::release(TimeNs t, std::size_t arm, std::size_t r,
                              std::span<const ToolContact> tools) {
  RingStatus& ring = rings_[r];
  RingInternal& internal = ring_internal_[r];
  ring.T_tip_ring[arm].reset();
  held_ring_[arm].reset();
  notice(TaskNoticeKind::kRelease, t, arm, r, std::nullopt);
  internal.handoff_stretch.active = false;
  if (ring.holderCount() > 0) {
    // The other arm keeps it, from where it is now (no jump to where its own grasp would put it).
    for (std::size_t a = 0; a < arm_count_; ++a) {
      if (!ring.T_tip_ring[a]) continue;
      ring.leader = a;
      ring.T_tip_ring[a] = tools[a].T_cam_tip.inverse() * ring.T_cam_ring;
    }
    return;
  }
  ring.leader.reset();
  internal.peg_stretch.active = false;
  if (ring.peg && standing(*ring.peg)) {
    letFall(r, ring.peg);
    return;
  }
  const Vec3 centre = ring.T_cam_ring.translation();
  const double clearance = layout_.ring_inner_radius - layout_.peg_radius;
  std::optional<std::size_t> best;
  double best_radial = std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < pegs_.size(); ++p) {
    if (!standing(p)) continue;
    double height = 0.0;
    Vec3 radial;
    relativeToPeg(centre, p, height, radial);
    if (radial.norm() < clearance + options_.place_radial_margin &&
        height <= layout_.peg_height + options_.place_height_margin &&
        radial.norm() < best_radial) {
      best = p;
      best_radial = radial.norm();
    }
  }
  if (!best) emit(study::ErrorKind::kDropRing, t, arm, r, std::nullopt);
  letFall(r, best);
}

void PegTransferTask::letFall(std::size_t r, std::optional<std::size_t> peg) {
  RingStatus& ring = rings_[r];
  ring.state = RingState::kFalling;
  ring.peg = peg;
  ring.leader.reset();
  const Vec3& up = layout_.up_cam;
  const Vec3 centre = ring.T_cam_ring.translation();
  Pose rest = Pose::Identity();
  rest.linear() = T_cam_board_.linear();  // flat on the board, as the rings start
  if (peg) {
    // Down the peg, its hole's edge against the peg if it was pulled aside, on top of any ring
    // already there.
    double height = 0.0;
    Vec3 radial;
    relativeToPeg(centre, *peg, height, radial);
    const double clearance = layout_.ring_inner_radius - layout_.peg_radius;
    if (radial.norm() > clearance) radial *= clearance / radial.norm();
    std::size_t below = 0;
    for (std::size_t o = 0; o < rings_.size(); ++o)
      if (o != r && rings_[o].peg == peg &&
          (rings_[o].state == RingState::kOnPeg || rings_[o].state == RingState::kFalling))
        ++below;
    rest.translation() = T_cam_peg_upright_[*peg].translation() + radial +
                         (0.5 + static_cast<double>(below)) * layout_.ring_thickness * up;
  } else {
    const double height = up.dot(centre - T_cam_board_.translation());
    rest.translation() = centre - height * up + 0.5 * layout_.ring_thickness * up;
  }
  ring_internal_[r].T_cam_rest = rest;
}

void PegTransferTask::grasp(TimeNs t, std::size_t arm, std::span<const ToolContact> tools) {
  const Vec3 g = graspPoint(tools[arm]);
  std::optional<std::size_t> best;
  double best_distance = options_.grasp_tolerance;
  for (std::size_t r = 0; r < rings_.size(); ++r) {
    const RingStatus& ring = rings_[r];
    if (ring.T_tip_ring[arm] || ring.holderCount() >= 2) continue;
    // Distance to the rim's centre circle, in the ring's frame.
    const Vec3 q = ring.T_cam_ring.inverse() * g;
    const double distance = std::hypot(std::hypot(q.x(), q.y()) - layout_.graspRadius(), q.z());
    if (distance <= best_distance) {
      best = r;
      best_distance = distance;
    }
  }
  if (!best) return;
  const std::size_t r = *best;
  RingStatus& ring = rings_[r];
  RingInternal& internal = ring_internal_[r];
  if (ring.holderCount() == 0) {
    // A ring taken off its peg is still around it until lifted clear of the top; a falling or
    // lying ring is around none (pegStretch finds a peg it is lowered onto).
    if (ring.state != RingState::kOnPeg) ring.peg.reset();
    ring.state = RingState::kHeld;
    ring.leader = arm;
    internal.peg_stretch = Episode{};
  } else {
    internal.handoff_distance = (g - graspPoint(tools[*ring.leader])).norm();
    internal.handoff_stretch = Episode{};
  }
  ring.T_tip_ring[arm] = tools[arm].T_cam_tip.inverse() * ring.T_cam_ring;
  held_ring_[arm] = r;
  notice(TaskNoticeKind::kGrasp, t, arm, r, std::nullopt);
}

void PegTransferTask::handoffStretch(TimeNs t, std::size_t r, std::span<const ToolContact> tools) {
  RingStatus& ring = rings_[r];
  Episode& e = ring_internal_[r].handoff_stretch;
  if (ring.holderCount() < 2 || !ring.leader) {
    updateEpisode(e, false, t);
    return;
  }
  std::size_t other = 0;
  for (std::size_t a = 0; a < arm_count_; ++a)
    if (a != *ring.leader && ring.T_tip_ring[a]) other = a;
  const double distance = (graspPoint(tools[*ring.leader]) - graspPoint(tools[other])).norm();
  const double stretch = distance - ring_internal_[r].handoff_distance;
  const bool present = stretch > options_.handoff_stretch_tolerance;
  if (updateEpisode(e, present, t))
    emit(study::ErrorKind::kStretchHandoff, t, other, r, std::nullopt);
  // Table I counts "each additional second": we count each FULL additional second, emitted as the
  // episode's length crosses 2, 3, ... periods (a 2.4 s stretch: the first-second error and one
  // extra). A gap shorter than episode_gap does not stop the clock.
  const TimeNs period = toNs(options_.stretch_period);
  while (present && t - e.start >= (2 + e.extra_periods) * period) {
    ++e.extra_periods;
    emit(study::ErrorKind::kStretchExtraSecond, t, other, r, std::nullopt);
  }
  if (stretch > options_.handoff_slip_distance) {
    // Pulled out of the second grasp: the leader keeps the ring; the other jaw stays closed on
    // nothing until it opens again.
    ring.T_tip_ring[other].reset();
    held_ring_[other].reset();
    e.active = false;
    notice(TaskNoticeKind::kSlip, t, other, r, std::nullopt);
  }
}

void PegTransferTask::pegStretch(TimeNs t, std::size_t r) {
  RingStatus& ring = rings_[r];
  Episode& e = ring_internal_[r].peg_stretch;
  if (ring.state != RingState::kHeld) {
    updateEpisode(e, false, t);
    return;
  }
  const Vec3 centre = ring.T_cam_ring.translation();
  const double clearance = layout_.ring_inner_radius - layout_.peg_radius;
  double height = 0.0;
  Vec3 radial;
  if (ring.peg) {
    relativeToPeg(centre, *ring.peg, height, radial);
    if (!standing(*ring.peg) || height > layout_.peg_height) ring.peg.reset();  // lifted clear
  }
  if (!ring.peg) {
    // Lowered onto a peg while held: its hole goes around the peg below the top.
    for (std::size_t p = 0; p < pegs_.size() && !ring.peg; ++p) {
      if (!standing(p)) continue;
      relativeToPeg(centre, p, height, radial);
      if (height <= layout_.peg_height && height >= -layout_.ring_thickness &&
          radial.norm() < clearance + options_.place_radial_margin)
        ring.peg = p;
    }
  }
  if (!ring.peg) {
    updateEpisode(e, false, t);
    return;
  }
  const std::size_t p = *ring.peg;
  const double excess = radial.norm() - clearance;
  const bool present = excess > options_.peg_stretch_tolerance;
  if (updateEpisode(e, present, t)) emit(study::ErrorKind::kStretchOnPeg, t, ring.leader, r, p);
  // As for the hand-off: one extra per FULL additional period.
  const TimeNs period = toNs(options_.stretch_period);
  while (present && t - e.start >= (2 + e.extra_periods) * period) {
    ++e.extra_periods;
    emit(study::ErrorKind::kStretchExtraSecond, t, ring.leader, r, p);
  }
  if (!present) return;
  const Vec3 direction = radial.normalized();
  if (excess > options_.peg_stretch_knock) {
    emit(study::ErrorKind::kKnockDownPeg, t, ring.leader, r, p);
    moveOrKnock(p, direction, true);
  } else if (excess > options_.peg_stretch_move && !e.moved) {
    e.moved = true;
    emit(study::ErrorKind::kMovePeg, t, ring.leader, r, p);
    moveOrKnock(p, direction, false);
  }
}

void PegTransferTask::toolContacts(TimeNs t, std::span<const ToolContact> tools) {
  const Vec3& up = layout_.up_cam;
  const Pose T_board_cam = T_cam_board_.inverse();
  for (std::size_t a = 0; a < arm_count_; ++a) {
    const ToolContact& tool = tools[a];
    for (std::size_t p = 0; p < pegs_.size(); ++p) {
      Episode& e = touch_peg_[a][p];
      if (!standing(p)) {
        updateEpisode(e, false, t);
        continue;
      }
      const Pose& T_cam_peg = pegs_[p].T_cam_peg;
      const Vec3 base = T_cam_peg.translation();
      const Vec3 top = T_cam_peg * Vec3(0.0, 0.0, layout_.peg_height);
      double gap = std::numeric_limits<double>::infinity();
      Vec3 from_tool = Vec3::Zero();
      for (const Capsule& c : tool.capsules) {
        Vec3 c_tool;
        Vec3 c_peg;
        const double d = segmentDistance(c.a_cam, c.b_cam, base, top, c_tool, c_peg) - c.radius -
                         layout_.peg_radius;
        if (d < gap) {
          gap = d;
          from_tool = c_peg - c_tool;
        }
      }
      const bool present = gap < options_.touch_distance;
      if (updateEpisode(e, present, t)) emit(study::ErrorKind::kTouchPeg, t, a, std::nullopt, p);
      if (!present) continue;
      // The tool pushes the peg away from itself, in the board plane.
      Vec3 push = from_tool - up.dot(from_tool) * up;
      if (push.norm() < 1e-9) {
        const Vec3 d = base - tool.T_cam_tip.translation();
        push = d - up.dot(d) * up;
      }
      if (push.norm() < 1e-9) push = T_cam_board_.linear().col(0);
      push.normalize();
      const double penetration = -gap;
      if (penetration > options_.peg_knock_penetration) {
        emit(study::ErrorKind::kKnockDownPeg, t, a, std::nullopt, p);
        moveOrKnock(p, push, true);
      } else if (penetration > options_.peg_move_penetration && !e.moved) {
        e.moved = true;
        emit(study::ErrorKind::kMovePeg, t, a, std::nullopt, p);
        moveOrKnock(p, push, false);
      }
    }

    // The ground: a capsule's lowest point is at one of its ends.
    bool ground = false;
    for (const Capsule& c : tool.capsules) {
      for (const Vec3& end : {c.a_cam, c.b_cam}) {
        const Vec3 p_board = T_board_cam * end;
        const double height = p_board.z() - c.radius;
        if (height <= options_.ground_tolerance && std::abs(p_board.x()) <= board_half_x_ &&
            std::abs(p_board.y()) <= board_half_y_)
          ground = true;
      }
    }
    if (updateEpisode(touch_ground_[a], ground, t))
      emit(study::ErrorKind::kTouchGround, t, a, std::nullopt, std::nullopt);
  }
}

void PegTransferTask::moveOrKnock(std::size_t p, const Vec3& direction_cam, bool knock) {
  const Vec3& up = layout_.up_cam;
  PegStatus& peg = pegs_[p];
  if (!knock) {
    // Tilted about its base, its top towards the pull or push.
    peg.state = PegState::kMoved;
    const Eigen::AngleAxisd tilt(options_.peg_move_tilt, up.cross(direction_cam).normalized());
    peg.T_cam_peg.linear() = tilt.toRotationMatrix() * peg.T_cam_peg.linear();
    return;
  }
  // Lying on the board, fallen the way it was pushed, its base where it stood.
  peg.state = PegState::kKnockedDown;
  Pose T = Pose::Identity();
  T.linear().col(2) = direction_cam;
  T.linear().col(0) = up;
  T.linear().col(1) = direction_cam.cross(up);
  T.translation() = T_cam_peg_upright_[p].translation() + layout_.peg_radius * up;
  peg.T_cam_peg = T;
  for (std::size_t r = 0; r < rings_.size(); ++r) {
    RingStatus& ring = rings_[r];
    if (ring.peg != p) continue;
    if (ring.state == RingState::kHeld) {
      ring.peg.reset();
    } else {
      letFall(r, std::nullopt);  // off the fallen peg onto the board: the peg's error, not a drop
    }
  }
}

}  // namespace sarpd::sim
