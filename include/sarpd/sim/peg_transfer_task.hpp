#pragma once

// The peg-transfer task as a live simulation (issue 9): rings that the tools grasp, hand off and
// place, pegs that the tools (or a ring pulled against them) move or knock down, and the task's
// errors of Table I detected as they happen. Pure CPU logic on plain data: each step takes the
// TRUE tool states in the left camera frame and updates the ring and peg poses to draw.
//
// Geometry is deliberately coarse: each tool is a few capsules (shaft, clevis, jaws), a peg is a
// capsule on its axis, a ring is its rim's centre circle. Nothing collides but what the rules
// below name; the point is the task's logic and its error counts, not contact mechanics.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include <sarpd/geometry/types.hpp>
#include <sarpd/kinematics/psm_frames.hpp>
#include <sarpd/kinematics/tool_geometry.hpp>
#include <sarpd/sim/peg_transfer_setup.hpp>
#include <sarpd/study/error_kind.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::sim {

using teleop::TimeNs;

/// A segment with a radius (a capsule), in the camera frame.
struct Capsule {
  Vec3 a_cam = Vec3::Zero();
  Vec3 b_cam = Vec3::Zero();
  double radius = 0.0;
};

/// What the task needs of one tool: its tip frame and jaw, and its volume as capsules.
struct ToolContact {
  Pose T_cam_tip = Pose::Identity();  ///< dVRK's tip frame: on the wrist-yaw axis, z along jaws
  double jaw = 0.0;                   ///< opening angle (rad)
  std::vector<Capsule> capsules;      ///< shaft, clevis, jaw_1, jaw_2 (camera frame)
};

/// The tool of `fk` seen from the camera through T_cam_base: the shaft as a capsule on the roll
/// frame's z axis, the clevis along the wrist-pitch frame's x, each jaw from the yaw axis to its
/// tip; sizes from `geometry`'s parametric parts (the defaults of tool_geometry.hpp for a part it
/// lacks). The jaw angle is fk.jaw.
[[nodiscard]] ToolContact toolContact(const kinematics::PsmFk& fk, const Pose& T_cam_base,
                                      const kinematics::ToolGeometry& geometry);

/// Every threshold of the task's rules (lengths in metres, angles in radians, times in seconds).
struct PegTransferTaskOptions {
  /// The jaw closes (a grasp may start) when its angle drops below this ...
  double jaw_close_threshold = 0.2;
  /// ... and opens (a release) when it rises above this (> jaw_close_threshold: hysteresis, so a
  /// jaw hovering at one threshold does not grasp and release every frame).
  double jaw_open_threshold = 0.3;
  /// The grasp point: this far from the tip frame along its z (the jaws), where the jaws close on
  /// a rim: near the jaws' ends (10.2 mm), as a person grasps a rim. Halfway up the jaws (the
  /// scripted operator's grip_depth, 5 mm) would put the jaw ends 3-4 mm into the board at every
  /// grasp of a ring lying on it: a touch-ground error no one could avoid.
  double grasp_depth = 0.008;
  /// A closing jaw grasps a ring when its grasp point is within this of the rim's centre line.
  double grasp_tolerance = 0.0025;
  /// Hand-off: the grasp points moving apart by more than this (from their distance at the
  /// second grasp) stretches the ring ...
  double handoff_stretch_tolerance = 0.0015;
  /// ... and by more than this pulls it out of the second grasp.
  double handoff_slip_distance = 0.006;
  /// A released ring slides onto a peg when its centre is within the clearance
  /// (ring_inner_radius - peg_radius) plus this of the peg's axis ...
  double place_radial_margin = 0.001;
  /// ... and no higher than this above the peg's top.
  double place_height_margin = 0.003;
  /// A held ring around a peg stretches against it once its centre is this much beyond the
  /// clearance from the peg's axis ...
  double peg_stretch_tolerance = 0.0005;
  /// ... moves (tilts) the peg beyond this ...
  double peg_stretch_move = 0.002;
  /// ... and knocks it down beyond this.
  double peg_stretch_knock = 0.005;
  /// A tool capsule closer than this to a standing peg's surface touches it.
  double touch_distance = 0.0003;
  /// A tool capsule this deep inside a peg moves it ...
  double peg_move_penetration = 0.0015;
  /// ... and this deep knocks it down.
  double peg_knock_penetration = 0.004;
  /// How far a moved peg tilts each time it is moved.
  double peg_move_tilt = 0.17;  // about 10 degrees
  /// A tool at or below the board's surface plus this, inside the board, touches the ground.
  double ground_tolerance = 0.0003;
  /// The board's extent: the pegs' extent in the board plane plus this on every side (as
  /// sceneMeshesForLayout draws it).
  double board_margin = 0.02;
  /// A contact or stretch episode ends once its condition has been absent this long; a new one
  /// (and a new event) needs that gap.
  double episode_gap = 0.3;
  /// Table I: a stretch of up to this long counts once; each further full period counts one
  /// kStretchExtraSecond.
  double stretch_period = 1.0;
  /// A released ring falls (or slides down its peg) at this speed (m/s).
  double fall_speed = 0.1;

