#include "map_composite_pass.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <epoxy/gl.h>
#include <utility>

#include <opencv2/core.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/render/gl_camera.hpp>
#include <sarpd/render/gl_check.hpp>

#include "embedded_shaders.hpp"

namespace sarpd::render::detail {

MapCompositePass::MapCompositePass(const StereoArRendererOptions& options)
    : options_(options),
      empty_vao_(GlVertexArray::create()),
      tool_program_(GlProgram::build(shaders::kToolVert, shaders::kToolFrag, "tool")),
      tool_occluded_program_(GlProgram::build(
          shaders::kToolVert, withOccluderTest(shaders::kToolFrag), "tool, occluded")),
      composite_program_(
          GlProgram::build(shaders::kFullscreenVert, shaders::kCompositeFrag, "composite")) {}

void MapCompositePass::addEye(PassEye& eye, const camera::DistortionMaps& maps) {
  if (eye.index != eyes_.size()) throw Error("MapCompositePass::addEye: eyes out of order");
  Eye e;
  // The maps, once, each entry as its offset from the display pixel, d = m - p, in 16-bit
  // fixed point (two bytes per coordinate, 1/map_scale pixel).
  encodeMap(maps, e);
  const int cw = eye.canvas.width;
  const int ch = eye.canvas.height;
  e.canvas_colour = GlTexture::create2d(cw, ch, GL_RGBA8, GL_NEAREST);
  e.canvas_depth = GlRenderbuffer::create(cw, ch, GL_DEPTH_COMPONENT24);
  e.canvas_fbo = GlFramebuffer::create();
  e.canvas_fbo.attachTexture(GL_COLOR_ATTACHMENT0, e.canvas_colour);
  e.canvas_fbo.attachRenderbuffer(GL_DEPTH_ATTACHMENT, e.canvas_depth);
  const GLenum buffers[] = {GL_COLOR_ATTACHMENT0};
  glDrawBuffers(1, buffers);
  e.canvas_fbo.requireComplete("pinhole canvas");  // and bound
  glClearColor(0.0F, 0.0F, 0.0F, 0.0F);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  checkGl("MapCompositePass eye targets");
  eyes_.push_back(std::move(e));
}

void MapCompositePass::addTool(std::span<const ToolPartMesh> /*parts*/) {}

void MapCompositePass::encodeMap(const camera::DistortionMaps& maps, Eye& eye) {
  const int w = maps.map_x.cols;
  const int h = maps.map_x.rows;
  double reach = 1.0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double mx = maps.map_x.at<float>(y, x);
      const double my = maps.map_y.at<float>(y, x);
      if (mx < 0.0 || my < 0.0) continue;
      reach = std::max({reach, std::abs(mx - x), std::abs(my - y)});
    }
  }
  // 65535 is the "no canvas pixel" code; the rest spans [-reach, reach] with margin.
  eye.map_offset = 32768.0F;
  eye.map_scale = static_cast<float>(std::min(256.0, std::floor(32000.0 / (reach + 1.0))));
  cv::Mat packed(h, w, CV_8UC4);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double mx = maps.map_x.at<float>(y, x);
      const double my = maps.map_y.at<float>(y, x);
      int ex = 65535;
      int ey = 65535;
      if (mx >= 0.0 && my >= 0.0) {
        ex = static_cast<int>(std::lround((mx - x) * eye.map_scale + eye.map_offset));
        ey = static_cast<int>(std::lround((my - y) * eye.map_scale + eye.map_offset));
      }
      packed.at<cv::Vec4b>(y, x) =
          cv::Vec4b(static_cast<std::uint8_t>(ex & 255), static_cast<std::uint8_t>(ex >> 8),
                    static_cast<std::uint8_t>(ey & 255), static_cast<std::uint8_t>(ey >> 8));
    }
  }
  eye.map = GlTexture::create2d(w, h, GL_RGBA8, GL_NEAREST);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, packed.data);
  checkGl("MapCompositePass distortion map upload");
}

void MapCompositePass::drawFullscreen() const {
  empty_vao_.bind();
  glDrawArrays(GL_TRIANGLES, 0, 3);
}

