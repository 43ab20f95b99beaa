#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <epoxy/gl.h>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <sarpd/camera/distortion_maps.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/render/gl_camera.hpp>
#include <sarpd/render/gl_check.hpp>
#include <sarpd/render/gl_mesh.hpp>
#include <sarpd/render/gl_objects.hpp>
#include <sarpd/render/stereo_ar_renderer.hpp>

#include "embedded_shaders.hpp"

namespace sarpd::render {

namespace {

/// Half-open pixel rectangle [x0, x1) x [y0, y1), rows top-down.
struct Rect {
  int x0 = 0;
  int y0 = 0;
  int x1 = 0;
  int y1 = 0;
  [[nodiscard]] bool empty() const { return x1 <= x0 || y1 <= y0; }
  [[nodiscard]] long long area() const {
    return empty() ? 0 : static_cast<long long>(x1 - x0) * (y1 - y0);
  }
};

Rect unite(const Rect& a, const Rect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

bool intersects(const Rect& a, const Rect& b) {
  return !a.empty() && !b.empty() && a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

Rect clip(const Rect& r, int width, int height) {
  return {std::clamp(r.x0, 0, width), std::clamp(r.y0, 0, height), std::clamp(r.x1, 0, width),
          std::clamp(r.y1, 0, height)};
}

/// The pinhole pass writes each tool's code (index + 1) into the canvas alpha, and the composite
/// looks up its opacity and outline flag in uniform arrays of this size (composite.frag.glsl).
/// One RGBA8 target instead of colour + mask halves what the tool pass writes and what the
/// composite fetches.
constexpr std::size_t kMaxTools = 15;

struct ToolPartGl {
  std::string name;
  kinematics::PsmLink link;
  GlMesh mesh;
};

struct ToolGl {
  std::vector<ToolPartGl> parts;
};

/// Canvas pixels sampled by each block of display pixels: min/max of the map over the block.
struct BlockTable {
  int block = 16;
  int blocks_x = 0;
  int blocks_y = 0;
  std::vector<Eigen::Vector4f> bounds;  // x_min, y_min, x_max, y_max; x_min > x_max: no pixel

  /// Display pixels whose map lands within the canvas rectangle (bilinear footprint included).
  [[nodiscard]] Rect displayRectSampling(const Rect& canvas, int width, int height) const {
    Rect out;
    const auto x_lo = static_cast<float>(canvas.x0) - 1.0F;
    const auto y_lo = static_cast<float>(canvas.y0) - 1.0F;
    const auto x_hi = static_cast<float>(canvas.x1);
    const auto y_hi = static_cast<float>(canvas.y1);
    for (int by = 0; by < blocks_y; ++by) {
      for (int bx = 0; bx < blocks_x; ++bx) {
        const Eigen::Vector4f& b = bounds[static_cast<std::size_t>(by * blocks_x + bx)];
        if (b[0] > b[2]) continue;
        if (b[2] < x_lo || b[0] > x_hi || b[3] < y_lo || b[1] > y_hi) continue;
        out = unite(out, Rect{bx * block, by * block, (bx + 1) * block, (by + 1) * block});
      }
    }
    return clip(out, width, height);
  }
};

BlockTable makeBlockTable(const cv::Mat& map_x, const cv::Mat& map_y, int block) {
  BlockTable table;
  table.block = block;
  table.blocks_x = (map_x.cols + block - 1) / block;
  table.blocks_y = (map_x.rows + block - 1) / block;
  table.bounds.assign(static_cast<std::size_t>(table.blocks_x * table.blocks_y),
                      Eigen::Vector4f(1.0F, 1.0F, 0.0F, 0.0F));
  std::vector<bool> seen(table.bounds.size(), false);
  for (int y = 0; y < map_x.rows; ++y) {
    const auto* mx = map_x.ptr<float>(y);
    const auto* my = map_y.ptr<float>(y);
    for (int x = 0; x < map_x.cols; ++x) {
      if (mx[x] < 0.0F || my[x] < 0.0F) continue;
      const auto i = static_cast<std::size_t>((y / block) * table.blocks_x + x / block);
      Eigen::Vector4f& b = table.bounds[i];
      if (!seen[i]) {
        b = Eigen::Vector4f(mx[x], my[x], mx[x], my[x]);
        seen[i] = true;
      } else {
        b[0] = std::min(b[0], mx[x]);
        b[1] = std::min(b[1], my[x]);
        b[2] = std::max(b[2], mx[x]);
        b[3] = std::max(b[3], my[x]);
      }
    }
  }
  return table;
}

struct EyeGl {
  camera::CameraModel camera;
  geometry::Pose T_eye_left = geometry::Pose::Identity();
  camera::PinholeCanvas canvas;
  Eigen::Matrix4f projection;
  BlockTable blocks;
  GlTexture image;
  GlFramebuffer image_fbo;  // the image as a blit source
  std::vector<Rect> dirty;  // canvas rectangles drawn by the last frame
  std::array<GlPixelBuffer, 2> uploads;
  int next_upload = 0;
  bool has_image = false;
  GlTexture map;            // RGBA8: fixed-point (map - pixel), see encodeMap
  float map_scale = 1.0F;   // fixed-point units per pixel
  float map_offset = 0.0F;  // fixed-point code of a zero offset
  GlTexture output;
  GlFramebuffer output_fbo;
  GlTexture canvas_colour;  // lit tool colour (rgb), tool code (a): see kMaxTools
  GlRenderbuffer canvas_depth;
  GlFramebuffer canvas_fbo;
};

/// Canvas rectangles covering one tool in one eye. Each part's bounding box is cut into slices
/// along its longest side (a shaft is 40 times longer than wide), so that a tool crossing the
/// image diagonally gets a staircase of small rectangles rather than one that covers the image.
void toolCanvasRects(const ToolGl& tool, const ToolFrameInput& input, const EyeGl& eye,
                     double near_m, int margin, std::vector<Rect>& rects) {
  const int w = eye.canvas.width;
  const int h = eye.canvas.height;
  const geometry::Pose T_eye_base = eye.T_eye_left * input.T_cam_base;
  for (const auto& part : tool.parts) {
    const geometry::Pose T_eye_link = T_eye_base * input.fk.link(part.link);
    const Eigen::Vector3d lo = part.mesh.bounds().first.cast<double>();
    const Eigen::Vector3d hi = part.mesh.bounds().second.cast<double>();
    const Eigen::Vector3d extent = hi - lo;
    Eigen::Index axis = 0;
    extent.maxCoeff(&axis);
    double others = 0.0;
    for (Eigen::Index k = 0; k < 3; ++k) {
      if (k != axis) others = std::max(others, extent[k]);
    }
    const int slices =
        others > 0.0 ? std::clamp(static_cast<int>(std::ceil(extent[axis] / others)), 1, 48) : 1;
    for (int s = 0; s < slices; ++s) {
      Eigen::Vector3d slo = lo;
      Eigen::Vector3d shi = hi;
      slo[axis] = lo[axis] + extent[axis] * s / slices;
      shi[axis] = lo[axis] + extent[axis] * (s + 1) / slices;
      double u_min = 1e300;
      double v_min = 1e300;
      double u_max = -1e300;
      double v_max = -1e300;
      int in_front = 0;
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d p_link((corner & 1) != 0 ? shi.x() : slo.x(),
                                     (corner & 2) != 0 ? shi.y() : slo.y(),
                                     (corner & 4) != 0 ? shi.z() : slo.z());
        const Eigen::Vector3d p = T_eye_link * p_link;
        if (p.z() <= near_m) continue;
        ++in_front;
        const double u = eye.canvas.K.fx * p.x() / p.z() + eye.canvas.K.cx;
        const double v = eye.canvas.K.fy * p.y() / p.z() + eye.canvas.K.cy;
        u_min = std::min(u_min, u);
        u_max = std::max(u_max, u);
        v_min = std::min(v_min, v);
        v_max = std::max(v_max, v);
      }
      if (in_front == 0) continue;  // wholly behind the near plane: nothing drawn
      if (in_front < 8) {           // crosses the near plane: its projection is unbounded
        rects.push_back({0, 0, w, h});
        continue;
      }
      const double big = 1e7;  // keeps the int conversion defined for points near z = near
      const Rect r = clip(Rect{static_cast<int>(std::floor(std::max(u_min, -big))) - margin,
                               static_cast<int>(std::floor(std::max(v_min, -big))) - margin,
                               static_cast<int>(std::ceil(std::min(u_max, big))) + margin + 1,
                               static_cast<int>(std::ceil(std::min(v_max, big))) + margin + 1},
                          w, h);
      if (!r.empty()) rects.push_back(r);
    }
  }
}

Rect intersection(const Rect& a, const Rect& b) {
  return {std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
}

/// Merges rectangles whose bounding rectangle adds at most 15 % to the pixels they cover
/// (fewer draw calls for hardly more pixels). Each merged rectangle remembers the pixels its parts
/// cover, so that a diagonal staircase stays a staircase instead of growing into its bounding box.
void mergeRects(std::vector<Rect>& rects) {
  std::vector<double> covered;
  for (const Rect& r : rects)
    covered.push_back(static_cast<double>(r.area()));
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < rects.size() && !merged; ++i) {
      for (std::size_t j = i + 1; j < rects.size() && !merged; ++j) {
        const Rect u = unite(rects[i], rects[j]);
        const double both =
            covered[i] + covered[j] - static_cast<double>(intersection(rects[i], rects[j]).area());
        if (static_cast<double>(u.area()) <= 1.15 * both) {
          rects[i] = u;
          covered[i] = both;
          rects.erase(rects.begin() + static_cast<std::ptrdiff_t>(j));
          covered.erase(covered.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
        }
      }
    }
  }
}

/// The parts of a not covered by b (up to four rectangles).
void subtract(const Rect& a, const Rect& b, std::vector<Rect>& out) {
  if (!intersects(a, b)) {
    out.push_back(a);
    return;
  }
  if (b.y0 > a.y0) out.push_back({a.x0, a.y0, a.x1, b.y0});
  if (b.y1 < a.y1) out.push_back({a.x0, b.y1, a.x1, a.y1});
  const int y0 = std::max(a.y0, b.y0);
  const int y1 = std::min(a.y1, b.y1);
  if (b.x0 > a.x0) out.push_back({a.x0, y0, b.x0, y1});
  if (b.x1 < a.x1) out.push_back({b.x1, y0, a.x1, y1});
}

/// Disjoint rectangles covering the union of `rects` (each display pixel composited once).
std::vector<Rect> disjoint(const std::vector<Rect>& rects) {
  std::vector<Rect> done;
  for (const Rect& r : rects) {
    std::vector<Rect> pieces{r};
    for (const Rect& d : done) {
      std::vector<Rect> next;
      for (const Rect& p : pieces)
        subtract(p, d, next);
      pieces = std::move(next);
    }
    done.insert(done.end(), pieces.begin(), pieces.end());
  }
  return done;
}

/// The same field of view at `scale` times the resolution (pixel centres map as (u + 0.5) s - 0.5).
camera::PinholeCanvas scaledCanvas(const camera::PinholeCanvas& canvas, double scale) {
  if (scale == 1.0) return canvas;
  camera::PinholeCanvas out = canvas;
  out.width = static_cast<int>(std::ceil(canvas.width * scale));
  out.height = static_cast<int>(std::ceil(canvas.height * scale));
  out.K.fx = canvas.K.fx * scale;
  out.K.fy = canvas.K.fy * scale;
  out.K.cx = (canvas.K.cx + 0.5) * scale - 0.5;
  out.K.cy = (canvas.K.cy + 0.5) * scale - 0.5;
  return out;
}

bool finitePose(const geometry::Pose& T) {
  return T.matrix().allFinite();
}

}  // namespace

struct StereoArRenderer::Impl {
  StereoArRendererOptions options;
  std::vector<EyeGl> eyes;
  std::vector<ToolGl> tools;
  GlVertexArray empty_vao;
  GlProgram tool_program;
  GlProgram composite_program;
  GlProgram hud_program;
  GlProgram present_program;
  GlTexture hud;
  GlPixelBuffer readback;
  GlTexture layout_texture;
  GlFramebuffer layout_fbo;

