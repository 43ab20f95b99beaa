#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <epoxy/gl.h>
#include <optional>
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
#include "silhouette_edges.hpp"
#include "tool_footprint.hpp"
#include "vertex_warp.hpp"
#include "view_aligned_cylinder.hpp"

namespace sarpd::render {

namespace {

using detail::BlockTable;
using detail::Rect;

/// The pinhole pass writes each tool's code (index + 1) into the canvas alpha, and the composite
/// looks up its opacity and outline flag in uniform arrays of this size (composite.frag.glsl).
/// One RGBA8 target instead of colour + mask halves what the tool pass writes and what the
/// composite fetches.
constexpr std::size_t kMaxTools = 15;

/// The vertex warp's frames per depth-buffer clear: 4 stencil bits hold the frame in the cycle
/// (the other 4 the tool code, up to kMaxTools), and 2^24 / 16 depth levels per frame still
/// resolve 0.01 mm at 12 cm.
constexpr int kWarpSlices = 16;

/// The vertex warp draws only what lies this many near distances in front of the eye.
constexpr double kWarpNearMargin = 1.5;

/// Whether every corner of the bounds lies at least min_depth in front of the eye.
bool inFrontOf(const std::pair<Eigen::Vector3f, Eigen::Vector3f>& bounds,
               const geometry::Pose& T_eye_link, double min_depth) {
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p((corner & 1) != 0 ? bounds.second.x() : bounds.first.x(),
                            (corner & 2) != 0 ? bounds.second.y() : bounds.first.y(),
                            (corner & 4) != 0 ? bounds.second.z() : bounds.first.z());
    if ((T_eye_link * p).z() < min_depth) return false;
  }
  return true;
}

struct ToolPartGl {
  std::string name;
  kinematics::PsmLink link;
  GlMesh mesh;
  /// Closed and wound outward: its back faces are hidden, so the vertex warp culls them (half
  /// the triangles llvmpipe sets up, and no second blend of the far side).
  bool cull = false;
  detail::SilhouetteEdges edges;           ///< the vertex warp's outline
  std::vector<Eigen::Vector3f> positions;  ///< the mesh's, for the outline
  /// Vertex warp of a CylinderPart: the cross-section remade per eye (view_aligned_cylinder.hpp),
  /// drawn from one dynamic mesh per eye instead of `mesh`.
  std::optional<detail::ViewAlignedCylinder> cylinder;
  std::vector<GlMesh> eye_meshes;
};

struct ToolGl {
  std::vector<ToolPartGl> parts;
};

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
  int pending_upload = -1;  // a staged PBO not yet copied into `image` (commitImage)
  bool has_image = false;
  GlTexture map;            // RGBA8: fixed-point (map - pixel), see encodeMap
  float map_scale = 1.0F;   // fixed-point units per pixel
  float map_offset = 0.0F;  // fixed-point code of a zero offset
  GlTexture output;
  GlFramebuffer output_fbo;
  GlRenderbuffer output_depth_stencil;  // vertex warp only
  double warp_r_max = 1.0;              // vertex warp only: warpClampRadius
  int warp_frame = 0;                   // vertex warp only: the frame's depth slice, see vertexWarp
  GlVertexArray outline_vao;            // vertex warp only: this eye's outline quads
  GlBuffer outline_vertices;
  GlTexture canvas_colour;  // this and the rest: map composite only  // lit tool colour (rgb), tool
                            // code (a): see kMaxTools
  GlRenderbuffer canvas_depth;
  GlFramebuffer canvas_fbo;
};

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
  GlProgram warp_program;
  GlProgram outline_program;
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
    if (options.distortion == DistortionMethod::kVertexWarp) {
      warp_program = GlProgram::build(shaders::kToolWarpVert, shaders::kToolWarpFrag, "tool warp");
      outline_program = GlProgram::build(shaders::kOutlineVert, shaders::kOutlineFrag, "outline");
    }
    readback = GlPixelBuffer::create(GL_PIXEL_PACK_BUFFER);
    for (std::size_t i = 0; i < cameras.size(); ++i) {
      EyeGl eye;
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
      if (options.distortion == DistortionMethod::kVertexWarp) {
        eye.warp_r_max = detail::warpClampRadius(eye.camera, eye.canvas);
        // Per eye, so that writing one eye's outline never waits for the other's to be drawn.
        eye.outline_vao = GlVertexArray::create();
        eye.outline_vao.bind();
        eye.outline_vertices = GlBuffer::create();
        eye.outline_vertices.setData(GL_ARRAY_BUFFER, nullptr, 0, GL_STREAM_DRAW);
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(detail::OutlineVertex), nullptr);
        glBindVertexArray(0);
        eye.output_depth_stencil = GlRenderbuffer::create(w, h, GL_DEPTH24_STENCIL8);
        eye.output_fbo.attachRenderbuffer(GL_DEPTH_STENCIL_ATTACHMENT, eye.output_depth_stencil);
        eye.output_fbo.requireComplete("eye output");
        glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
        checkGl("StereoArRenderer eye targets");
        eyes.push_back(std::move(eye));
        continue;
      }
      eye.output_fbo.requireComplete("eye output");
      // The maps, once. llvmpipe fetches RGBA8 several times faster than RG32F (measured: 9 ms
      // vs 1 ms per 1080p pass), so each entry is stored as its offset from the display pixel,
      // d = m - p, in 16-bit fixed point (two bytes per coordinate, 1/map_scale pixel).
      encodeMap(maps, eye);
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

  /// Validates the image and converts it into the eye's next PBO; the texture copy from the PBO
  /// is commitImage's (done at once for the first eye; for the others when render() reaches
  /// them, so that it overlaps the drawing of the eye before).
  void stageImage(EyeGl& eye, const cv::Mat& image, const char* which) {
    const std::string name = std::string("StereoArRenderer::setImages: ") + which + " image";
    if (image.empty()) throw Error(name + " is empty");
    if (image.type() != CV_8UC3) throw Error(name + " must be CV_8UC3 (BGR)");
    if (image.cols != eye.camera.width || image.rows != eye.camera.height) {
      throw Error(name + " is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                  ", the calibration's is " + std::to_string(eye.camera.width) + "x" +
                  std::to_string(eye.camera.height));
    }
    commitImage(eye);  // an earlier image never rendered: keep the order of uploads
    GlPixelBuffer& pbo = eye.uploads[static_cast<std::size_t>(eye.next_upload)];
    eye.pending_upload = eye.next_upload;
    eye.next_upload = 1 - eye.next_upload;
    // BGR -> RGBA on the CPU, straight into the PBO: RGBA is the driver's native layout, so the
    // upload is a copy (measured: 1.8 ms instead of 3.7 ms for BGR at 1080p on llvmpipe).
    const std::size_t bytes = static_cast<std::size_t>(image.cols) * image.rows * 4;
    cv::Mat rgba(image.rows, image.cols, CV_8UC4, pbo.mapForWrite(bytes));
    cv::cvtColor(image, rgba, cv::COLOR_BGR2RGBA);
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
    if (options.distortion == DistortionMethod::kVertexWarp)
      return vertexWarp(eye, inputs, in_view, display_rects, outline);
    return mapComposite(eye, inputs, in_view, canvas_rects, display_rects, outline);
  }

  /// Vertex warp: the depth and stencil cleared where the tools were and will be; the parts
  /// drawn nearest first, each distorted per vertex, depth-tested and blended over the image once
  /// per tool (the stencil holds the tool's code); then the silhouette outline.
  long long vertexWarp(EyeGl& eye, std::span<const ToolFrameInput> inputs,
                       const std::vector<std::size_t>& in_view,
                       const std::vector<Rect>& display_rects, bool outline) {
    const int w = eye.camera.width;
    const int h = eye.camera.height;
    eye.output_fbo.bind();
    glViewport(0, 0, w, h);
    if (in_view.empty()) return 0;
    // No clear per frame: clearing depth and stencil cost 0.75 ms per 1080p eye on llvmpipe,
    // more than the tools. Instead each frame of a cycle of kWarpSlices gets its own slice of
    // the depth range, nearer than every earlier one, and its own stencil codes (tool + 1 in the
    // low bits, the frame in the high ones), so nothing left from an earlier frame can hide or
    // block this one; the buffers are cleared once a cycle.
    const int slice = eye.warp_frame;
    eye.warp_frame = (eye.warp_frame + 1) % kWarpSlices;
    if (slice == 0) glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    glDepthRange(1.0 - static_cast<double>(slice + 1) / kWarpSlices,
                 1.0 - static_cast<double>(slice) / kWarpSlices);

    struct Item {
      double depth;
      std::size_t tool;
      ToolPartGl* part;
      geometry::Pose T_eye_link;
      Mesh view_mesh;  // a view-aligned cylinder's mesh for this eye (empty otherwise)
    };
    const auto eye_index = static_cast<std::size_t>(&eye - eyes.data());
    std::vector<Item> items;
    for (const std::size_t t : in_view) {
      const geometry::Pose T_eye_base = eye.T_eye_left * inputs[t].T_cam_base;
      for (auto& part : tools[t].parts) {
        const geometry::Pose T = T_eye_base * inputs[t].fk.link(part.link);
        const Eigen::Vector3d centre =
            0.5 * (part.mesh.bounds().first + part.mesh.bounds().second).cast<double>();
        // The warp's clip coordinates are not linear in the point, so GL cannot clip what
        // crosses the near plane: a shaft is cut short of it, any other part must lie wholly
        // beyond it (a part at the lens is skipped; the map composite would draw it).
        Mesh view_mesh;
        if (part.cylinder) {
          std::optional<Mesh> cut = part.cylinder->meshFor(T, kWarpNearMargin * options.near_m);
          if (!cut) continue;
          view_mesh = std::move(*cut);
        } else if (!inFrontOf(part.mesh.bounds(), T, kWarpNearMargin * options.near_m)) {
          continue;
        }
        items.push_back({(T * centre).z(), t, &part, T, std::move(view_mesh)});
      }
    }
    // Nearest first: the depth test then rejects what is behind before it is shaded, and the
    // stencil's once-per-tool blend keeps the nearest surface.
    std::stable_sort(items.begin(), items.end(),
                     [](const Item& a, const Item& b) { return a.depth < b.depth; });
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glEnable(GL_STENCIL_TEST);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    // Rows run top-down in the display (GL y = image row), which mirrors the picture: an
    // outward, counter-clockwise face arrives clockwise.
    glFrontFace(GL_CW);
    glCullFace(GL_BACK);
    warp_program.use();
    setWarpCamera(warp_program, eye);
    warp_program.set("u_ambient", options.ambient);
    warp_program.set("u_specular", options.specular);
    warp_program.set("u_shininess", options.shininess);
    for (const Item& item : items) {
      const ToolFrameInput& input = inputs[item.tool];
      const float alpha = std::clamp(input.alpha, 0.0F, 1.0F);
      // Nothing to blend: skipping keeps alpha = 0 bit-exact.
      if (alpha <= 0.0F) continue;
      warp_program.set("u_colour", input.colour_rgb);
      warp_program.set("u_alpha", alpha);
      glStencilFunc(GL_NOTEQUAL, static_cast<GLint>((item.tool + 1) | (slice << 4)), 0xFF);
      if (item.part->cull) {
        glEnable(GL_CULL_FACE);
      } else {
        glDisable(GL_CULL_FACE);
      }
      const Eigen::Matrix4f model_view = item.T_eye_link.matrix().cast<float>();
      glUniformMatrix4fv(warp_program.location("u_model_view"), 1, GL_FALSE, model_view.data());
      if (item.part->cylinder) {
        GlMesh& mesh = item.part->eye_meshes[eye_index];
        mesh.updateVertices(item.view_mesh);
        mesh.draw();
      } else {
        item.part->mesh.draw();
      }
    }
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glDisable(GL_STENCIL_TEST);
    checkGl("StereoArRenderer vertex warp");

    if (outline) {
      std::vector<detail::SilhouetteEdge> edges;
      std::vector<detail::OutlineVertex> segments;
      struct Range {
        std::size_t tool;
        std::size_t first;
        std::size_t count;
      };
      std::vector<Range> ranges;  // one per outlined tool: its own stencil code
      const detail::OutlineCamera camera{&eye.camera, eye.warp_r_max, options.near_m};
      for (const std::size_t t : in_view) {
        if (!inputs[t].outline) continue;
        const std::size_t first = segments.size();
        for (const Item& item : items) {
          if (item.tool != t) continue;
          edges.clear();
          const Eigen::Vector3f eye_in_link = item.T_eye_link.inverse().translation().cast<float>();
          item.part->edges.silhouette(
              item.part->cylinder ? item.view_mesh.positions : item.part->positions, eye_in_link,
              edges);
          detail::appendOutlineSegments(edges, item.T_eye_link, camera,
                                        options.warp_outline_width_px, segments);
        }
        ranges.push_back({t, first, segments.size() - first});
      }
      if (!segments.empty()) {
        eye.outline_vao.bind();
        eye.outline_vertices.setData(GL_ARRAY_BUFFER, segments.data(),
                                     segments.size() * sizeof(detail::OutlineVertex),
                                     GL_STREAM_DRAW);
        // Hidden behind a nearer surface, never written into the depth. The segments lie just
        // outside their part's silhouette; the stencil keeps them off the tool's own pixels, so
        // only its outer contour is drawn (silhouettes of one part in front of another of the
        // same tool are not).
        glDepthFunc(GL_LEQUAL);
        glDepthMask(GL_FALSE);
        glEnable(GL_STENCIL_TEST);
        glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
        outline_program.use();
        outline_program.set("u_size",
                            Eigen::Vector2f(static_cast<float>(w), static_cast<float>(h)));
        outline_program.set("u_depth_range", Eigen::Vector2f(static_cast<float>(options.near_m),
                                                             static_cast<float>(options.far_m)));
        outline_program.set("u_bias_m", static_cast<float>(options.outline_depth_bias_m));
        outline_program.set("u_dash", static_cast<float>(options.outline_dash_px));
        outline_program.set("u_outline_colour", options.outline_rgb);
        for (const Range& r : ranges) {
          glStencilFunc(GL_NOTEQUAL, static_cast<GLint>((r.tool + 1) | (slice << 4)), 0xFF);
          // 1-px lines: llvmpipe sets up one primitive per segment instead of two triangles
          // (measured 0.5 ms a stereo 1080p frame less for the bench's two tools).
          glDrawArrays(options.warp_outline_width_px <= 1.0 ? GL_LINES : GL_TRIANGLES,
                       static_cast<GLint>(r.first), static_cast<GLsizei>(r.count));
        }
        glDisable(GL_STENCIL_TEST);
        glDepthMask(GL_TRUE);
        glDepthFunc(GL_LESS);
        glBindVertexArray(0);
      }
      checkGl("StereoArRenderer outline");
    }
    glDisable(GL_DEPTH_TEST);
    glDepthRange(0.0, 1.0);
    long long pixels = 0;
    for (const Rect& r : display_rects)
      pixels += r.area();
    return pixels;
  }

  void setWarpCamera(const GlProgram& program, const EyeGl& eye) const {
    const camera::CameraModel& c = eye.camera;
    glUniform4f(program.location("u_intrinsics"), static_cast<float>(c.K.fx),
                static_cast<float>(c.K.fy), static_cast<float>(c.K.cx), static_cast<float>(c.K.cy));
    std::array<float, 8> k{};
    for (std::size_t i = 0; i < k.size(); ++i)
      k[i] = static_cast<float>(c.D.k[i]);
    glUniform1fv(program.location("u_k"), static_cast<GLsizei>(k.size()), k.data());
    program.set("u_r_max", static_cast<float>(eye.warp_r_max));
    program.set("u_size",
                Eigen::Vector2f(static_cast<float>(c.width), static_cast<float>(c.height)));
    program.set("u_depth_range", Eigen::Vector2f(static_cast<float>(options.near_m),
                                                 static_cast<float>(options.far_m)));
  }

  /// The paper's method: the pinhole pass into the canvas, then the composite through the map.
  long long mapComposite(EyeGl& eye, std::span<const ToolFrameInput> inputs,
                         const std::vector<std::size_t>& in_view,
                         const std::vector<Rect>& canvas_rects,
                         const std::vector<Rect>& display_rects, bool outline) {
    const int w = eye.camera.width;
    const int h = eye.camera.height;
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
    detail::mergeRects(to_clear);
    for (const Rect& r : detail::disjoint(to_clear)) {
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
      all = detail::unite(all, r);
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
  for (const auto& part : parts) {
    GlMesh mesh(part.mesh_link, part.name);  // validates
    const bool cull = isClosed(part.mesh_link) && signedVolume(part.mesh_link) > 0.0;
    ToolPartGl gl{part.name,
                  part.link,
                  std::move(mesh),
                  cull,
                  detail::SilhouetteEdges(part.mesh_link),
                  part.mesh_link.positions,
                  std::nullopt,
                  {}};
    if (part.cylinder && impl_->options.distortion == DistortionMethod::kVertexWarp) {
      gl.cylinder.emplace(part.cylinder->radius, part.cylinder->z_rings);
      const Mesh initial = gl.cylinder->meshFor(Eigen::Vector3d(1.0, 0.0, 0.0));
      gl.cull = true;
      gl.edges = detail::SilhouetteEdges(initial);
      for (std::size_t e = 0; e < impl_->eyes.size(); ++e)
        gl.eye_meshes.emplace_back(initial, part.name + " (view-aligned)");
    }
    tool.parts.push_back(std::move(gl));
  }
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
    // GPU) draw the left eye, flushed below: measured 1.5 ms a stereo 1080p frame less.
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