long long MapCompositePass::draw(const PassEye& eye, const PassFrame& frame) {
  Eye& state = eyes_[eye.index];
  const int w = eye.camera.width;
  const int h = eye.camera.height;
  // Pinhole pass. The canvas must hold nothing outside this frame's tools, because a display
  // rectangle may sample the canvas beyond its own tool rectangle: clear what the last frame
  // drew and what this frame will draw, then draw the tools scissored to each rectangle.
  state.canvas_fbo.bind();
  glViewport(0, 0, eye.canvas.width, eye.canvas.height);
  glEnable(GL_SCISSOR_TEST);
  glClearColor(0.0F, 0.0F, 0.0F, 0.0F);
  const auto scissor = [](const Rect& r) { glScissor(r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0); };
  std::vector<Rect> to_clear = state.dirty;
  if (!frame.display_rects.empty())
    to_clear.insert(to_clear.end(), frame.canvas_rects.begin(), frame.canvas_rects.end());
  mergeRects(to_clear);
  for (const Rect& r : disjoint(to_clear)) {
    scissor(r);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }
  state.dirty.clear();
  if (frame.display_rects.empty()) {
    glDisable(GL_SCISSOR_TEST);
    return 0;
  }
  state.dirty.assign(frame.canvas_rects.begin(), frame.canvas_rects.end());
  glEnable(GL_DEPTH_TEST);
  const GlProgram& tool_program = frame.occluder ? tool_occluded_program_ : tool_program_;
  tool_program.use();
  tool_program.set("u_projection", eye.projection);
  tool_program.set("u_ambient", options_.ambient);
  tool_program.set("u_specular", options_.specular);
  tool_program.set("u_shininess", options_.shininess);
  tool_program.set("u_left_from_eye",
                   Eigen::Matrix4f(eye.T_eye_left.inverse().matrix().cast<float>()));
  if (frame.occluder) setOccluderUniforms(tool_program, *frame.occluder, 3);
  // Each part once, scissored to the bounding rectangle of all: the rectangles cover every
  // part's projection, so nothing lands outside what was cleared (drawing every tool in every
  // rectangle would repeat the vertex work once per rectangle).
  Rect all;
  for (const Rect& r : frame.canvas_rects)
    all = unite(all, r);
  scissor(all);
  for (const std::size_t t : frame.in_view) {
    const ToolFrameInput& input = frame.inputs[t];
    tool_program.set("u_colour", input.colour_rgb);
    tool_program.set("u_tool_code", static_cast<float>(t + 1) / 255.0F);
    const geometry::Pose T_eye_base = eye.T_eye_left * input.T_cam_base;
    for (const ToolPartGl& part : frame.tools[t].parts) {
      tool_program.set("u_model_view", glViewFromVisionPose(T_eye_base * input.fk.link(part.link)));
      part.mesh.draw();
    }
  }
  glDisable(GL_DEPTH_TEST);
  checkGl("MapCompositePass pinhole pass");

  // Composite, scissored to the display pixels that sample the tools' rectangles.
  eye.output_fbo.bind();
  glViewport(0, 0, w, h);
  composite_program_.use();
  composite_program_.set("u_image", 0);
  composite_program_.set("u_map", 1);
  composite_program_.set("u_canvas", 2);
  // Per tool code (0: no tool; + 16: behind the occluder): opacity and outline flag, looked up
  // per canvas texel.
  constexpr std::size_t kCodes = 2 * (kMaxTools + 1);
  constexpr std::size_t kOccluded = kMaxTools + 1;
  std::array<float, kCodes> tool_alpha{};
  std::array<float, kCodes> tool_outline{};
  for (const std::size_t t : frame.in_view) {
    const float alpha = std::clamp(frame.inputs[t].alpha, 0.0F, 1.0F);
    tool_alpha[t + 1] = alpha;
    tool_alpha[t + 1 + kOccluded] = frame.occluder ? alpha * frame.occluder->occluded_alpha : alpha;
    tool_outline[t + 1] = frame.inputs[t].outline ? 1.0F : 0.0F;
    tool_outline[t + 1 + kOccluded] = tool_outline[t + 1];
  }
  glUniform1fv(composite_program_.location("u_tool_alpha"), kCodes, tool_alpha.data());
  glUniform1fv(composite_program_.location("u_tool_outline"), kCodes, tool_outline.data());
  composite_program_.set("u_canvas_size", Eigen::Vector2f(static_cast<float>(eye.canvas.width),
                                                          static_cast<float>(eye.canvas.height)));
  composite_program_.set("u_map_scale", state.map_scale);
  composite_program_.set("u_map_offset", state.map_offset);
  composite_program_.set("u_outline_enabled", frame.outline ? 1 : 0);
  composite_program_.set("u_outline_offset",
                         static_cast<float>(options_.outline_offset_px * options_.canvas_scale));
  composite_program_.set("u_dash", static_cast<float>(options_.outline_dash_px));
  composite_program_.set("u_outline_colour", options_.outline_rgb);
  eye.image.bind(0);
  state.map.bind(1);
  state.canvas_colour.bind(2);
  long long pixels = 0;
  for (const Rect& r : frame.display_rects) {
    scissor(r);
    drawFullscreen();
    pixels += r.area();
  }
  glDisable(GL_SCISSOR_TEST);
  checkGl("MapCompositePass composite");
  return pixels;
}

}  // namespace sarpd::render::detail
