#pragma once

// Which world the simulator runs (issue 29). The nominal world is built from the console's own
// parts: its slave is the predictor's servo step with no lag, its kinematics and lens are the
// console's, only the hand-eye and the wrist's encoders are off. The realistic world has effects
// the console does not model, each with an option of its own and drawn from the seed:
//   - the slave's dynamics (arm_dynamics.hpp): dVRK's joint PIDs on a plant, lag, overshoot,
//     torque and velocity limits, encoder quantisation and noise;
//   - the robot's kinematic errors (kinematic_errors.hpp): DH offsets and lengths, the
//     insertion's scale, the wrist's coupling and backlash;
//   - the endoscope's calibration errors (lens_errors.hpp): focal length, k1, baseline;
//   - the images' look (world_look.hpp): light, materials, background, smoke, the camera's
//     exposure control, noise and JPEG.
// The console reads the same files in both; only what the camera sees and the robot does differ.

#include <string>
#include <string_view>
#include <vector>

#include <sarpd/sim/arm_dynamics.hpp>
#include <sarpd/sim/kinematic_errors.hpp>
#include <sarpd/sim/lens_errors.hpp>
#include <sarpd/sim/world_look.hpp>

namespace sarpd::sim {

enum class WorldKind { kNominal, kRealistic };

/// What the endoscope's cameras send: colour (BGR) or grey (a rectified mono pipeline's
/// single-channel images, mono8 on ROS). Either world may have either.
enum class ImageMode { kColour, kGrey };

/// How the realistic world draws the instruments: with the console's own parametric model, or
/// with dVRK's meshes (sim/dvrk_instrument.hpp), which the console does not have.
enum class Instruments { kConsoleModel, kDvrkMeshes };
/// "console", "dvrk".
[[nodiscard]] std::string_view toString(Instruments instruments);
[[nodiscard]] Instruments instrumentsFromName(std::string_view name, std::string_view option);

/// "colour", "grey".
[[nodiscard]] std::string_view toString(ImageMode mode);
/// The mode of a name; sarpd::Error naming `option` and the names for another.
[[nodiscard]] ImageMode imageModeFromName(std::string_view name, std::string_view option);

/// "nominal", "realistic".
[[nodiscard]] std::string_view toString(WorldKind kind);
/// The kind of a name; sarpd::Error naming `option` and the names for another.
[[nodiscard]] WorldKind worldKindFromName(std::string_view name, std::string_view option);

struct WorldOptions {
  WorldKind kind = WorldKind::kNominal;
  ImageMode image_mode = ImageMode::kColour;  ///< in either world
  // The realistic world's effects, each switchable (ignored in the nominal world).
  bool slave_dynamics = true;
  bool kinematic_errors = true;
  bool lens_errors = true;
  ArmDynamicsOptions dynamics = dvrkLikeArmDynamics();
  /// Each arm's inertias, friction and encoder noise scaled by a factor in [1 - spread, 1 + spread]
  /// drawn from the seed: no two arms, no two seeds alike.
  double dynamics_spread = 0.3;
  KinematicErrorOptions kinematics;
  LensErrorOptions lens;
  LookOptions look;
  Instruments instruments = Instruments::kConsoleModel;

  [[nodiscard]] bool realistic() const { return kind == WorldKind::kRealistic; }
  /// Throws sarpd::Error::inOptions("WorldOptions", field, ...) (and the nested options').
  void validate() const;
};

/// Arm `arm`'s dynamics in `options`' world for `seed` (the spread applied).
[[nodiscard]] ArmDynamicsOptions armDynamics(const WorldOptions& options, std::uint64_t seed,
                                             std::size_t arm);

}  // namespace sarpd::sim
