#include <cmath>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/world_options.hpp>
#include <sarpd/teleop/delay_channel.hpp>

namespace sarpd::sim {

std::string_view toString(WorldKind kind) {
  switch (kind) {
    case WorldKind::kNominal:
      return "nominal";
    case WorldKind::kRealistic:
      return "realistic";
  }
  return "unknown";
}

std::string_view toString(ImageMode mode) {
  switch (mode) {
    case ImageMode::kColour:
      return "colour";
    case ImageMode::kGrey:
      return "grey";
  }
  return "unknown";
}

ImageMode imageModeFromName(std::string_view name, std::string_view option) {
  if (name == "colour") return ImageMode::kColour;
  if (name == "grey") return ImageMode::kGrey;
  throw Error(fmt::format("{}: unknown image mode '{}'; expected colour or grey", option, name));
}

std::string_view toString(Instruments instruments) {
  switch (instruments) {
    case Instruments::kConsoleModel:
      return "console";
    case Instruments::kDvrkMeshes:
      return "dvrk";
  }
  return "unknown";
}

Instruments instrumentsFromName(std::string_view name, std::string_view option) {
  if (name == "console") return Instruments::kConsoleModel;
  if (name == "dvrk") return Instruments::kDvrkMeshes;
  throw Error(fmt::format("{}: unknown instruments '{}'; expected console or dvrk", option, name));
}

WorldKind worldKindFromName(std::string_view name, std::string_view option) {
  if (name == "nominal") return WorldKind::kNominal;
  if (name == "realistic") return WorldKind::kRealistic;
  throw Error(fmt::format("{}: unknown world '{}'; expected realistic or nominal", option, name));
}

void WorldOptions::validate() const {
  try {
    dynamics.validate();
    kinematics.validate();
    lens.validate();
    look.validate();
  } catch (const Error& e) {
    throw Error(fmt::format("WorldOptions: {}", e.what()));
  }
  if (!std::isfinite(dynamics_spread) || dynamics_spread < 0.0 || dynamics_spread > 0.9)
    throw Error::inOptions("WorldOptions", "dynamics_spread",
                           fmt::format("must be in [0, 0.9], got {}", dynamics_spread));
}

ArmDynamicsOptions armDynamics(const WorldOptions& options, std::uint64_t seed, std::size_t arm) {
  ArmDynamicsOptions out = options.dynamics;
  const std::uint64_t state = teleop::detail::splitMix64At(seed ^ 0x64796e0000000000ULL, arm);
  std::uint64_t k = 0;
  const auto factor = [&] {
    return 1.0 +
           options.dynamics_spread *
               (2.0 * teleop::detail::unitInterval(teleop::detail::splitMix64At(state, k++)) - 1.0);
  };
  for (std::size_t j = 0; j < out.joints.size(); ++j) {
    out.joints[j].inertia *= factor();
    out.joints[j].coulomb *= factor();
    out.encoder_noise[j] *= factor();
  }
  return out;
}

}  // namespace sarpd::sim
