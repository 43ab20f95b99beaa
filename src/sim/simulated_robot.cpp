#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/render/tool_mesh.hpp>
#include <sarpd/sim/simulated_robot.hpp>
#include <sarpd/teleop/delay_channel.hpp>

namespace sarpd::sim {

namespace {

SimulatedRobotOptions validated(SimulatedRobotOptions options) {
  options.validate();
  return options;
}

/// The world's scene meshes, with the flap's when the run has occlusions.
SceneMeshes withOccluder(SceneMeshes meshes, const SimulatedRobotOptions& options) {
  if (!options.occlusions.empty()) meshes.occluder = occluderMesh(options.occluder);
  return meshes;
}

/// The camera's look: the nominal one, or the realistic world's drawn look (world_look.hpp).
EndoscopeLookOptions cameraLook(const std::optional<WorldLook>& drawn, std::uint64_t seed) {
  EndoscopeLookOptions look;
  look.seed = seed;
  if (!drawn) return look;
  look.light_intensity *= drawn->light_intensity;
  look.light_colour = drawn->light_colour;
  const auto grey = [](double g) { return Eigen::Vector3f::Constant(static_cast<float>(g)); };
  look.shaft_colour = grey(drawn->shaft_grey);
  // Steel is a touch blue, as the nominal look's.
  look.metal_colour = grey(drawn->metal_grey) + Eigen::Vector3f(-0.01F, 0.0F, 0.02F);
  look.metal_shininess = drawn->metal_shininess;
  look.blur_sigma_px = drawn->blur_sigma_px;
  look.noise_sigma = drawn->noise_sigma;
  if (drawn->background == Background::kBench) {
    // A plain bench: an even albedo with faint unevenness, dull, no vessels.
    look.tissue_colour = grey(drawn->bench_grey);
    look.tissue_veins = 0;
    look.tissue_mottle = 0.04;
    look.tissue_pale_patches = 0.0;
    look.tissue_specular = 0.1;
  }
  return look;
}

}  // namespace

TimeNs frameTime(std::uint64_t k, double rate_hz) {
  return static_cast<TimeNs>(std::llround(static_cast<double>(k) * 1e9 / rate_hz));
}

void SimulatedRobotOptions::validate() const {
  if (!std::isfinite(frame_rate_hz) || frame_rate_hz <= 0.0 || frame_rate_hz > 240.0)
    throw Error::inOptions("SimulatedRobotOptions", "frame_rate_hz",
                           fmt::format("must be in (0, 240] Hz, got {}", frame_rate_hz));
  if (half_delay < 0)
    throw Error::inOptions("SimulatedRobotOptions", "half_delay",
                           fmt::format("must be >= 0, got {} ns", half_delay));
  for (const OcclusionWindow& w : occlusions)
    w.validate();
  occluder.validate();
  task.validate();
}

SimulatedRobot::SimulatedRobot(const WorldSetup& world, std::vector<PegTransferEvent> events,
                               SimulatedRobotOptions options)
    : options_(validated(options)),
      psms_(world.psms()),
      camera_(world.rig, drawnToolMeshes(world, psms_), withOccluder(world.scene_meshes, options_),
              cameraLook(world.look, options.seed)),
      world_(world.scene),
      image_mode_(world.image_mode),
      events_(std::move(events)),
      ring_holder_(world.scene.T_cam_ring.size()),
      T_tip_ring_(world.scene.T_cam_ring.size(), Pose::Identity()) {
  if (world.look) electronics_.emplace(*world.look, options_.seed);
  if (world.ecm) {
    world.ecm->validate();
    ecm_.emplace(*world.ecm);
  }
  look_ = world.look;
  fx_px_ = world.rig.left.K.fx;
  for (std::size_t a = 0; a < world.arms.size(); ++a) {
    T_cam_base_true_.push_back(world.arms[a].T_cam_base_true);
    wrist_offsets_.push_back(world.arms[a].wrist_offset_rad);
    slaves_.emplace_back(psms_[a], teleop::SimulatedPsmOptions{}, world.arms[a].q0,
                         world.arms[a].jaw0);
    true_psms_.push_back(world.arms[a].truePsm());
    dynamics_.emplace_back();
    if (world.arms[a].dynamics)
      dynamics_.back().emplace(*world.arms[a].dynamics, world.arms[a].q0,
                               teleop::detail::splitMix64At(options_.seed, 0x656e63 + a));
    transmission_.emplace_back();
    if (world.arms[a].kinematic_errors)
      transmission_.back().emplace(*world.arms[a].kinematic_errors, world.arms[a].q0);
  }
  const std::vector<std::string> arm_names = world.armNames();
  for (const OcclusionWindow& w : options_.occlusions)
    occluded_arm_.push_back(occludedArmIndex(w, arm_names));
  std::stable_sort(events_.begin(), events_.end(),
                   [](const auto& x, const auto& y) { return x.stamp < y.stamp; });
  if (options_.interactive_task) {
    if (!world.peg_transfer)
      throw Error::inOptions(
          "SimulatedRobotOptions", "interactive_task",
          fmt::format("needs a world with a peg-transfer layout (scenario \"peg-transfer\"), got "
                      "scenario \"{}\"",
                      world.scenario));
    const PegTransferLayout& layout = *world.peg_transfer;
    if (layout.ring_start_cam.size() != world_.T_cam_ring.size() ||
        layout.pegs_cam.size() != world_.T_cam_peg.size())
      throw Error(
          fmt::format("SimulatedRobot: the peg-transfer layout has {} rings and {} pegs, "
                      "the scene {} and {}",
                      layout.ring_start_cam.size(), layout.pegs_cam.size(),
                      world_.T_cam_ring.size(), world_.T_cam_peg.size()));
    task_.emplace(layout, options_.task, slaves_.size());
    world_.T_cam_ring = task_->ringPoses();
    world_.T_cam_peg = task_->pegPoses();
  }
}

std::vector<TaskEvent> SimulatedRobot::takeTaskEvents() {
  return task_ ? task_->takeEvents() : std::vector<TaskEvent>{};
}

std::vector<TaskNotice> SimulatedRobot::takeTaskNotices() {
  return task_ ? task_->takeNotices() : std::vector<TaskNotice>{};
}

void SimulatedRobot::resetTask() {
  if (!task_) return;
  PegTransferLayout layout = task_->layout();  // emplace destroys the old task first
  task_.emplace(std::move(layout), options_.task, slaves_.size());
  world_.T_cam_ring = task_->ringPoses();
  world_.T_cam_peg = task_->pegPoses();
}

void SimulatedRobot::command(const std::vector<teleop::SlaveTarget>& targets, TimeNs /*t*/) {
  if (targets.size() != slaves_.size())
    throw Error(
        fmt::format("SimulatedRobot: {} targets for {} arms", targets.size(), slaves_.size()));
  for (std::size_t a = 0; a < slaves_.size(); ++a)
    slaves_[a].servo(targets[a]);
}

void SimulatedRobot::commandCamera(const kinematics::EcmJoints& q, TimeNs /*t*/) {
  if (!ecm_) RobotSide::commandCamera(q, 0);
  ecm_->command(q);
}

void SimulatedRobot::advance(TimeNs t) {
  if (ecm_) ecm_->advance(teleop::nsToSeconds(t - last_t_));
  for (std::size_t a = 0; a < slaves_.size(); ++a) {
    slaves_[a].step(teleop::nsToSeconds(t - last_t_));
    if (dynamics_[a]) {
      dynamics_[a]->setSetpoint(slaves_[a].setpointJoints());
      dynamics_[a]->advance(t);
    }
    // The wrist's play follows the motors as they move.
    if (transmission_[a]) (void)transmission_[a]->trueJoints(motorJoints(a));
  }
  last_t_ = t;
}

std::vector<SceneState> SimulatedRobot::exposureInstants(
    TimeNs t, const std::vector<kinematics::PsmJoints>& q_true) const {
  if (!look_ || look_->exposure_s <= 0.0 || look_->exposure_instants < 3 || !last_frame_ ||
      t <= last_frame_->t || last_frame_->q.size() != q_true.size())
    return {world_};
  const double dt = teleop::nsToSeconds(t - last_frame_->t);
  const int n = look_->exposure_instants;
  // The tools at time t + tau: their joints and jaws moved at the last frame interval's rates.
  const auto toolsAt = [&](double tau) {
    std::vector<ToolSceneState> tools = world_.tools;
    for (std::size_t a = 0; a < tools.size() && a < q_true.size(); ++a) {
      kinematics::PsmJoints q = q_true[a];
      for (std::size_t k = 0; k < q.size(); ++k)
        q[k] += tau * (q_true[a][k] - last_frame_->q[a][k]) / dt;
      const double jaw = slaves_[a].measuredJaw();
      tools[a].fk = true_psms_[a].fk(q, jaw + tau * (jaw - last_frame_->jaw[a]) / dt);
    }
    return tools;
  };
  const double half = 0.5 * look_->exposure_s;
  const std::vector<ToolSceneState> first = toolsAt(-half);
  const std::vector<ToolSceneState> last = toolsAt(half);
  double blur_px = 0.0;  // how far a tip moves over the exposure, in the image
  for (std::size_t a = 0; a < first.size(); ++a) {
    const geometry::Vec3 p0 = first[a].T_cam_base * first[a].fk.T_base_tip().translation();
    const geometry::Vec3 p1 = last[a].T_cam_base * last[a].fk.T_base_tip().translation();
    const double z = std::max(0.01, 0.5 * (p0.z() + p1.z()));
    blur_px = std::max(blur_px, fx_px_ * (p1 - p0).norm() / z);
  }
  if (!std::isfinite(blur_px) || blur_px < 0.5) return {world_};
  std::vector<SceneState> out(static_cast<std::size_t>(n), world_);
  const std::vector<std::optional<std::size_t>> holders = ringHolders();
  for (int i = 0; i < n; ++i) {
    if (2 * i + 1 == n) continue;  // the middle instant is the frame's own scene
    SceneState& instant = out[static_cast<std::size_t>(i)];
    // The exposure's ends were drawn above to size the blur.
    const double tau = look_->exposure_s * (static_cast<double>(i) / (n - 1) - 0.5);
    instant.tools = i == 0 ? first : i + 1 == n ? last : toolsAt(tau);
    // A held ring moves with its holder's tip, and is blurred as the tool is.
    instant.T_cam_ring = ringsCarriedTo(world_, instant.tools, holders);
  }
  return out;
}

std::vector<std::optional<std::size_t>> SimulatedRobot::ringHolders() const {
  if (!task_) return ring_holder_;
  std::vector<std::optional<std::size_t>> out;
  for (const RingStatus& ring : task_->rings())
    out.push_back(ring.state == RingState::kHeld ? ring.leader : std::nullopt);
  return out;
}

kinematics::PsmJoints SimulatedRobot::motorJoints(std::size_t a) const {
  return dynamics_[a] ? dynamics_[a]->position() : slaves_[a].measuredJoints();
}

std::optional<TimeNs> SimulatedRobot::nextFrameTime() const {
  return frameTime(next_frame_, options_.frame_rate_hz);
}

RobotFrame SimulatedRobot::capture(TimeNs t) {
  // In real time the robot may be late: frames due before t are skipped, this one is the latest.
  while (frameTime(next_frame_ + 1, options_.frame_rate_hz) <= t)
    ++next_frame_;
  const std::size_t arms = slaves_.size();
  std::vector<Pose> T_cam_tip_true(arms);
  world_.tools.clear();
  std::vector<kinematics::PsmJoints> q_true(arms);
  for (std::size_t a = 0; a < arms; ++a) {
    if (transmission_[a]) {
      q_true[a] = transmission_[a]->trueJoints(motorJoints(a));
    } else {
      q_true[a] = motorJoints(a);
      for (std::size_t k = 0; k < 3; ++k)
        q_true[a][3 + k] += wrist_offsets_[a][k];
    }
    ToolSceneState tool;
    tool.fk = true_psms_[a].fk(q_true[a], slaves_[a].measuredJaw());
    tool.T_cam_base = T_cam_base_true_[a];
    T_cam_tip_true[a] = T_cam_base_true_[a] * tool.fk.T_base_tip();
    world_.tools.push_back(tool);
  }
  world_.T_cam_occluder.clear();
  std::vector<bool> occluded(arms, false);
  for (std::size_t k = 0; k < options_.occlusions.size(); ++k) {
    const std::size_t a = occluded_arm_[k];
    if (!options_.occlusions[k].activeAt(teleop::nsToSeconds(t))) continue;
    occluded[a] = true;
    world_.T_cam_occluder.push_back(
        occluderPoseHiding(world_.tools[a].fk, T_cam_base_true_[a], options_.occluder));
  }
  if (task_) {
    // The task sees what the camera sees: the true joints (with the wrist offsets) through the
    // true hand-eye.
    std::vector<ToolContact> contacts;
    for (std::size_t a = 0; a < arms; ++a)
      contacts.push_back(
          toolContact(world_.tools[a].fk, T_cam_base_true_[a], psms_[a].tool().geometry));
    task_->step(t, contacts);
    world_.T_cam_ring = task_->ringPoses();
    world_.T_cam_peg = task_->pegPoses();
  } else {
    // Grasps and releases happen on the robot d/2 after the operator's time of the event.
    while (next_event_ < events_.size() && events_[next_event_].stamp + options_.half_delay <= t) {
      const PegTransferEvent& e = events_[next_event_++];
      const std::size_t a = index(e.arm);
      if (e.ring >= world_.T_cam_ring.size() || a >= arms) continue;
      if (e.kind == PegTransferEvent::Kind::kGrasp) {
        ring_holder_[e.ring] = a;
        T_tip_ring_[e.ring] = T_cam_tip_true[a].inverse() * world_.T_cam_ring[e.ring];
      } else if (ring_holder_[e.ring] == a) {
        ring_holder_[e.ring].reset();
      }
    }
    for (std::size_t r = 0; r < world_.T_cam_ring.size(); ++r) {
      if (ring_holder_[r]) world_.T_cam_ring[r] = T_cam_tip_true[*ring_holder_[r]] * T_tip_ring_[r];
    }
  }
  world_.frame_index = next_frame_;

  const EndoscopeOutputs outputs =
      options_.silhouettes ? EndoscopeOutputs::kImagesAndSilhouettes : EndoscopeOutputs::kImages;
  // The scene is kept in the camera of the ECM's home joints; the camera sees it from where the
  // ECM is now (the same over the exposure: the camera's own motion does not blur).
  const Pose T_cam_camhome = ecm_ ? ecm_->cameraFromHome() : Pose::Identity();
  std::vector<SceneState> exposure = exposureInstants(t, q_true);
  if (ecm_)
    for (SceneState& instant : exposure)
      instant = seenFrom(instant, T_cam_camhome);
  const SceneState seen = ecm_ ? seenFrom(world_, T_cam_camhome) : world_;
  SimFrame image = exposure.size() > 1 ? camera_.renderExposure(exposure, outputs)
                                       : camera_.render(seen, outputs);
  last_frame_ = LastFrame{t, q_true, {}};
  for (std::size_t a = 0; a < arms; ++a)
    last_frame_->jaw.push_back(slaves_[a].measuredJaw());
  if (electronics_ && !image.left.empty())
    electronics_->process(image.left, image.right, next_frame_);
  RobotFrame out;
  out.index = next_frame_;
  out.stamp = t;
  if (image_mode_ == ImageMode::kGrey) {
    // A mono camera: the sensor's one channel, as a rectified grey pipeline sends it.
    cv::cvtColor(image.left, out.left, cv::COLOR_BGR2GRAY);
    cv::cvtColor(image.right, out.right, cv::COLOR_BGR2GRAY);
  } else {
    out.left = std::move(image.left);
    out.right = std::move(image.right);
  }
  for (std::size_t a = 0; a < arms; ++a) {
    out.q.push_back(dynamics_[a] ? dynamics_[a]->measure() : slaves_[a].measuredJoints());
    out.jaw.push_back(slaves_[a].measuredJaw());
    if (dynamics_[a]) out.q_setpoint.push_back(slaves_[a].setpointJoints());
    out.truth.q.push_back(q_true[a]);
    out.truth.jaw.push_back(slaves_[a].measuredJaw());
    out.truth.p_tip_cam.push_back(T_cam_camhome * T_cam_tip_true[a].translation());
  }
  if (ecm_) {
    out.q_ecm = ecm_->joints();
    out.q_ecm_setpoint = ecm_->setpoint();
  }
  out.truth.tool_masks_left = std::move(image.tool_masks_left);
  out.truth.occluded = std::move(occluded);
  out.truth.scene = seen;
  ++next_frame_;
  return out;
}

}  // namespace sarpd::sim
