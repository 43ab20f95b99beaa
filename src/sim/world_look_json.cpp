#include <cmath>

#include <fmt/format.h>

#include <sarpd/sim/world_look_json.hpp>

namespace sarpd::sim {

using nlohmann::json;
using namespace json_fields;

json worldLookJson(const WorldLook& look) {
  json j;
  j["background"] = std::string(toString(look.background));
  j["bench_grey"] = look.bench_grey;
  j["light_temperature_k"] = look.light_temperature_k;
  j["light_intensity"] = look.light_intensity;
  j["light_colour"] = {look.light_colour.x(), look.light_colour.y(), look.light_colour.z()};
  j["shaft_grey"] = look.shaft_grey;
  j["metal_grey"] = look.metal_grey;
  j["metal_shininess"] = look.metal_shininess;
  j["haze_density"] = look.haze_density;
  j["blur_sigma_px"] = look.blur_sigma_px;
  j["noise_sigma"] = look.noise_sigma;
  j["jpeg_quality"] = look.jpeg_quality;
  j["auto_exposure"] = look.auto_exposure;
  j["auto_exposure_target"] = look.auto_exposure_target;
  j["exposure_s"] = look.exposure_s;
  j["exposure_instants"] = look.exposure_instants;
  return j;
}

WorldLook readWorldLook(const json& j, const Place& at) {
  WorldLook l;
  const auto number = [&](const char* key) { return finiteNumber(member(j, key, at), at / key); };
  const std::string background = string(member(j, "background", at), at / "background");
  if (background == toString(Background::kTissue)) {
    l.background = Background::kTissue;
  } else if (background == toString(Background::kBench)) {
    l.background = Background::kBench;
  } else {
    fail(at / "background",
         fmt::format("unknown background '{}'; expected tissue or bench", background));
  }
  l.bench_grey = number("bench_grey");
  l.light_temperature_k = number("light_temperature_k");
  l.light_intensity = number("light_intensity");
  const geometry::Vec3 colour = vec3(member(j, "light_colour", at), at / "light_colour");
  l.light_colour = colour.cast<float>();
  l.shaft_grey = number("shaft_grey");
  l.metal_grey = number("metal_grey");
  l.metal_shininess = number("metal_shininess");
  l.haze_density = number("haze_density");
  l.blur_sigma_px = number("blur_sigma_px");
  l.noise_sigma = number("noise_sigma");
  const double quality = number("jpeg_quality");
  if (quality != std::round(quality) || quality < 0.0 || quality > 100.0)
    fail(at / "jpeg_quality", "must be a whole number in [0, 100]");
  l.jpeg_quality = static_cast<int>(quality);
  l.auto_exposure = boolean(member(j, "auto_exposure", at), at / "auto_exposure");
  l.auto_exposure_target = number("auto_exposure_target");
  l.exposure_s = number("exposure_s");
  const double instants = number("exposure_instants");
  if (instants != std::round(instants) || instants < 1.0 || instants > 15.0 ||
      std::fmod(instants, 2.0) != 1.0)
    fail(at / "exposure_instants", "must be an odd whole number in [1, 15]");
  l.exposure_instants = static_cast<int>(instants);
  return l;
}

}  // namespace sarpd::sim
