#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <epoxy/gl.h>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <sarpd/camera/distortion_maps.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/render/gl_camera.hpp>
#include <sarpd/render/gl_check.hpp>
#include <sarpd/render/gl_mesh.hpp>
#include <sarpd/render/gl_objects.hpp>
#include <sarpd/render/stereo_ar_renderer.hpp>

#include "distortion_pass.hpp"
#include "embedded_shaders.hpp"
#include "map_composite_pass.hpp"
#include "tool_footprint.hpp"
#include "vertex_warp.hpp"
#include "vertex_warp_pass.hpp"

namespace sarpd::render {

namespace {

using detail::BlockTable;
using detail::kMaxTools;
using detail::Rect;
using detail::ToolGl;

/// An eye: what the distortion pass reads (PassEye) and the image upload, which is the
/// renderer's alone.
struct EyeGl : detail::PassEye {
  BlockTable blocks;        // canvas rectangle -> the display pixels that sample it
  GlFramebuffer image_fbo;  // the image as a blit source
  std::array<GlPixelBuffer, 2> uploads;
  int next_upload = 0;
  int pending_upload = -1;  // a staged PBO not yet copied into `image` (commitImage)
  bool has_image = false;
};

bool finitePose(const geometry::Pose& T) {
  return T.matrix().allFinite();
}

}  // namespace

struct StereoArRenderer::Impl {
  StereoArRendererOptions options;
  std::vector<EyeGl> eyes;
  std::vector<ToolGl> tools;
  /// The chosen DistortionMethod's: draws the tools of each eye.
  std::unique_ptr<detail::DistortionPass> pass;
  GlVertexArray empty_vao;
  GlProgram hud_program;
  GlProgram present_program;
  GlTexture hud;
  GlTexture layout_texture;
  GlFramebuffer layout_fbo;
  std::optional<detail::OccluderGl> occluder;  ///< setOccluderDepth's

  void init(std::vector<camera::CameraModel> cameras, std::vector<geometry::Pose> T_eye_left,
            const StereoArRendererOptions& opts) {
    opts.validate();
    options = opts;
    empty_vao = GlVertexArray::create();
    hud_program = GlProgram::build(shaders::kFullscreenVert, shaders::kHudFrag, "hud");
    present_program = GlProgram::build(shaders::kFullscreenVert, shaders::kPresentFrag, "present");
    if (options.distortion == DistortionMethod::kVertexWarp) {
      pass = std::make_unique<detail::VertexWarpPass>(options);
    } else {
      pass = std::make_unique<detail::MapCompositePass>(options);
    }
    for (std::size_t i = 0; i < cameras.size(); ++i) {
      EyeGl eye;
      eye.index = i;
      eye.camera = cameras[i];
      eye.T_eye_left = T_eye_left[i];
      eye.canvas =
          detail::scaledCanvas(camera::pinholeCanvasCovering(eye.camera, options.canvas_margin_px),
                               options.canvas_scale);
      const camera::DistortionMaps maps = camera::computeDistortionMaps(eye.camera, eye.canvas);
      eye.projection = glProjectionFromVisionIntrinsics(
          eye.canvas.K, eye.canvas.width, eye.canvas.height, options.near_m, options.far_m);
      eye.blocks = detail::makeBlockTable(maps.map_x, maps.map_y, options.block_px);
      const int w = eye.camera.width;
      const int h = eye.camera.height;
      eye.image = GlTexture::create2d(w, h, GL_RGBA8, GL_NEAREST);
      eye.image_fbo = GlFramebuffer::create();
      eye.image_fbo.attachTexture(GL_COLOR_ATTACHMENT0, eye.image);
      eye.image_fbo.requireComplete("eye image");
      for (auto& pbo : eye.uploads)
        pbo = GlPixelBuffer::create(GL_PIXEL_UNPACK_BUFFER);
      eye.output = GlTexture::create2d(w, h, GL_RGBA8, GL_NEAREST);
      eye.output_fbo = GlFramebuffer::create();
      eye.output_fbo.attachTexture(GL_COLOR_ATTACHMENT0, eye.output);
      pass->addEye(eye, maps);
      eye.output_fbo.requireComplete("eye output");
      checkGl("StereoArRenderer eye targets");
      eyes.push_back(std::move(eye));
    }
  }

