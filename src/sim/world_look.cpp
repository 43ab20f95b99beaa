#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/world_look.hpp>
#include <sarpd/teleop/delay_channel.hpp>

namespace sarpd::sim {

namespace {

constexpr const char* kLook = "LookOptions";

void requireRange(const DrawRange& r, double lo, double hi, const char* field) {
  if (!std::isfinite(r.min) || !std::isfinite(r.max) || r.min < lo || r.max > hi || r.min > r.max)
    throw Error::inOptions(kLook, field,
                           fmt::format("must be a range within [{}, {}] with min <= max, got "
                                       "[{}, {}]",
                                       lo, hi, r.min, r.max));
}

/// One lobe of the CIE observer's fit: a Gaussian with a different width each side of its peak.
double lobe(double nm, double mu, double sigma_below, double sigma_above) {
  const double t = (nm - mu) / (nm < mu ? sigma_below : sigma_above);
  return std::exp(-0.5 * t * t);
}

/// The black body's XYZ at `kelvin`, unnormalised (5 nm steps over 380-780 nm).
Eigen::Vector3d blackBodyXyz(double kelvin) {
  constexpr double kC2 = 1.4387769e-2;  // m K, Planck's second radiation constant
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  for (double nm = 380.0; nm <= 780.0; nm += 5.0) {
    const double m = nm * 1e-9;
    const double radiance = 1.0 / (std::pow(m, 5) * (std::exp(kC2 / (m * kelvin)) - 1.0));
    const double x = 1.056 * lobe(nm, 599.8, 37.9, 31.0) + 0.362 * lobe(nm, 442.0, 16.0, 26.7) -
                     0.065 * lobe(nm, 501.1, 20.4, 26.2);
    const double y = 0.821 * lobe(nm, 568.8, 46.9, 40.5) + 0.286 * lobe(nm, 530.9, 16.3, 31.1);
    const double z = 1.217 * lobe(nm, 437.0, 11.8, 36.0) + 0.681 * lobe(nm, 459.0, 26.0, 13.8);
    xyz += radiance * Eigen::Vector3d(x, y, z);
  }
  return xyz;
}

Eigen::Vector3d linearSrgb(const Eigen::Vector3d& xyz) {
  Eigen::Matrix3d m;
  m << 3.2406, -1.5372, -0.4986, -0.9689, 1.8758, 0.0415, 0.0557, -0.2040, 1.0570;
  return (m * xyz).cwiseMax(1e-6 * xyz.y());
}

}  // namespace

std::string_view toString(Background background) {
  return background == Background::kBench ? "bench" : "tissue";
}

std::string_view toString(BackgroundChoice choice) {
  switch (choice) {
    case BackgroundChoice::kPerSeed:
      return "per-seed";
    case BackgroundChoice::kTissue:
      return "tissue";
    case BackgroundChoice::kBench:
      return "bench";
  }
  return "unknown";
}

BackgroundChoice backgroundChoiceFromName(std::string_view name, std::string_view option) {
  if (name == "per-seed") return BackgroundChoice::kPerSeed;
  if (name == "tissue") return BackgroundChoice::kTissue;
  if (name == "bench") return BackgroundChoice::kBench;
  throw Error(
      fmt::format("{}: unknown background '{}'; expected tissue, bench or per-seed", option, name));
}

void LookOptions::validate() const {
  requireRange(light_temperature_k, 1000.0, 40000.0, "light_temperature_k");
  requireRange(light_intensity, 0.05, 10.0, "light_intensity");
  requireRange(bench_grey, 0.0, 1.0, "bench_grey");
  requireRange(shaft_grey, 0.0, 1.0, "shaft_grey");
  requireRange(metal_grey, 0.0, 1.0, "metal_grey");
  requireRange(metal_shininess, 1.0, 10000.0, "metal_shininess");
  requireRange(haze_density, 0.0, 0.9, "haze_density");
  requireRange(blur_sigma_px, 0.0, 20.0, "blur_sigma_px");
  requireRange(noise_sigma, 0.0, 50.0, "noise_sigma");
  requireRange(jpeg_quality, 1.0, 100.0, "jpeg_quality");
  if (!std::isfinite(auto_exposure_target) || auto_exposure_target <= 0.0 ||
      auto_exposure_target >= 1.0)
    throw Error::inOptions(kLook, "auto_exposure_target",
                           fmt::format("must be in (0, 1), got {}", auto_exposure_target));
  requireRange(exposure_s, 0.0, 0.1, "exposure_s");
  if (exposure_instants < 3 || exposure_instants > 15 || exposure_instants % 2 == 0)
    throw Error::inOptions(kLook, "exposure_instants",
                           fmt::format("must be odd, in [3, 15], got {}", exposure_instants));
  if (!std::isfinite(white_balance_k) || white_balance_k < 1000.0 || white_balance_k > 40000.0)
    throw Error::inOptions(kLook, "white_balance_k",
                           fmt::format("must be in [1000, 40000] K, got {}", white_balance_k));
}

Eigen::Vector3f blackBodyColour(double kelvin, double white_balance_k) {
  for (const double k : {kelvin, white_balance_k})
    if (!std::isfinite(k) || k < 1000.0 || k > 40000.0)
      throw Error(
          fmt::format("blackBodyColour: a temperature must be in [1000, 40000] K, got {}", k));
  const Eigen::Vector3d light = linearSrgb(blackBodyXyz(kelvin));
  const Eigen::Vector3d white = linearSrgb(blackBodyXyz(white_balance_k));
  Eigen::Vector3d c = light.cwiseQuotient(white);
  c /= 0.2126 * c.x() + 0.7152 * c.y() + 0.0722 * c.z();
  return c.cast<float>();
}

WorldLook drawWorldLook(const LookOptions& options, std::uint64_t seed) {
  options.validate();
  WorldLook look;
  // Draws far from the other effects' streams (their own xor constants), in a fixed order.
  const std::uint64_t state = teleop::detail::splitMix64At(seed ^ 0x6c6f6f6b00000000ULL, 0);
  std::uint64_t k = 0;
  const auto unit = [&] {
    return teleop::detail::unitInterval(teleop::detail::splitMix64At(state, k++));
  };
  const auto draw = [&](const DrawRange& r) { return r.min + (r.max - r.min) * unit(); };
  const bool bench_drawn = unit() < 0.5;
  switch (options.background) {
    case BackgroundChoice::kPerSeed:
      look.background = bench_drawn ? Background::kBench : Background::kTissue;
      break;
    case BackgroundChoice::kTissue:
      look.background = Background::kTissue;
      break;
    case BackgroundChoice::kBench:
      look.background = Background::kBench;
      break;
  }
  look.bench_grey = draw(options.bench_grey);
  look.light_temperature_k = draw(options.light_temperature_k);
  look.light_intensity = draw(options.light_intensity);
  look.light_colour = blackBodyColour(look.light_temperature_k, options.white_balance_k);
  look.shaft_grey = draw(options.shaft_grey);
  look.metal_grey = draw(options.metal_grey);
  look.metal_shininess = draw(options.metal_shininess);
  const double haze = draw(options.haze_density);
  look.haze_density = options.haze ? haze : 0.0;
  look.blur_sigma_px = draw(options.blur_sigma_px);
  look.noise_sigma = draw(options.noise_sigma);
  const double quality = draw(options.jpeg_quality);
  look.jpeg_quality = options.jpeg ? static_cast<int>(std::lround(quality)) : 0;
  look.auto_exposure = options.auto_exposure;
  look.auto_exposure_target = options.auto_exposure_target;
  // Drawn last, so that every seed keeps the look it had before motion blur was added.
  const double exposure = draw(options.exposure_s);
  look.exposure_s = options.motion_blur ? exposure : 0.0;
  look.exposure_instants = options.motion_blur ? options.exposure_instants : 1;
  return look;
}

}  // namespace sarpd::sim