  /// Throws sarpd::Error::inOptions("PegTransferTaskOptions", field, ...).
  void validate() const;
};

/// One error of Table I as it happens.
struct TaskEvent {
  study::ErrorKind kind = study::ErrorKind::kTouchPeg;
  TimeNs stamp = 0;
  std::optional<std::size_t> arm;
  std::optional<std::size_t> ring;
  std::optional<std::size_t> peg;
};

/// What else happens in the task, for a display (not errors).
enum class TaskNoticeKind {
  kGrasp,      ///< an arm grasped a ring (arm, ring)
  kRelease,    ///< an arm let a ring go (arm, ring)
  kSlip,       ///< a stretched hand-off pulled the ring out of the second grasp (arm, ring)
  kPlaced,     ///< a ring came to rest on a peg (ring, peg)
  kCompleted,  ///< every ring rests on its target peg (once)
};

struct TaskNotice {
  TaskNoticeKind kind = TaskNoticeKind::kGrasp;
  TimeNs stamp = 0;
  std::optional<std::size_t> arm;
  std::optional<std::size_t> ring;
  std::optional<std::size_t> peg;
};

enum class RingState {
  kOnPeg,    ///< resting on the board around `peg`
  kHeld,     ///< in one or two grasps
  kFalling,  ///< let go: falling to the board, or sliding down onto `peg`
  kOnBoard,  ///< lying on the board (it can be picked up again)
};

struct RingStatus {
  RingState state = RingState::kOnPeg;
  /// kOnPeg: the peg it rests on; kFalling: the peg it slides onto (none: the board); kHeld: the
  /// peg its hole is still around (none once lifted clear of the peg's top).
  std::optional<std::size_t> peg;
  /// Per arm: the ring in that arm's tip frame while it holds the ring (rigid since the grasp).
  std::vector<std::optional<Pose>> T_tip_ring;
  /// The arm whose tip the ring follows while held (the first holder in a hand-off).
  std::optional<std::size_t> leader;
  Pose T_cam_ring = Pose::Identity();  ///< ring centre, z along its axis (SceneState's)

  [[nodiscard]] std::size_t holderCount() const;
};

enum class PegState {
  kUpright,
  kMoved,        ///< tilted, still standing
  kKnockedDown,  ///< lying on the board
};

struct PegStatus {
  PegState state = PegState::kUpright;
  Pose T_cam_peg = Pose::Identity();  ///< base centre, z along the peg (SceneState's)
};

class PegTransferTask {
 public:
  /// Rings and pegs start where sceneStateForLayout puts them. Throws sarpd::Error for invalid
  /// options or layout.
  explicit PegTransferTask(PegTransferLayout layout, PegTransferTaskOptions options = {},
                           std::size_t arm_count = kPegArmCount);

  /// One step at time t (never before the last step's) with the true tools, one per arm, in the
  /// camera frame. Throws sarpd::Error for a wrong number of tools or time going backwards.
  void step(TimeNs t, std::span<const ToolContact> tools);