  /// Validates the image and converts it into the eye's next PBO; the texture copy from the PBO
  /// is commitImage's (done at once for the first eye; for the others when render() reaches
  /// them, so that it overlaps the drawing of the eye before).
  void stageImage(EyeGl& eye, const cv::Mat& image, const char* which) {
    const std::string name = std::string("StereoArRenderer::setImages: ") + which + " image";
    if (image.empty()) throw Error(name + " is empty");
    if (image.type() != CV_8UC3 && image.type() != CV_8UC1)
      throw Error(name + " must be CV_8UC3 (BGR) or CV_8UC1 (grey)");
    if (image.cols != eye.camera.width || image.rows != eye.camera.height) {
      throw Error(name + " is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                  ", the calibration's is " + std::to_string(eye.camera.width) + "x" +
                  std::to_string(eye.camera.height));
    }
    commitImage(eye);  // an earlier image never rendered: keep the order of uploads
    GlPixelBuffer& pbo = eye.uploads[static_cast<std::size_t>(eye.next_upload)];
    eye.pending_upload = eye.next_upload;
    eye.next_upload = 1 - eye.next_upload;
    // BGR (or grey) -> RGBA on the CPU, straight into the PBO: RGBA is the driver's native
    // layout, so the upload is a plain copy (docs/render.md).
    const std::size_t bytes = static_cast<std::size_t>(image.cols) * image.rows * 4;
    cv::Mat rgba(image.rows, image.cols, CV_8UC4, pbo.mapForWrite(bytes));
    cv::cvtColor(image, rgba, image.channels() == 1 ? cv::COLOR_GRAY2RGBA : cv::COLOR_BGR2RGBA);
    pbo.unmap();
    GlPixelBuffer::unbind(GL_PIXEL_UNPACK_BUFFER);
    checkGl("StereoArRenderer::setImages staging");
    eye.has_image = true;
  }

  /// The staged PBO into the eye's image texture (a copy done by the driver on this thread).
  static void commitImage(EyeGl& eye) {
    if (eye.pending_upload < 0) return;
    GlPixelBuffer& pbo = eye.uploads[static_cast<std::size_t>(eye.pending_upload)];
    eye.pending_upload = -1;
    pbo.bind();
    eye.image.bind(0);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, eye.camera.width, eye.camera.height, GL_RGBA,
                    GL_UNSIGNED_BYTE, nullptr);
    GlPixelBuffer::unbind(GL_PIXEL_UNPACK_BUFFER);
    checkGl("StereoArRenderer image upload");
  }

  void drawFullscreen() const {
    empty_vao.bind();
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }

  /// The image copy, where the tools are, then the pass; returns the pass's pixels.
  long long renderEye(EyeGl& eye, std::span<const ToolFrameInput> inputs,
                      const std::vector<bool>& drawable, std::vector<bool>& drawn) {
    const int w = eye.camera.width;
    const int h = eye.camera.height;
    // The image as is: a same-format blit, which the driver does as a copy.
    glBindFramebuffer(GL_READ_FRAMEBUFFER, eye.image_fbo.id());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, eye.output_fbo.id());
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    checkGl("StereoArRenderer image copy");

    // Where the tools are, in the canvas.
    std::vector<Rect> canvas_rects;
    bool outline = false;
    std::vector<std::size_t> in_view;
    for (std::size_t t = 0; t < inputs.size(); ++t) {
      if (!drawable[t]) continue;
      const std::size_t before = canvas_rects.size();
      const geometry::Pose T_eye_base = eye.T_eye_left * inputs[t].T_cam_base;
      for (const auto& part : tools[t].parts) {
        detail::partCanvasRects(part.mesh.bounds().first.cast<double>(),
                                part.mesh.bounds().second.cast<double>(),
                                T_eye_base * inputs[t].fk.link(part.link), eye.canvas,
                                options.near_m, options.bbox_margin_px, canvas_rects);
      }
      if (canvas_rects.size() == before) continue;
      in_view.push_back(t);
      outline = outline || inputs[t].outline;
    }
    detail::mergeRects(canvas_rects);
    // The display pixels that sample those rectangles; a tool whose rectangles only reach the
    // canvas margin is not in this eye.
    std::vector<Rect> display_rects;
    for (const Rect& r : canvas_rects) {
      const Rect d = eye.blocks.displayRectSampling(r, w, h);
      if (!d.empty()) display_rects.push_back(d);
    }
    detail::mergeRects(display_rects);
    display_rects = detail::disjoint(display_rects);
    if (display_rects.empty()) in_view.clear();
    for (const std::size_t t : in_view)
      drawn[t] = true;
    return pass->draw(eye, {.tools = tools,
                            .inputs = inputs,
                            .in_view = in_view,
                            .canvas_rects = canvas_rects,
                            .display_rects = display_rects,
                            .outline = outline,
                            .occluder = occluder ? &*occluder : nullptr});
  }

  void drawHud(EyeGl& eye) {
    if (!hud) return;
    const int w = eye.camera.width;
    const int h = eye.camera.height;
    eye.output_fbo.bind();
    const int x = std::min(8, std::max(0, w - hud.width()));
    const int y = std::min(8, std::max(0, h - hud.height()));
    glViewport(x, y, std::min(hud.width(), w - x), std::min(hud.height(), h - y));
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    hud_program.use();
    hud_program.set("u_hud", 0);
    glUniform2i(hud_program.location("u_offset"), x, y);
    hud.bind(0);
    drawFullscreen();
    glDisable(GL_BLEND);
    glViewport(0, 0, w, h);
    checkGl("StereoArRenderer HUD");
  }
};

