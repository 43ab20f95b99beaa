#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/ik.hpp>
#include <sarpd/sim/console_setup.hpp>
#include <sarpd/sim/davinci_recording.hpp>
#include <sarpd/sim/dvrk_instrument.hpp>
#include <sarpd/sim/peg_transfer_setup.hpp>
#include <sarpd/sim/scenario.hpp>
#include <sarpd/teleop/delay_channel.hpp>

namespace sarpd::sim {

namespace {

namespace fs = std::filesystem;
constexpr const char* kOptions = "ScenarioOptions";

/// A unit vector from two uniform draws (uniform on the sphere), platform-independent.
Vec3 unitVector(std::uint64_t seed, std::uint64_t index) {
  const double z =
      2.0 * teleop::detail::unitInterval(teleop::detail::splitMix64At(seed, index)) - 1.0;
  const double phi = 2.0 * std::numbers::pi *
                     teleop::detail::unitInterval(teleop::detail::splitMix64At(seed, index + 1));
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

Scenario pegTransfer(const ScenarioOptions& o, const camera::StereoRig& rig) {
  PegTransferOperatorOptions operator_options;
  operator_options.seed = o.seed;
  Scenario s;
  s.peg_transfer.emplace(defaultPegTransferSetup(), operator_options);
  const PegTransferOperator& op = *s.peg_transfer;
  const PegTransferSetup& setup = op.setup();
  s.world.scenario = "peg-transfer";
  s.world.rig = rig;
  s.world.rig_calibrated = rig;
  s.world.scene_meshes = sceneMeshesForLayout(setup.layout);
  s.world.scene = sceneStateForLayout(setup.layout);
  if (o.tissue_fold) {
    s.world.tissue_fold = o.tissue_fold;
    s.world.scene_meshes.fold = tissueFoldMesh(*o.tissue_fold);
    s.world.scene.T_cam_fold.push_back(s.world.scene.T_cam_board * boardFromFold(*o.tissue_fold));
  }
  s.world.peg_transfer = setup.layout;
  s.events = op.events();
  s.length = op.duration();
  if (o.ecm == EcmMode::kScripted)
    s.world.ecm =
        scriptedEcm(o.seed, teleop::nsToSeconds(s.length), rig.T_right_left.translation().norm(),
                    o.world.kind == WorldKind::kRealistic);
  for (std::size_t a = 0; a < kPegArmCount; ++a) {
    const PegTransferArm& arm = setup.arms[a];
    ArmSetup out;
    out.name = arm.name;
    out.arm_model = arm.arm_model;
    out.tool_model = arm.tool_model;
    out.T_cam_base_calibrated = arm.T_cam_base;
    out.T_cam_base_true = trueHandEye(arm.T_cam_base, 1e-3 * o.handeye_error_mm,
                                      o.handeye_error_deg * std::numbers::pi / 180.0, o.seed, a);
    out.wrist_offset_rad = wristOffsets(o.wrist_offset_deg * std::numbers::pi / 180.0, o.seed, a);
    const teleop::SlaveTarget initial = op.initialTarget(static_cast<PegArm>(a));
    out.jaw0 = initial.jaw;
    const kinematics::IkResult q0 = kinematics::ik(out.psm(), initial.T_base_tip, {});
    if (q0.status == kinematics::IkStatus::kUnreachable)
      throw Error(fmt::format("peg-transfer: the start pose of {} is unreachable", arm.name));
    out.q0 = q0.q;
    s.world.arms.push_back(out);
  }
  return s;
}

/// The one file in `dir` whose name starts with `prefix` and ends in .xml.
fs::path findRecording(const fs::path& dir, const std::string& prefix) {
  std::vector<fs::path> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with(prefix) && name.ends_with(".xml")) found.push_back(entry.path());
  }
  if (ec) throw Error::inFile(dir.string(), "", fmt::format("cannot list: {}", ec.message()));
  if (found.size() != 1)
    throw Error::inFile(dir.string(), "",
                        fmt::format("expected one {}*.xml (the recorded da Vinci motion), found {}",
                                    prefix, found.size()));
  return found.front();
}

Scenario davinciReplay(const ScenarioOptions& o, const camera::StereoRig& rig) {
  const fs::path dir =
      o.davinci_recording.empty() ? o.calibration.parent_path() : o.davinci_recording;
  const fs::path handeye = dir / "out_handeye_data.xml";
  Scenario s;
  s.world.scenario = "davinci-replay";
  s.world.rig = rig;
  s.world.rig_calibrated = rig;
  double far_tip_z = 0.0;
  for (const auto& [name, key] : {std::pair{"PSM1", "psm1"}, std::pair{"PSM2", "psm2"}}) {
    const DavinciRecording recording =
        readDavinciRecording(findRecording(dir, fmt::format("sim-{}-", name)), handeye, key);
    ArmSetup arm;
    arm.name = name;
    const kinematics::Psm psm = arm.psm();
    DavinciReplay replay = replayDavinciRecording(recording, psm);
    arm.T_cam_base_calibrated = recording.T_cam_base;
    arm.T_cam_base_true =
        trueHandEye(recording.T_cam_base, 1e-3 * o.handeye_error_mm,
                    o.handeye_error_deg * std::numbers::pi / 180.0, o.seed, s.world.arms.size());
    arm.wrist_offset_rad =
        wristOffsets(o.wrist_offset_deg * std::numbers::pi / 180.0, o.seed, s.world.arms.size());
    arm.q0 = replay.q.front();
    arm.jaw0 = replay.jaw.front();
    for (const Pose& T : recording.T_base_tip)
      far_tip_z = std::max(far_tip_z, (recording.T_cam_base * T).translation().z());
    s.length = std::max(s.length, replay.duration());
    s.world.arms.push_back(arm);
    s.davinci.push_back(std::move(replay));
  }
  // No board, pegs or rings: the recorded scene was tissue. The tissue plane lies under an
  // (undrawn) board frame facing the camera just beyond the furthest recorded tip, so that the
  // tools move in front of it.
  s.world.scene.T_cam_board = Pose::Identity();
  s.world.scene.T_cam_board.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  s.world.scene.T_cam_board.translation() = Vec3(0.0, 0.0, far_tip_z + 0.01);
  return s;
}

}  // namespace

