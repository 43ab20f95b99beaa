#pragma once

// The occluded overlay's GL side (internal to the render module, issue 31): the depth the left
// camera sees, as a texture, and the fragment-shader test both distortion passes build a second
// program with (shaders/occluder.frag.glsl). A program without it costs nothing more: llvmpipe
// runs a shader's every branch, so the test is compiled in only where a frame has a depth.

#include <string>
#include <string_view>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/render/gl_objects.hpp>

namespace sarpd::render::detail {

/// What the renderer holds of StereoArRenderer::setOccluderDepth's depth.
struct OccluderGl {
  GlTexture depth;  ///< R32F, nearest, the left image resampled
  camera::CameraModel left;
  double left_r_max = 1.0;  ///< warpClampRadius of the left eye
  float margin_m = 0.003F;
  float occluded_alpha = 0.25F;
};

/// A vision camera's lens as a shader's uniforms: fx, fy, cx, cy into the vec4 `intrinsics`, the
/// 8 distortion coefficients (OpenCV's order) into the float[8] `k`, the image's width and
/// height into the vec2 `size`. The program must be in use.
void setLensUniformsFromVisionCamera(const GlProgram& program, const camera::CameraModel& camera,
                                     const char* intrinsics, const char* k, const char* size);

/// `fragment` (a shader whose first line is its #version) with SARPD_OCCLUDER defined and
/// occluder.frag.glsl's uniforms and behindOccluder() inserted after that line.
[[nodiscard]] std::string withOccluderTest(std::string_view fragment);

/// Sets occluder.frag.glsl's uniforms of `program` (in use) and binds the depth to texture
/// `unit`.
void setOccluderUniforms(const GlProgram& program, const OccluderGl& occluder, int unit);

}  // namespace sarpd::render::detail