StereoArRenderer::StereoArRenderer(const camera::StereoRig& rig,
                                   const StereoArRendererOptions& options)
    : impl_(std::make_unique<Impl>()) {
  rig.validate();
  impl_->init({rig.left, rig.right}, {geometry::Pose::Identity(), rig.T_right_left}, options);
}

StereoArRenderer::StereoArRenderer(const camera::CameraModel& camera,
                                   const StereoArRendererOptions& options)
    : impl_(std::make_unique<Impl>()) {
  camera.validate();
  impl_->init({camera}, {geometry::Pose::Identity()}, options);
}

StereoArRenderer::~StereoArRenderer() = default;
StereoArRenderer::StereoArRenderer(StereoArRenderer&&) noexcept = default;
StereoArRenderer& StereoArRenderer::operator=(StereoArRenderer&&) noexcept = default;

int StereoArRenderer::eyeCount() const {
  return static_cast<int>(impl_->eyes.size());
}

namespace {
std::size_t eyeIndex(Eye eye, std::size_t count) {
  const auto i = static_cast<std::size_t>(eye);
  if (i >= count) throw Error("StereoArRenderer: a mono renderer has no right eye");
  return i;
}
}  // namespace

int StereoArRenderer::width(Eye eye) const {
  return impl_->eyes[eyeIndex(eye, impl_->eyes.size())].camera.width;
}
int StereoArRenderer::height(Eye eye) const {
  return impl_->eyes[eyeIndex(eye, impl_->eyes.size())].camera.height;
}
const camera::CameraModel& StereoArRenderer::camera(Eye eye) const {
  return impl_->eyes[eyeIndex(eye, impl_->eyes.size())].camera;
}
unsigned int StereoArRenderer::outputTexture(Eye eye) const {
  return impl_->eyes[eyeIndex(eye, impl_->eyes.size())].output.id();
}
const camera::Intrinsics& StereoArRenderer::canvasIntrinsics(Eye eye) const {
  return impl_->eyes[eyeIndex(eye, impl_->eyes.size())].canvas.K;
}
const Eigen::Matrix4f& StereoArRenderer::canvasProjection(Eye eye) const {
  return impl_->eyes[eyeIndex(eye, impl_->eyes.size())].projection;
}

std::size_t StereoArRenderer::addTool(std::span<const ToolPartMesh> parts) {
  if (parts.empty()) throw Error("StereoArRenderer::addTool: the tool has no parts");
  if (impl_->tools.size() >= kMaxTools) {
    throw Error("StereoArRenderer::addTool: at most " + std::to_string(kMaxTools) + " tools");
  }
  ToolGl tool;
  for (const auto& part : parts)
    tool.parts.push_back({part.link, GlMesh(part.mesh_link, part.name)});  // validates
  impl_->pass->addTool(parts);  // the pass's own data of each part
  impl_->tools.push_back(std::move(tool));
  return impl_->tools.size() - 1;
}

std::size_t StereoArRenderer::toolCount() const {
  return impl_->tools.size();
}

void StereoArRenderer::setImages(const cv::Mat& left, const cv::Mat& right) {
  impl_->stageImage(impl_->eyes[0], left, "left");
  if (impl_->eyes.size() > 1) impl_->stageImage(impl_->eyes[1], right, "right");
  Impl::commitImage(impl_->eyes[0]);
}