  [[nodiscard]] const std::vector<RingStatus>& rings() const { return rings_; }
  [[nodiscard]] const std::vector<PegStatus>& pegs() const { return pegs_; }
  /// The poses to draw (SceneState::T_cam_ring, T_cam_peg).
  [[nodiscard]] std::vector<Pose> ringPoses() const;
  [[nodiscard]] std::vector<Pose> pegPoses() const;
  /// Every ring rests on its target peg and no arm holds one.
  [[nodiscard]] bool complete() const;
  /// The grasp point of a tool (grasp_depth along its jaws), camera frame.
  [[nodiscard]] Vec3 graspPoint(const ToolContact& tool) const;

  /// The errors since the last call, in order; and the other happenings.
  [[nodiscard]] std::vector<TaskEvent> takeEvents();
  [[nodiscard]] std::vector<TaskNotice> takeNotices();
  /// Every error so far, counted by kind (takeEvents does not reset them).
  [[nodiscard]] const study::ErrorCounts& errorCounts() const { return counts_; }

  [[nodiscard]] const PegTransferLayout& layout() const { return layout_; }
  [[nodiscard]] const PegTransferTaskOptions& options() const { return options_; }

 private:
  /// A contact or stretch that lasts: started at `start`, last seen at `last_seen`.
  struct Episode {
    bool active = false;
    TimeNs start = 0;
    TimeNs last_seen = 0;
    int extra_periods = 0;  ///< kStretchExtraSecond events emitted in this episode
    bool moved = false;     ///< this episode has moved its peg already
  };
  struct RingInternal {
    Episode handoff_stretch;
    Episode peg_stretch;
    double handoff_distance = 0.0;       ///< grasp points' distance at the second grasp
    Pose T_cam_rest = Pose::Identity();  ///< kFalling: where it comes to rest
  };

  void release(TimeNs t, std::size_t arm, std::size_t ring, std::span<const ToolContact> tools);
  void grasp(TimeNs t, std::size_t arm, std::span<const ToolContact> tools);
  void letFall(std::size_t ring, std::optional<std::size_t> peg);
  void handoffStretch(TimeNs t, std::size_t ring, std::span<const ToolContact> tools);
  void pegStretch(TimeNs t, std::size_t ring);
  void toolContacts(TimeNs t, std::span<const ToolContact> tools);
  void moveOrKnock(std::size_t peg, const Vec3& direction_cam, bool knock);
  /// Starts, continues or ends an episode; true when this step starts a new one.
  bool updateEpisode(Episode& e, bool present, TimeNs t) const;
  void emit(study::ErrorKind kind, TimeNs t, std::optional<std::size_t> arm,
            std::optional<std::size_t> ring, std::optional<std::size_t> peg);
  void notice(TaskNoticeKind kind, TimeNs t, std::optional<std::size_t> arm,
              std::optional<std::size_t> ring, std::optional<std::size_t> peg);
  [[nodiscard]] bool standing(std::size_t peg) const;
  /// A ring centre relative to a peg's (upright) axis: height above its base, radial offset.
  void relativeToPeg(const Vec3& p_cam, std::size_t peg, double& height, Vec3& radial) const;

  PegTransferLayout layout_;
  PegTransferTaskOptions options_;
  std::size_t arm_count_;
  Pose T_cam_board_ = Pose::Identity();
  double board_half_x_ = 0.0;
  double board_half_y_ = 0.0;
  std::vector<Pose> T_cam_peg_upright_;
  std::vector<RingStatus> rings_;
  std::vector<RingInternal> ring_internal_;
  std::vector<PegStatus> pegs_;
  std::vector<std::optional<bool>> jaw_closed_;        ///< per arm; unknown before the first step
  std::vector<std::optional<std::size_t>> held_ring_;  ///< per arm
  std::vector<std::vector<Episode>> touch_peg_;        ///< [arm][peg]
  std::vector<Episode> touch_ground_;                  ///< per arm
  std::optional<TimeNs> last_t_;
  bool completed_ = false;
  std::vector<TaskEvent> events_;
  std::vector<TaskNotice> notices_;
  study::ErrorCounts counts_{};
};

}  // namespace sarpd::sim