  void init(std::vector<camera::CameraModel> cameras, std::vector<geometry::Pose> T_eye_left,
            const StereoArRendererOptions& opts) {
    opts.validate();
    options = opts;
    empty_vao = GlVertexArray::create();
    tool_program = GlProgram::build(shaders::kToolVert, shaders::kToolFrag, "tool");
    composite_program =
        GlProgram::build(shaders::kFullscreenVert, shaders::kCompositeFrag, "composite");
    hud_program = GlProgram::build(shaders::kFullscreenVert, shaders::kHudFrag, "hud");
    present_program = GlProgram::build(shaders::kFullscreenVert, shaders::kPresentFrag, "present");
    readback = GlPixelBuffer::create(GL_PIXEL_PACK_BUFFER);
    for (std::size_t i = 0; i < cameras.size(); ++i) {
      EyeGl eye;
      eye.camera = cameras[i];
      eye.T_eye_left = T_eye_left[i];
      eye.canvas = scaledCanvas(camera::pinholeCanvasCovering(eye.camera, options.canvas_margin_px),
                                options.canvas_scale);
      const camera::DistortionMaps maps = camera::computeDistortionMaps(eye.camera, eye.canvas);
      eye.projection = glProjectionFromVisionIntrinsics(
          eye.canvas.K, eye.canvas.width, eye.canvas.height, options.near_m, options.far_m);
      eye.blocks = makeBlockTable(maps.map_x, maps.map_y, options.block_px);
      const int w = eye.camera.width;
      const int h = eye.camera.height;
      eye.image = GlTexture::create2d(w, h, GL_RGBA8, GL_NEAREST);
      eye.image_fbo = GlFramebuffer::create();
      eye.image_fbo.attachTexture(GL_COLOR_ATTACHMENT0, eye.image);
      eye.image_fbo.requireComplete("eye image");
      for (auto& pbo : eye.uploads)
        pbo = GlPixelBuffer::create(GL_PIXEL_UNPACK_BUFFER);
      // The maps, once. llvmpipe fetches RGBA8 several times faster than RG32F (measured: 9 ms
      // vs 1 ms per 1080p pass), so each entry is stored as its offset from the display pixel,
      // d = m - p, in 16-bit fixed point (two bytes per coordinate, 1/map_scale pixel).
      encodeMap(maps, eye);
      eye.output = GlTexture::create2d(w, h, GL_RGBA8, GL_NEAREST);
      eye.output_fbo = GlFramebuffer::create();
      eye.output_fbo.attachTexture(GL_COLOR_ATTACHMENT0, eye.output);
      eye.output_fbo.requireComplete("eye output");
      const int cw = eye.canvas.width;
      const int ch = eye.canvas.height;
      eye.canvas_colour = GlTexture::create2d(cw, ch, GL_RGBA8, GL_NEAREST);
      eye.canvas_depth = GlRenderbuffer::create(cw, ch, GL_DEPTH_COMPONENT24);
      eye.canvas_fbo = GlFramebuffer::create();
      eye.canvas_fbo.attachTexture(GL_COLOR_ATTACHMENT0, eye.canvas_colour);
      eye.canvas_fbo.attachRenderbuffer(GL_DEPTH_ATTACHMENT, eye.canvas_depth);
      const GLenum buffers[] = {GL_COLOR_ATTACHMENT0};
      glDrawBuffers(1, buffers);
      eye.canvas_fbo.requireComplete("pinhole canvas");
      glClearColor(0.0F, 0.0F, 0.0F, 0.0F);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      checkGl("StereoArRenderer eye targets");
      eyes.push_back(std::move(eye));
    }
  }