void StereoArRenderer::setHud(const cv::Mat& bgra) {
  if (bgra.empty()) {
    impl_->hud.reset();
    return;
  }
  if (bgra.type() != CV_8UC4) throw Error("StereoArRenderer::setHud: the HUD must be CV_8UC4");
  const cv::Mat continuous = bgra.isContinuous() ? bgra : bgra.clone();
  impl_->hud = GlTexture::create2d(bgra.cols, bgra.rows, GL_RGBA8, GL_NEAREST);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, bgra.cols, bgra.rows, GL_BGRA, GL_UNSIGNED_BYTE,
                  continuous.data);
  checkGl("StereoArRenderer::setHud");
}

void StereoArRenderer::setOccluderDepth(const OccluderDepth& depth) {
  if (depth.z_left_m.empty()) {
    impl_->occluder.reset();
    return;
  }
  const camera::CameraModel& left = impl_->eyes[0].camera;
  const cv::Mat& z = depth.z_left_m;
  if (z.type() != CV_32FC1)
    throw Error("StereoArRenderer::setOccluderDepth: the depth must be CV_32FC1");
  // The same field of view: the left image resampled, to within a pixel of rounding.
  const double expected_rows = static_cast<double>(z.cols) * left.height / left.width;
  if (std::abs(z.rows - expected_rows) > 1.0)
    throw Error(
        fmt::format("StereoArRenderer::setOccluderDepth: a {}x{} depth is not the "
                    "{}x{} left image resampled",
                    z.cols, z.rows, left.width, left.height));
  if (!std::isfinite(depth.margin_m) || depth.margin_m < 0.0)
    throw Error::inOptions("OccluderDepth", "margin_m",
                           fmt::format("must be finite and >= 0, got {}", depth.margin_m));
  if (!(depth.occluded_alpha >= 0.0 && depth.occluded_alpha <= 1.0))
    throw Error::inOptions("OccluderDepth", "occluded_alpha",
                           fmt::format("must be in [0, 1], got {}", depth.occluded_alpha));
  if (!impl_->occluder || impl_->occluder->depth.width() != z.cols ||
      impl_->occluder->depth.height() != z.rows) {
    impl_->occluder.emplace();
    impl_->occluder->depth = GlTexture::create2d(z.cols, z.rows, GL_R32F, GL_NEAREST);
  }
  detail::OccluderGl& o = *impl_->occluder;
  o.left = left;
  o.left_r_max = detail::warpClampRadius(left, impl_->eyes[0].canvas);
  o.margin_m = static_cast<float>(depth.margin_m);
  o.occluded_alpha = static_cast<float>(depth.occluded_alpha);
  // Not finite is unknown, as 0 is.
  cv::Mat upload;
  cv::patchNaNs(upload = z.clone(), 0.0);
  upload.setTo(0.0F, upload == std::numeric_limits<float>::infinity());
  o.depth.bind(0);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, z.cols, z.rows, GL_RED, GL_FLOAT, upload.data);
  checkGl("StereoArRenderer::setOccluderDepth");
}

FrameReport StereoArRenderer::render(std::span<const ToolFrameInput> inputs) {
  for (const auto& eye : impl_->eyes) {
    if (!eye.has_image) throw Error("StereoArRenderer::render: setImages was never called");
  }
  FrameReport report;
  report.tools.assign(inputs.size(), ToolStatus::kOutOfView);
  std::vector<bool> drawable(inputs.size(), false);
  for (std::size_t t = 0; t < inputs.size(); ++t) {
    const ToolFrameInput& input = inputs[t];
    if (t >= impl_->tools.size()) {
      report.tools[t] = ToolStatus::kUnknownTool;
      continue;
    }
    if (!input.visible) {
      report.tools[t] = ToolStatus::kHidden;
      continue;
    }
    bool finite =
        finitePose(input.T_cam_base) && std::isfinite(input.alpha) && input.colour_rgb.allFinite();
    for (const auto& part : impl_->tools[t].parts)
      finite = finite && finitePose(input.fk.link(part.link));
    if (!finite) {
      report.tools[t] = ToolStatus::kInvalidPose;
      continue;
    }
    drawable[t] = true;
  }
  std::vector<bool> drawn(inputs.size(), false);
  for (auto& eye : impl_->eyes) {
    // The right image is copied into its texture only now, while the threads of llvmpipe (or a
    // GPU) draw the left eye, flushed below (docs/render.md has what it saves).
    Impl::commitImage(eye);
    report.composited_pixels += impl_->renderEye(eye, inputs, drawable, drawn);
    impl_->drawHud(eye);
    glFlush();
  }
  for (std::size_t t = 0; t < inputs.size(); ++t) {
    if (drawn[t]) report.tools[t] = ToolStatus::kDrawn;
  }
  return report;
}