const std::vector<std::string>& scenarioNames() {
  static const std::vector<std::string> names{"peg-transfer", "davinci-replay"};
  return names;
}

void ScenarioOptions::validate() const {
  const auto& names = scenarioNames();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw Error::inOptions(
        kOptions, "name",
        fmt::format("unknown scenario '{}'; expected one of: {}", name, fmt::join(names, ", ")));
  if (!std::isfinite(handeye_error_mm) || handeye_error_mm < 0.0 || handeye_error_mm > 100.0)
    throw Error::inOptions(kOptions, "handeye_error_mm",
                           fmt::format("must be in [0, 100] mm, got {}", handeye_error_mm));
  if ((image_width == 0) != (image_height == 0) || image_width < 0 || image_height < 0 ||
      image_width > 7680 || image_height > 4320)
    throw Error::inOptions(kOptions, "image_width",
                           fmt::format("image size {}x{}: both 0 (the calibration's) or both in "
                                       "1..7680 x 1..4320",
                                       image_width, image_height));
  if (!std::isfinite(wrist_offset_deg) || wrist_offset_deg < 0.0 || wrist_offset_deg > 10.0)
    throw Error::inOptions(kOptions, "wrist_offset_deg",
                           fmt::format("must be in [0, 10] deg, got {}", wrist_offset_deg));
  if (tissue_fold) {
    tissue_fold->validate();
    if (name != "peg-transfer")
      throw Error::inOptions(kOptions, "tissue_fold",
                             fmt::format("the fold lies over the peg board: scenario peg-transfer "
                                         "only, not '{}'",
                                         name));
  }
  if (ecm == EcmMode::kScripted && name != "peg-transfer")
    throw Error::inOptions(kOptions, "ecm",
                           fmt::format("the scripted camera control re-frames the peg transfer: "
                                       "scenario peg-transfer only, not '{}'",
                                       name));
  if (!std::isfinite(handeye_error_deg) || handeye_error_deg < 0.0 || handeye_error_deg > 90.0)
    throw Error::inOptions(kOptions, "handeye_error_deg",
                           fmt::format("must be in [0, 90] deg, got {}", handeye_error_deg));
  if (calibration.empty())
    throw Error::inOptions(kOptions, "calibration", "the endoscope calibration file is not set");
  world.validate();
}