  static void encodeMap(const camera::DistortionMaps& maps, EyeGl& eye) {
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
    checkGl("StereoArRenderer distortion map upload");
  }

  void uploadImage(EyeGl& eye, const cv::Mat& image, const char* which) {
    const std::string name = std::string("StereoArRenderer::setImages: ") + which + " image";
    if (image.empty()) throw Error(name + " is empty");
    if (image.type() != CV_8UC3) throw Error(name + " must be CV_8UC3 (BGR)");
    if (image.cols != eye.camera.width || image.rows != eye.camera.height) {
      throw Error(name + " is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                  ", the calibration's is " + std::to_string(eye.camera.width) + "x" +
                  std::to_string(eye.camera.height));
    }
    GlPixelBuffer& pbo = eye.uploads[static_cast<std::size_t>(eye.next_upload)];
    eye.next_upload = 1 - eye.next_upload;
    // BGR -> RGBA on the CPU, straight into the PBO: RGBA is the driver's native layout, so the
    // upload is a copy (measured: 1.8 ms instead of 3.7 ms for BGR at 1080p on llvmpipe).
    const std::size_t bytes = static_cast<std::size_t>(image.cols) * image.rows * 4;
    cv::Mat rgba(image.rows, image.cols, CV_8UC4, pbo.mapForWrite(bytes));
    cv::cvtColor(image, rgba, cv::COLOR_BGR2RGBA);
    pbo.unmap();
    eye.image.bind(0);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, image.cols, image.rows, GL_RGBA, GL_UNSIGNED_BYTE,
                    nullptr);
    GlPixelBuffer::unbind(GL_PIXEL_UNPACK_BUFFER);
    checkGl("StereoArRenderer::setImages upload");
    eye.has_image = true;
  }

