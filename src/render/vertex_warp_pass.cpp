#include "vertex_warp_pass.hpp"

#include <algorithm>
#include <array>
#include <epoxy/gl.h>
#include <optional>
#include <utility>

#include <sarpd/common/error.hpp>
#include <sarpd/render/gl_check.hpp>

#include "embedded_shaders.hpp"
#include "vertex_warp.hpp"

namespace sarpd::render::detail {

namespace {

/// Frames per depth-buffer clear: 4 stencil bits hold the frame in the cycle (the other 4 the
/// tool code, up to kMaxTools), and 2^24 / 16 depth levels per frame still resolve 0.01 mm at
/// 12 cm.
constexpr int kSlices = 16;
static_assert(kMaxTools < 16, "the tool code must fit the stencil's low 4 bits");

/// Only what lies this many near distances in front of the eye is drawn.
constexpr double kNearMargin = 1.5;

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

}  // namespace

VertexWarpPass::VertexWarpPass(const StereoArRendererOptions& options)
    : options_(options),
      warp_program_(GlProgram::build(shaders::kToolWarpVert, shaders::kToolWarpFrag, "tool warp")),
      warp_occluded_program_(GlProgram::build(
          shaders::kToolWarpVert, withOccluderTest(shaders::kToolWarpFrag), "tool warp, occluded")),
      outline_program_(GlProgram::build(shaders::kOutlineVert, shaders::kOutlineFrag, "outline")) {}

void VertexWarpPass::addEye(PassEye& eye, const camera::DistortionMaps& /*maps*/) {
  if (eye.index != eyes_.size()) throw Error("VertexWarpPass::addEye: eyes out of order");
  Eye e;
  e.r_max = warpClampRadius(eye.camera, eye.canvas);
  e.outline_vao = GlVertexArray::create();
  e.outline_vao.bind();
  e.outline_vertices = GlBuffer::create();
  e.outline_vertices.setData(GL_ARRAY_BUFFER, nullptr, 0, GL_STREAM_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(OutlineVertex), nullptr);
  glBindVertexArray(0);
  e.depth_stencil =
      GlRenderbuffer::create(eye.camera.width, eye.camera.height, GL_DEPTH24_STENCIL8);
  eye.output_fbo.attachRenderbuffer(GL_DEPTH_STENCIL_ATTACHMENT, e.depth_stencil);
  eye.output_fbo.requireComplete("eye output");  // and bound
  glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  checkGl("VertexWarpPass eye targets");
  eyes_.push_back(std::move(e));
}

void VertexWarpPass::addTool(std::span<const ToolPartMesh> parts) {
  std::vector<Part> tool;
  for (const ToolPartMesh& part : parts) {
    Part p{isClosed(part.mesh_link) && signedVolume(part.mesh_link) > 0.0,
           SilhouetteEdges(part.mesh_link),
           part.mesh_link.positions,
           std::nullopt,
           {}};
    if (part.cylinder) {
      p.cylinder.emplace(part.cylinder->radius, part.cylinder->z_rings);
      const Mesh initial = p.cylinder->meshFor(Eigen::Vector3d(1.0, 0.0, 0.0));
      p.cull = true;
      p.edges = SilhouetteEdges(initial);
      for (std::size_t e = 0; e < eyes_.size(); ++e)
        p.eye_meshes.emplace_back(initial, part.name + " (view-aligned)");
    }
    tool.push_back(std::move(p));
  }
  tools_.push_back(std::move(tool));
}

/// The depth and stencil are not cleared per frame; the parts are drawn nearest first, each
/// distorted per vertex, depth-tested and blended over the image once per tool (the stencil holds
/// the tool's code); then the silhouette outline.
long long VertexWarpPass::draw(const PassEye& eye, const PassFrame& frame) {
  Eye& state = eyes_[eye.index];
  const int w = eye.camera.width;
  const int h = eye.camera.height;
  eye.output_fbo.bind();
  glViewport(0, 0, w, h);
  if (frame.in_view.empty()) return 0;
  // No clear per frame (a clear of depth and stencil costs more than the tools on llvmpipe):
  // each frame of a cycle of kSlices gets its own slice of the depth range, nearer than every
  // earlier one, and its own stencil codes (tool + 1 in the low bits, the frame in the high
  // ones), so nothing left from an earlier frame can hide or block this one; the buffers are
  // cleared once a cycle.
  const int slice = state.frame;
  state.frame = (state.frame + 1) % kSlices;
  if (slice == 0) glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  glDepthRange(1.0 - static_cast<double>(slice + 1) / kSlices,
               1.0 - static_cast<double>(slice) / kSlices);

  struct Item {
    double depth;
    std::size_t tool;
    const ToolPartGl* part;
    Part* warp;
    geometry::Pose T_eye_link;
    Mesh view_mesh;  // a view-aligned cylinder's mesh for this eye (empty otherwise)
  };
  std::vector<Item> items;
  for (const std::size_t t : frame.in_view) {
    const ToolFrameInput& input = frame.inputs[t];
    const geometry::Pose T_eye_base = eye.T_eye_left * input.T_cam_base;
    const std::vector<ToolPartGl>& parts = frame.tools[t].parts;
    for (std::size_t p = 0; p < parts.size(); ++p) {
      const ToolPartGl& part = parts[p];
      Part& warp = tools_[t][p];
      const geometry::Pose T = T_eye_base * input.fk.link(part.link);
      const Eigen::Vector3d centre =
          0.5 * (part.mesh.bounds().first + part.mesh.bounds().second).cast<double>();
      // The warp's clip coordinates are not linear in the point, so GL cannot clip what
      // crosses the near plane: a shaft is cut short of it, any other part must lie wholly
      // beyond it (a part at the lens is skipped; the map composite would draw it).
      Mesh view_mesh;
      if (warp.cylinder) {
        std::optional<Mesh> cut = warp.cylinder->meshFor(T, kNearMargin * options_.near_m);
        if (!cut) continue;
        view_mesh = std::move(*cut);
      } else if (!inFrontOf(part.mesh.bounds(), T, kNearMargin * options_.near_m)) {
        continue;
      }
      items.push_back({(T * centre).z(), t, &part, &warp, T, std::move(view_mesh)});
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
  const GlProgram& program = frame.occluder ? warp_occluded_program_ : warp_program_;
  program.use();
  setWarpUniformsFromVisionCamera(program, eye);
  program.set("u_ambient", options_.ambient);
  program.set("u_specular", options_.specular);
  program.set("u_shininess", options_.shininess);
  // The fragments' points in the left camera, for the occluder test.
  program.set("u_left_from_eye", Eigen::Matrix4f(eye.T_eye_left.inverse().matrix().cast<float>()));
  if (frame.occluder) setOccluderUniforms(program, *frame.occluder, 3);
  for (const Item& item : items) {
    const ToolFrameInput& input = frame.inputs[item.tool];
    const float alpha = std::clamp(input.alpha, 0.0F, 1.0F);
    // Nothing to blend: skipping keeps alpha = 0 bit-exact.
    if (alpha <= 0.0F) continue;
    program.set("u_colour", input.colour_rgb);
    program.set("u_alpha", alpha);
    glStencilFunc(GL_NOTEQUAL, static_cast<GLint>((item.tool + 1) | (slice << 4)), 0xFF);
    if (item.warp->cull) {
      glEnable(GL_CULL_FACE);
    } else {
      glDisable(GL_CULL_FACE);
    }
    // The vision pose as is: the shader projects vision camera-frame points itself.
    const Eigen::Matrix4f model_view = item.T_eye_link.matrix().cast<float>();
    glUniformMatrix4fv(program.location("u_model_view"), 1, GL_FALSE, model_view.data());
    if (item.warp->cylinder) {
      GlMesh& mesh = item.warp->eye_meshes[eye.index];
      mesh.updateVertices(item.view_mesh);
      mesh.draw();
    } else {
      item.part->mesh.draw();
    }
  }
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glDisable(GL_STENCIL_TEST);
  checkGl("VertexWarpPass tools");

  if (frame.outline) {
    std::vector<SilhouetteEdge> edges;
    std::vector<OutlineVertex> segments;
    struct Range {
      std::size_t tool;
      std::size_t first;
      std::size_t count;
    };
    std::vector<Range> ranges;  // one per outlined tool: its own stencil code
    const OutlineCamera camera{&eye.camera, state.r_max, options_.near_m};
    for (const std::size_t t : frame.in_view) {
      if (!frame.inputs[t].outline) continue;
      const std::size_t first = segments.size();
      for (const Item& item : items) {
        if (item.tool != t) continue;
        edges.clear();
        const Eigen::Vector3f eye_in_link = item.T_eye_link.inverse().translation().cast<float>();
        item.warp->edges.silhouette(
            item.warp->cylinder ? item.view_mesh.positions : item.warp->positions, eye_in_link,
            edges);
        appendOutlineSegments(edges, item.T_eye_link, camera, options_.warp_outline_width_px,
                              segments);
      }
      ranges.push_back({t, first, segments.size() - first});
    }
    if (!segments.empty()) {
      state.outline_vao.bind();
      state.outline_vertices.setData(GL_ARRAY_BUFFER, segments.data(),
                                     segments.size() * sizeof(OutlineVertex), GL_STREAM_DRAW);
      // Hidden behind a nearer surface, never written into the depth. The segments lie just
      // outside their part's silhouette; the stencil keeps them off the tool's own pixels, so
      // only its outer contour is drawn (silhouettes of one part in front of another of the
      // same tool are not).
      glDepthFunc(GL_LEQUAL);
      glDepthMask(GL_FALSE);
      glEnable(GL_STENCIL_TEST);
      glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
      outline_program_.use();
      outline_program_.set("u_size", Eigen::Vector2f(static_cast<float>(w), static_cast<float>(h)));
      outline_program_.set("u_depth_range", Eigen::Vector2f(static_cast<float>(options_.near_m),
                                                            static_cast<float>(options_.far_m)));
      outline_program_.set("u_bias_m", static_cast<float>(options_.outline_depth_bias_m));
      outline_program_.set("u_dash", static_cast<float>(options_.outline_dash_px));
      outline_program_.set("u_outline_colour", options_.outline_rgb);
      for (const Range& r : ranges) {
        glStencilFunc(GL_NOTEQUAL, static_cast<GLint>((r.tool + 1) | (slice << 4)), 0xFF);
        // 1-px lines: llvmpipe sets up one primitive per segment instead of two triangles.
        glDrawArrays(options_.warp_outline_width_px <= 1.0 ? GL_LINES : GL_TRIANGLES,
                     static_cast<GLint>(r.first), static_cast<GLsizei>(r.count));
      }
      glDisable(GL_STENCIL_TEST);
      glDepthMask(GL_TRUE);
      glDepthFunc(GL_LESS);
      glBindVertexArray(0);
    }
    checkGl("VertexWarpPass outline");
  }
  glDisable(GL_DEPTH_TEST);
  glDepthRange(0.0, 1.0);
  long long pixels = 0;
  for (const Rect& r : frame.display_rects)
    pixels += r.area();
  return pixels;
}

void VertexWarpPass::setWarpUniformsFromVisionCamera(const GlProgram& program,
                                                     const PassEye& eye) const {
  setLensUniformsFromVisionCamera(program, eye.camera, "u_intrinsics", "u_k", "u_size");
  program.set("u_r_max", static_cast<float>(eyes_[eye.index].r_max));
  program.set("u_depth_range", Eigen::Vector2f(static_cast<float>(options_.near_m),
                                               static_cast<float>(options_.far_m)));
}

}  // namespace sarpd::render::detail
