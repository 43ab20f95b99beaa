#pragma once

// How the realistic world's endoscope images look (issue 29), drawn per seed: a light of its own
// colour temperature and intensity, a tissue or lab-bench background, instruments of varying
// finish, smoke, and the camera's electronics (auto-exposure, sensor noise, JPEG). None of it is
// known to the console, which keeps its own palette-free model of the tools. docs/world.md gives
// each range and where it comes from.

#include <cstdint>
#include <string_view>

#include <Eigen/Core>

namespace sarpd::sim {

/// What lies behind the board: wet tissue (a textured, veined plane) or a plain lab bench, white
/// or grey, as in many dVRK experiments.
enum class Background { kTissue, kBench };
/// "tissue", "bench".
[[nodiscard]] std::string_view toString(Background background);

/// The option: one background for every seed, or one drawn per seed (half tissue, half bench).
enum class BackgroundChoice { kPerSeed, kTissue, kBench };
/// "per-seed", "tissue", "bench"; sarpd::Error naming `option` for another.
[[nodiscard]] BackgroundChoice backgroundChoiceFromName(std::string_view name,
                                                        std::string_view option);
[[nodiscard]] std::string_view toString(BackgroundChoice choice);

/// A closed range [min, max] a parameter is drawn from, uniformly.
struct DrawRange {
  double min = 0.0;
  double max = 0.0;
};

/// The realistic world's look: which effects apply and the ranges they are drawn from.
struct LookOptions {
  bool enabled = true;  ///< off: the nominal world's look (tissue, neutral light, fixed camera)
  BackgroundChoice background = BackgroundChoice::kPerSeed;
  DrawRange light_temperature_k{3000.0, 6500.0};  ///< halogen to xenon
  DrawRange light_intensity{0.7, 1.4};            ///< times the nominal light's
  DrawRange bench_grey{0.55, 0.92};               ///< the bench's albedo: grey to white
  DrawRange shaft_grey{0.06, 0.22};               ///< the shaft's plastic or anodised tube
  DrawRange metal_grey{0.45, 0.70};               ///< the clevis's and jaws' steel
  DrawRange metal_shininess{24.0, 96.0};          ///< brushed to polished
  bool haze = true;
  DrawRange haze_density{0.0, 0.2};  ///< the veil's strength where the smoke is thickest
  DrawRange blur_sigma_px{0.5, 1.2};
  DrawRange noise_sigma{2.0, 6.0};  ///< grey levels
  bool jpeg = true;
  DrawRange jpeg_quality{70.0, 95.0};
  bool auto_exposure = true;
  double auto_exposure_target = 0.42;  ///< the mean brightness the exposure control keeps, 0..1
  /// Motion blur: the sensor integrates over an exposure of this length, centred on the frame's
  /// stamp (an endoscope at 30 Hz exposes for 1/120 to 1/50 s).
  bool motion_blur = true;
  DrawRange exposure_s{0.008, 0.020};
  /// The renders averaged over the exposure: odd, 3-15, so that the middle one is the stamp's.
  int exposure_instants = 3;
  /// The camera's white balance is set for this light (the "daylight" preset): a warmer or
  /// cooler light tints the image.
  double white_balance_k = 5500.0;

  /// Throws sarpd::Error::inOptions("LookOptions", field, ...).
  void validate() const;
};

/// One seed's look, as drawn.
struct WorldLook {
  Background background = Background::kTissue;
  double bench_grey = 0.0;  ///< the bench's albedo (kBench)
  double light_temperature_k = 5500.0;
  double light_intensity = 1.0;                    ///< times the nominal
  Eigen::Vector3f light_colour{1.0F, 1.0F, 1.0F};  ///< RGB after the camera's white balance
  double shaft_grey = 0.16;
  double metal_grey = 0.56;
  double metal_shininess = 48.0;
  double haze_density = 0.0;  ///< 0: no smoke
  double blur_sigma_px = 0.8;
  double noise_sigma = 3.0;
  int jpeg_quality = 0;  ///< 0: no JPEG
  bool auto_exposure = false;
  double auto_exposure_target = 0.42;
  double exposure_s = 0.0;    ///< 0: instantaneous (no motion blur)
  int exposure_instants = 1;  ///< the renders averaged over the exposure
};

/// The look of `seed`'s realistic world (deterministic per seed).
[[nodiscard]] WorldLook drawWorldLook(const LookOptions& options, std::uint64_t seed);

/// The linear-RGB colour of a black body at `kelvin`, white-balanced for `white_balance_k`
/// (component-wise ratio), scaled so that its Rec. 709 luminance is 1. Planck's law integrated
/// against the CIE 1931 observer (Wyman, Sloan and Shirley's analytic fit), then XYZ to linear
/// sRGB. Throws sarpd::Error outside [1000, 40000] K.
[[nodiscard]] Eigen::Vector3f blackBodyColour(double kelvin, double white_balance_k);

}  // namespace sarpd::sim