  void drawFullscreen() const {
    empty_vao.bind();
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }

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
      toolCanvasRects(tools[t], inputs[t], eye, options.near_m, options.bbox_margin_px,
                      canvas_rects);
      if (canvas_rects.size() == before) continue;
      in_view.push_back(t);
      outline = outline || inputs[t].outline;
    }
    mergeRects(canvas_rects);
    // The display pixels that sample those rectangles; a tool whose rectangles only reach the
    // canvas margin is not in this eye.
    std::vector<Rect> display_rects;
    for (const Rect& r : canvas_rects) {
      const Rect d = eye.blocks.displayRectSampling(r, w, h);
      if (!d.empty()) display_rects.push_back(d);
    }
    mergeRects(display_rects);
    display_rects = disjoint(display_rects);

    // Pinhole pass. The canvas must hold nothing outside this frame's tools, because a display
    // rectangle may sample the canvas beyond its own tool rectangle: clear what the last frame
    // drew and what this frame will draw, then draw the tools scissored to each rectangle.
    eye.canvas_fbo.bind();
    glViewport(0, 0, eye.canvas.width, eye.canvas.height);
    glEnable(GL_SCISSOR_TEST);
    glClearColor(0.0F, 0.0F, 0.0F, 0.0F);
    const auto scissor = [](const Rect& r) { glScissor(r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0); };
    std::vector<Rect> to_clear = eye.dirty;
    if (!display_rects.empty())
      to_clear.insert(to_clear.end(), canvas_rects.begin(), canvas_rects.end());
    mergeRects(to_clear);
    for (const Rect& r : disjoint(to_clear)) {
      scissor(r);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    }
    eye.dirty.clear();
    if (display_rects.empty()) {
      glDisable(GL_SCISSOR_TEST);
      return 0;
    }
    eye.dirty = canvas_rects;
    glEnable(GL_DEPTH_TEST);
    tool_program.use();
    tool_program.set("u_projection", eye.projection);
    tool_program.set("u_ambient", options.ambient);
    tool_program.set("u_specular", options.specular);
    tool_program.set("u_shininess", options.shininess);
    // Each part once, scissored to the bounding rectangle of all: the rectangles cover every
    // part's projection, so nothing lands outside what was cleared. (Drawing every tool in every
    // rectangle repeated the vertex work once per rectangle.)
    Rect all;
    for (const Rect& r : canvas_rects)
      all = unite(all, r);
    scissor(all);
    for (const std::size_t t : in_view) {
      const ToolFrameInput& input = inputs[t];
      tool_program.set("u_colour", input.colour_rgb);
      tool_program.set("u_tool_code", static_cast<float>(t + 1) / 255.0F);
      const geometry::Pose T_eye_base = eye.T_eye_left * input.T_cam_base;
      for (const auto& part : tools[t].parts) {
        tool_program.set("u_model_view",
                         glViewFromVisionPose(T_eye_base * input.fk.link(part.link)));
        part.mesh.draw();
      }
    }
    for (const std::size_t t : in_view)
      drawn[t] = true;
    glDisable(GL_DEPTH_TEST);
    checkGl("StereoArRenderer pinhole pass");

