#pragma once

// The world of a run (docs/world.md): the arms with their calibrated and true hand-eyes, their
// start joints and, in the realistic world, their true kinematics and dynamics; the stereo rig the
// camera has and the one it was calibrated as; the scene. A scenario (scenario.hpp) builds it
// from the simulator's options; a dataset (dataset.hpp) from its files. The console is given
// only what a console knows of it (console_setup.hpp: the calibrated hand-eyes, the calibrated
// rig); the rest renders the robot's camera and scores the metrics.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <sarpd/camera/stereo_rig.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/render/tool_mesh.hpp>
#include <sarpd/sim/ecm_world.hpp>
#include <sarpd/sim/scene_state.hpp>
#include <sarpd/sim/tissue_fold.hpp>
#include <sarpd/sim/world_look.hpp>
#include <sarpd/sim/world_options.hpp>
#include <sarpd/tracking/tracker_tool.hpp>

namespace sarpd::sim {

struct ArmSetup {
  std::string name;                               ///< dVRK's name, e.g. "PSM1"
  std::string arm_model = "PSM-Classic";          ///< kinematics::builtinArm name
  std::string tool_model = "LND400006";           ///< kinematics::builtinTool name
  Pose T_cam_base_calibrated = Pose::Identity();  ///< what the console knows
  Pose T_cam_base_true = Pose::Identity();        ///< what the camera sees
  kinematics::PsmJoints q0{};                     ///< slave and predictor start here
  /// The true wrist joints (instrument roll, wrist pitch, wrist yaw: joints 4-6) are the measured
  /// ones plus these (rad): the encoders' small offsets, which the console does not know.
  std::array<double, 3> wrist_offset_rad{};
  double jaw0 = 0.0;
  /// The realistic world: the robot's true kinematics and joint transmission (the nominal
  /// world: none, the robot is its data sheet but for wrist_offset_rad).
  std::optional<KinematicErrors> kinematic_errors;
  /// The realistic world: the slave's joints as a controller on a plant (the nominal world:
  /// none, the measured joints are the servo step's setpoint).
  std::optional<ArmDynamicsOptions> dynamics;
  /// The realistic world: the instrument as the camera sees it, when it is not the console's
  /// model (dVRK's meshes, sim/dvrk_instrument.hpp).
  std::optional<kinematics::ToolGeometry> drawn_tool;

  /// The kinematics of arm_model + tool_model (sarpd::Error for an unknown name): the console's.
  [[nodiscard]] kinematics::Psm psm() const;
  /// The robot's own: psm() with the kinematic errors, when it has them.
  [[nodiscard]] kinematics::Psm truePsm() const;
};

struct WorldSetup {
  std::string scenario;  ///< "peg-transfer", "davinci-replay"
  WorldKind kind = WorldKind::kNominal;
  /// What the cameras send (the robot converts its rendered images to grey for kGrey).
  ImageMode image_mode = ImageMode::kColour;
  std::vector<ArmSetup> arms;
  camera::StereoRig rig;  ///< the endoscope as it is: the simulator's camera renders with it
  /// The endoscope as it was calibrated: what the console reads (the realistic world's lens
  /// errors apart, the same as rig).
  camera::StereoRig rig_calibrated;
  SceneMeshes scene_meshes;
  /// The realistic world's drawn look (light, materials, background, camera electronics); none:
  /// the nominal look.
  std::optional<WorldLook> look;
  /// A fold of tissue over the board (issue 31): drawn with scene_meshes.fold at
  /// scene.T_cam_fold; its shape is kept for a dataset's ground truth.
  std::optional<TissueFoldShape> tissue_fold;
  /// The endoscope's arm, when the camera moves (issue 31, ecm_world.hpp); none: a fixed camera.
  /// The scene and each arm's hand-eyes are then in the camera of its home joints.
  std::optional<EcmSetup> ecm;
  /// The static scene at the start: board, pegs, rings where they begin; no tools.
  SceneState scene;
  /// The peg-transfer layout the scene was built from (scenario "peg-transfer"; none for the
  /// others and for datasets): the interactive task (SimulatedRobotOptions::interactive_task)
  /// needs its sizes and target pegs, which the scene's poses do not carry.
  std::optional<PegTransferLayout> peg_transfer;

  /// Each arm's kinematics, in order.
  [[nodiscard]] std::vector<kinematics::Psm> psms() const;
  /// The arms' names, in order.
  [[nodiscard]] std::vector<std::string> armNames() const;
  /// What drew the tools: dVRK's meshes when an arm has its own drawn_tool, else the console's
  /// model.
  [[nodiscard]] Instruments instruments() const;
};

/// A calibrated hand-eye for one arm, e.g. from `sarpd calibrate handeye` (its YAML).
struct ArmHandEye {
  std::string arm;
  Pose T_cam_base = Pose::Identity();
};

/// Gives the named arms these calibrated hand-eyes (what the console knows); the true ones, which
/// the camera sees, stay. Throws sarpd::Error naming an arm the world does not have.
void setCalibratedHandEyes(WorldSetup& world, const std::vector<ArmHandEye>& handeyes);

/// What the tracker knows of each arm's tool (tracking::makeTrackerTool): its name, its tool's
/// geometry from `psms` (world.psms(), in order) and the CALIBRATED hand-eye.
[[nodiscard]] std::vector<tracking::TrackerTool> trackerTools(
    const WorldSetup& world, const std::vector<kinematics::Psm>& psms);

/// The parametric meshes of each arm's tool (render::buildToolMeshes), in order.
[[nodiscard]] std::vector<std::vector<render::ToolPartMesh>> toolMeshes(
    const std::vector<kinematics::Psm>& psms);
/// The meshes the simulator's camera draws each arm's tool with: its drawn_tool when it has one,
/// else `psms`' model (world.psms(), in order).
[[nodiscard]] std::vector<std::vector<render::ToolPartMesh>> drawnToolMeshes(
    const WorldSetup& world, const std::vector<kinematics::Psm>& psms);

}  // namespace sarpd::sim
