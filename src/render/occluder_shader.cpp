// The occluded overlay's shader test (occluder_shader.hpp).

#include "occluder_shader.hpp"

#include <array>
#include <epoxy/gl.h>

#include <sarpd/common/error.hpp>

#include "embedded_shaders.hpp"

namespace sarpd::render::detail {

std::string withOccluderTest(std::string_view fragment) {
  const std::size_t end_of_version = fragment.find('\n');
  if (fragment.substr(0, 8) != "#version" || end_of_version == std::string_view::npos)
    throw Error("withOccluderTest: the fragment shader must start with its #version line");
  std::string out(fragment.substr(0, end_of_version + 1));
  out += "#define SARPD_OCCLUDER 1\n";
  out += shaders::kOccluderFrag;
  out += fragment.substr(end_of_version + 1);
  return out;
}

void setLensUniformsFromVisionCamera(const GlProgram& program, const camera::CameraModel& camera,
                                     const char* intrinsics, const char* k, const char* size) {
  glUniform4f(program.location(intrinsics), static_cast<float>(camera.K.fx),
              static_cast<float>(camera.K.fy), static_cast<float>(camera.K.cx),
              static_cast<float>(camera.K.cy));
  std::array<float, 8> coefficients{};
  for (std::size_t i = 0; i < coefficients.size(); ++i)
    coefficients[i] = static_cast<float>(camera.D.k[i]);
  glUniform1fv(program.location(k), static_cast<GLsizei>(coefficients.size()), coefficients.data());
  program.set(size,
              Eigen::Vector2f(static_cast<float>(camera.width), static_cast<float>(camera.height)));
}

void setOccluderUniforms(const GlProgram& program, const OccluderGl& occluder, int unit) {
  occluder.depth.bind(unit);
  program.set("u_occluder", unit);
  setLensUniformsFromVisionCamera(program, occluder.left, "u_left_intrinsics", "u_left_k",
                                  "u_left_size");
  program.set("u_left_r_max", static_cast<float>(occluder.left_r_max));
  program.set("u_occluder_margin_m", occluder.margin_m);
  program.set("u_occluded_alpha", occluder.occluded_alpha);
  glActiveTexture(GL_TEXTURE0);
}

}  // namespace sarpd::render::detail