    // Composite, scissored to the display pixels that sample the tools' rectangles.
    eye.output_fbo.bind();
    glViewport(0, 0, w, h);
    composite_program.use();
    composite_program.set("u_image", 0);
    composite_program.set("u_map", 1);
    composite_program.set("u_canvas", 2);
    // Per tool code (0: no tool): opacity and outline flag, looked up per canvas texel.
    std::array<float, kMaxTools + 1> tool_alpha{};
    std::array<float, kMaxTools + 1> tool_outline{};
    for (const std::size_t t : in_view) {
      tool_alpha[t + 1] = std::clamp(inputs[t].alpha, 0.0F, 1.0F);
      tool_outline[t + 1] = inputs[t].outline ? 1.0F : 0.0F;
    }
    glUniform1fv(composite_program.location("u_tool_alpha"), kMaxTools + 1, tool_alpha.data());
    glUniform1fv(composite_program.location("u_tool_outline"), kMaxTools + 1, tool_outline.data());
    composite_program.set("u_canvas_size", Eigen::Vector2f(static_cast<float>(eye.canvas.width),
                                                           static_cast<float>(eye.canvas.height)));
    composite_program.set("u_map_scale", eye.map_scale);
    composite_program.set("u_map_offset", eye.map_offset);
    composite_program.set("u_outline_enabled", outline ? 1 : 0);
    composite_program.set("u_outline_offset",
                          static_cast<float>(options.outline_offset_px * options.canvas_scale));
    composite_program.set("u_dash", static_cast<float>(options.outline_dash_px));
    composite_program.set("u_outline_colour", options.outline_rgb);
    eye.image.bind(0);
    eye.map.bind(1);
    eye.canvas_colour.bind(2);
    long long pixels = 0;
    for (const Rect& r : display_rects) {
      scissor(r);
      drawFullscreen();
      pixels += r.area();
    }
    glDisable(GL_SCISSOR_TEST);
    checkGl("StereoArRenderer composite");
    return pixels;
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
  for (const auto& part : parts) {
    tool.parts.push_back({part.name, part.link, GlMesh(part.mesh_link, part.name)});
  }
  impl_->tools.push_back(std::move(tool));
  return impl_->tools.size() - 1;
}