std::unique_ptr<CommandSource> Scenario::commands() const {
  if (peg_transfer) return std::make_unique<PegTransferCommands>(*peg_transfer, world.ecm);
  return std::make_unique<DavinciCommands>(davinci);
}

std::vector<console::ConsoleArm> Scenario::consoleArms() const {
  if (!peg_transfer) return sim::consoleArms(world);  // the targets are the recording's
  std::vector<teleop::TeleopMappingOptions> mappings;
  std::vector<teleop::SlaveTarget> starts;
  for (std::size_t a = 0; a < kPegArmCount; ++a) {
    mappings.push_back(peg_transfer->setup().arms[a].mapping);
    starts.push_back(peg_transfer->initialTarget(static_cast<PegArm>(a)));
  }
  return sim::consoleArms(world, mappings, starts);
}

Scenario makeScenario(const ScenarioOptions& options) {
  options.validate();
  camera::StereoRig rig = camera::readOpenCvStereoCalibration(options.calibration, 1e-3);
  if (options.image_width > 0) rig = rig.resampled(options.image_width, options.image_height);
  Scenario s =
      options.name == "davinci-replay" ? davinciReplay(options, rig) : pegTransfer(options, rig);
  setCalibratedHandEyes(s.world, options.calibrated_handeyes);
  applyWorldEffects(s.world, options.world, options.seed);
  return s;
}

void applyWorldEffects(WorldSetup& world, const WorldOptions& options, std::uint64_t seed) {
  options.validate();
  world.kind = options.kind;
  world.image_mode = options.image_mode;
  if (!options.realistic()) return;
  for (std::size_t a = 0; a < world.arms.size(); ++a) {
    ArmSetup& arm = world.arms[a];
    if (options.kinematic_errors) {
      arm.kinematic_errors = drawKinematicErrors(options.kinematics, seed, a);
      arm.wrist_offset_rad = {};  // the errors' joint offsets include the wrist's
    }
    if (options.slave_dynamics) arm.dynamics = armDynamics(options, seed, a);
    if (options.instruments == Instruments::kDvrkMeshes)
      arm.drawn_tool = dvrkInstrumentGeometry(arm.psm().tool(), shippedDataDir() / "dvrk-model");
  }
  if (options.lens_errors) world.rig = trueRig(world.rig_calibrated, options.lens, seed);
  if (options.look.enabled) world.look = drawWorldLook(options.look, seed);
}

std::array<double, 3> wristOffsets(double max_rad, std::uint64_t seed, std::size_t arm) {
  // Indices far from trueHandEye's (4 per arm), so the two draws never share a number.
  std::array<double, 3> out{};
  for (std::size_t k = 0; k < 3; ++k) {
    const std::uint64_t index = 1000 + 3 * static_cast<std::uint64_t>(arm) + k;
    out[k] = max_rad *
             (2.0 * teleop::detail::unitInterval(teleop::detail::splitMix64At(seed, index)) - 1.0);
  }
  return out;
}

Pose poseWithError(const Pose& T, double error_m, double error_rad, std::uint64_t seed,
                   std::size_t index) {
  const std::uint64_t base = 4 * static_cast<std::uint64_t>(index);
  Pose T_error = Pose::Identity();
  T_error.translation() = error_m * unitVector(seed, base);
  T_error.linear() = Eigen::AngleAxisd(error_rad, unitVector(seed, base + 2)).toRotationMatrix();
  return T * T_error;
}

Pose trueHandEye(const Pose& T_cam_base_calibrated, double error_m, double error_rad,
                 std::uint64_t seed, std::size_t arm) {
  return poseWithError(T_cam_base_calibrated, error_m, error_rad, seed, arm);
}

}  // namespace sarpd::sim