void StereoArRenderer::finish() {
  glFinish();
}

namespace {
cv::Mat readBack(unsigned int fbo, int width, int height) {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  // Four bytes a pixel, read as they are and the alpha dropped on the CPU: the driver's own
  // conversion to three-byte GL_BGR took longer (docs/render.md, "Readback").
  GlPixelBuffer::unbind(GL_PIXEL_PACK_BUFFER);  // into client memory, not a buffer object
  cv::Mat rgba(height, width, CV_8UC4);
  glReadPixels(0, 0, width, height, GL_BGRA, GL_UNSIGNED_BYTE, rgba.data);
  checkGl("StereoArRenderer readback");
  cv::Mat out;
  cv::cvtColor(rgba, out, cv::COLOR_BGRA2BGR);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  return out;
}
}  // namespace

cv::Mat StereoArRenderer::readEye(Eye eye) {
  EyeGl& e = impl_->eyes[eyeIndex(eye, impl_->eyes.size())];
  return readBack(e.output_fbo.id(), e.camera.width, e.camera.height);
}

cv::Mat StereoArRenderer::readLayout(OutputLayout layout) {
  const int w = impl_->eyes[0].camera.width * (layout == OutputLayout::kSideBySide ? 2 : 1);
  const int h = impl_->eyes[0].camera.height;
  if (!impl_->layout_texture || impl_->layout_texture.width() != w ||
      impl_->layout_texture.height() != h) {
    impl_->layout_texture = GlTexture::create2d(w, h, GL_RGBA8, GL_NEAREST);
    impl_->layout_fbo = GlFramebuffer::create();
    impl_->layout_fbo.attachTexture(GL_COLOR_ATTACHMENT0, impl_->layout_texture);
    impl_->layout_fbo.requireComplete("layout output");
  }
  present(layout, impl_->layout_fbo.id(), w, h, false);
  return readBack(impl_->layout_fbo.id(), w, h);
}

void StereoArRenderer::present(OutputLayout layout, unsigned int fbo, int target_width,
                               int target_height, bool flip_y) {
  const EyeGl& left = impl_->eyes[0];
  const EyeGl& right = impl_->eyes.size() > 1 ? impl_->eyes[1] : impl_->eyes[0];
  const int w = left.camera.width;
  const int h = left.camera.height;
  const bool same_size = right.camera.width == w && right.camera.height == h;
  const bool one_eye = layout == OutputLayout::kLeftOnly || layout == OutputLayout::kRightOnly;
  // Unscaled copies are blits: a plain copy of memory when unflipped, and still faster than the
  // shader when flipped for a window (docs/render.md).
  if (same_size && target_height == h &&
      ((one_eye && target_width == w) ||
       (layout == OutputLayout::kSideBySide && target_width == 2 * w))) {
    const int y0 = flip_y ? h : 0;
    const int y1 = flip_y ? 0 : h;
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo);
    glBindFramebuffer(GL_READ_FRAMEBUFFER,
                      (layout == OutputLayout::kRightOnly ? right : left).output_fbo.id());
    glBlitFramebuffer(0, 0, w, h, 0, y0, w, y1, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    if (layout == OutputLayout::kSideBySide) {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, right.output_fbo.id());
      glBlitFramebuffer(0, 0, w, h, w, y0, 2 * w, y1, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    checkGl("StereoArRenderer::present (blit)");
    return;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glViewport(0, 0, target_width, target_height);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  impl_->present_program.use();
  impl_->present_program.set("u_left", 0);
  impl_->present_program.set("u_right", 1);
  impl_->present_program.set("u_layout", static_cast<int>(layout));
  impl_->present_program.set("u_target_size", Eigen::Vector2f(static_cast<float>(target_width),
                                                              static_cast<float>(target_height)));
  impl_->present_program.set("u_flip_y", flip_y ? 1 : 0);
  left.output.bind(0);
  right.output.bind(1);
  impl_->drawFullscreen();
  checkGl("StereoArRenderer::present");
}

}  // namespace sarpd::render