std::size_t StereoArRenderer::toolCount() const {
  return impl_->tools.size();
}

void StereoArRenderer::setImages(const cv::Mat& left, const cv::Mat& right) {
  impl_->uploadImage(impl_->eyes[0], left, "left");
  if (impl_->eyes.size() > 1) impl_->uploadImage(impl_->eyes[1], right, "right");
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
    report.composited_pixels += impl_->renderEye(eye, inputs, drawable, drawn);
    impl_->drawHud(eye);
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
cv::Mat readBack(GlPixelBuffer& pbo, unsigned int fbo, int width, int height) {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  const std::size_t bytes = static_cast<std::size_t>(width) * height * 3;
  pbo.allocate(bytes, GL_STREAM_READ);
  glReadPixels(0, 0, width, height, GL_BGR, GL_UNSIGNED_BYTE, nullptr);
  checkGl("StereoArRenderer readback");
  cv::Mat out(height, width, CV_8UC3);
  const void* data = pbo.mapForRead();
  std::memcpy(out.data, data, bytes);
  pbo.unmap();
  GlPixelBuffer::unbind(GL_PIXEL_PACK_BUFFER);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  return out;
}
}  // namespace

cv::Mat StereoArRenderer::readEye(Eye eye) {
  EyeGl& e = impl_->eyes[eyeIndex(eye, impl_->eyes.size())];
  return readBack(impl_->readback, e.output_fbo.id(), e.camera.width, e.camera.height);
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
  return readBack(impl_->readback, impl_->layout_fbo.id(), w, h);
}

void StereoArRenderer::present(OutputLayout layout, unsigned int fbo, int target_width,
                               int target_height, bool flip_y) {
  const EyeGl& left = impl_->eyes[0];
  const EyeGl& right = impl_->eyes.size() > 1 ? impl_->eyes[1] : impl_->eyes[0];
  const int w = left.camera.width;
  const int h = left.camera.height;
  const bool same_size = right.camera.width == w && right.camera.height == h;
  const bool one_eye = layout == OutputLayout::kLeftOnly || layout == OutputLayout::kRightOnly;
  // Unscaled copies are blits: a plain copy of memory when unflipped, and still about twice as
  // fast as the shader when flipped for a window (measured on llvmpipe: 3.8 vs 7.3 ms at 1080p).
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
