#include <algorithm>
#include <cmath>
#include <epoxy/gl.h>
#include <optional>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/camera/distortion_maps.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/render/gl_camera.hpp>
#include <sarpd/render/gl_check.hpp>
#include <sarpd/render/gl_mesh.hpp>
#include <sarpd/render/gl_objects.hpp>
#include <sarpd/sim/endoscope_renderer.hpp>
#include <sarpd/sim/image_effects.hpp>

#include "sim_embedded_shaders.hpp"

namespace sarpd::sim {
namespace {

constexpr const char* kLook = "EndoscopeLookOptions";
// Tool ids are written to an 8-bit target, 0 meaning "no tool".
constexpr std::size_t kMaxTools = 254;

void requireFinitePositive(double value, const char* field) {
  if (!std::isfinite(value) || value <= 0.0)
    throw Error::inOptions(kLook, field, fmt::format("must be finite and > 0, got {}", value));
}

void requireRange(double value, double lo, double hi, const char* field) {
  if (!std::isfinite(value) || value < lo || value > hi)
    throw Error::inOptions(kLook, field, fmt::format("must be in [{}, {}], got {}", lo, hi, value));
}

void requireColour(const Eigen::Vector3f& c, const char* field) {
  if (!c.allFinite() || c.minCoeff() < 0.0F || c.maxCoeff() > 1.0F)
    throw Error::inOptions(
        kLook, field,
        fmt::format("each component must be in [0, 1], got ({}, {}, {})", c.x(), c.y(), c.z()));
}

bool finitePose(const Pose& T) {
  return T.matrix().allFinite();
}

struct PartGl {
  kinematics::PsmLink link;
  bool shaft = false;
  render::GlMesh mesh;
};

struct EyeGl {
  Pose T_eye_left = Pose::Identity();
  camera::DistortionMaps maps;
  Eigen::Matrix4f projection;
  render::GlTexture colour;
  render::GlTexture ids;
  render::GlRenderbuffer depth;
  render::GlFramebuffer fbo;
};

/// Material uniforms of one draw.
struct Material {
  Eigen::Vector3f albedo;
  double specular = 0.0;
  double shininess = 1.0;
  bool textured = false;
};

/// Restores the caller's framebuffers, viewport and the capabilities render() changes.
class GlStateGuard {
 public:
  GlStateGuard() {
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw_fbo_);
    glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_fbo_);
    glGetIntegerv(GL_VIEWPORT, viewport_);
    depth_ = glIsEnabled(GL_DEPTH_TEST);
    blend_ = glIsEnabled(GL_BLEND);
    scissor_ = glIsEnabled(GL_SCISSOR_TEST);
  }
  ~GlStateGuard() {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(draw_fbo_));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(read_fbo_));
    glViewport(viewport_[0], viewport_[1], viewport_[2], viewport_[3]);
    setEnabled(GL_DEPTH_TEST, depth_);
    setEnabled(GL_BLEND, blend_);
    setEnabled(GL_SCISSOR_TEST, scissor_);
  }
  GlStateGuard(const GlStateGuard&) = delete;
  GlStateGuard& operator=(const GlStateGuard&) = delete;

 private:
  static void setEnabled(GLenum cap, GLboolean on) {
    if (on == GL_TRUE) {
      glEnable(cap);
    } else {
      glDisable(cap);
    }
  }
  GLint draw_fbo_ = 0;
  GLint read_fbo_ = 0;
  GLint viewport_[4] = {0, 0, 0, 0};
  GLboolean depth_ = GL_FALSE;
  GLboolean blend_ = GL_FALSE;
  GLboolean scissor_ = GL_FALSE;
};

cv::Mat readAttachment(GLenum attachment, int width, int height, GLenum format, int type) {
  cv::Mat out(height, width, type);
  glReadBuffer(attachment);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, format, GL_UNSIGNED_BYTE, out.data);
  return out;
}

std::optional<render::GlMesh> optionalMesh(const render::Mesh& mesh, const std::string& name) {
  if (mesh.empty()) return std::nullopt;
  return render::GlMesh(mesh, name);
}

}  // namespace

void EndoscopeLookOptions::validate() const {
  requireRange(light_intensity, 0.0, 100.0, "light_intensity");
  requireFinitePositive(light_falloff_m, "light_falloff_m");
  requireRange(light_cone_exponent, 0.0, 1000.0, "light_cone_exponent");
  requireRange(ambient, 0.0, 1.0, "ambient");
  if (!light_colour.allFinite() || (light_colour.array() < 0.0F).any() ||
      (light_colour.array() > 10.0F).any())
    throw Error::inOptions(kLook, "light_colour", "each component must be in [0, 10]");
  requireColour(shaft_colour, "shaft_colour");
  requireColour(metal_colour, "metal_colour");
  requireColour(board_colour, "board_colour");
  requireColour(peg_colour, "peg_colour");
  requireColour(ring_colour, "ring_colour");
  requireColour(tissue_colour, "tissue_colour");
  requireColour(vein_colour, "vein_colour");
  requireRange(metal_specular, 0.0, 10.0, "metal_specular");
  requireRange(shaft_specular, 0.0, 10.0, "shaft_specular");
  requireRange(scene_specular, 0.0, 10.0, "scene_specular");
  requireRange(tissue_specular, 0.0, 10.0, "tissue_specular");
  requireRange(metal_shininess, 1.0, 10000.0, "metal_shininess");
  requireRange(shaft_shininess, 1.0, 10000.0, "shaft_shininess");
  requireRange(scene_shininess, 1.0, 10000.0, "scene_shininess");
  requireRange(tissue_shininess, 1.0, 10000.0, "tissue_shininess");
  requireRange(tissue_depth_m, 0.0, 10.0, "tissue_depth_m");
  requireFinitePositive(tissue_size_m, "tissue_size_m");
  requireRange(tissue_mottle, 0.0, 1.0, "tissue_mottle");
  requireRange(tissue_pale_patches, 0.0, 1.0, "tissue_pale_patches");
  if (tissue_texture_px < 16 || tissue_texture_px > 4096)
    throw Error::inOptions(kLook, "tissue_texture_px",
                           fmt::format("must be in [16, 4096], got {}", tissue_texture_px));
  if (tissue_veins < 0 || tissue_veins > 10000)
    throw Error::inOptions(kLook, "tissue_veins",
                           fmt::format("must be in [0, 10000], got {}", tissue_veins));
  requireRange(blur_sigma_px, 0.0, 50.0, "blur_sigma_px");
  requireRange(vignetting, 0.0, 1.0, "vignetting");
  requireRange(noise_sigma, 0.0, 255.0, "noise_sigma");
  requireFinitePositive(near_m, "near_m");
  if (!std::isfinite(far_m) || far_m <= near_m)
    throw Error::inOptions(kLook, "far_m",
                           fmt::format("must be finite and > near_m ({}), got {}", near_m, far_m));
  if (canvas_margin_px < 0 || canvas_margin_px > 1000)
    throw Error::inOptions(kLook, "canvas_margin_px",
                           fmt::format("must be in [0, 1000], got {}", canvas_margin_px));
}

struct EndoscopeRenderer::Impl {
  EndoscopeLookOptions look;
  std::vector<std::vector<PartGl>> tools;
  std::optional<render::GlMesh> board;
  std::optional<render::GlMesh> peg;
  std::optional<render::GlMesh> ring;
  std::optional<render::GlMesh> occluder;
  std::optional<render::GlMesh> fold;
  std::optional<render::GlMesh> tissue;
  cv::Mat tissue_bgr;
  render::GlTexture tissue_texture;
  render::GlProgram program;
  std::vector<EyeGl> eyes;
  geometry::Vec3 p_light_left = geometry::Vec3::Zero();

  void init(const std::vector<camera::CameraModel>& cameras, const std::vector<Pose>& T_eye_left,
            const std::vector<std::vector<render::ToolPartMesh>>& tool_meshes,
            const SceneMeshes& scene, const EndoscopeLookOptions& options) {
    options.validate();
    look = options;
    if (tool_meshes.size() > kMaxTools)
      throw Error(fmt::format("EndoscopeRenderer: at most {} tools, got {}", kMaxTools,
                              tool_meshes.size()));
    for (std::size_t t = 0; t < tool_meshes.size(); ++t) {
      std::vector<PartGl> parts;
      for (const render::ToolPartMesh& part : tool_meshes[t]) {
        // GlMesh rejects an empty or malformed mesh with an Error carrying this name.
        parts.push_back(PartGl{
            part.link, part.name == "shaft",
            render::GlMesh(part.mesh_link,
                           fmt::format("EndoscopeRenderer tool {} part '{}'", t, part.name))});
      }
      tools.push_back(std::move(parts));
    }
    board = optionalMesh(scene.board, "EndoscopeRenderer board");
    peg = optionalMesh(scene.peg, "EndoscopeRenderer peg");
    ring = optionalMesh(scene.ring, "EndoscopeRenderer ring");
    occluder = optionalMesh(scene.occluder, "EndoscopeRenderer occluder");
    fold = optionalMesh(scene.fold, "EndoscopeRenderer tissue fold");
    tissue.emplace(render::rectangleMesh(look.tissue_size_m, look.tissue_size_m),
                   "EndoscopeRenderer tissue");

    tissue_bgr = makeTissueTexture(look);
    tissue_texture =
        render::GlTexture::create2d(tissue_bgr.cols, tissue_bgr.rows, GL_RGBA8, GL_LINEAR);
    tissue_texture.bind(0);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, tissue_bgr.cols, tissue_bgr.rows, GL_BGR,
                    GL_UNSIGNED_BYTE, tissue_bgr.data);
    render::checkGl("EndoscopeRenderer tissue texture");

    program =
        render::GlProgram::build(shaders::kEndoscopeVert, shaders::kEndoscopeFrag, "sim endoscope");
    for (std::size_t i = 0; i < cameras.size(); ++i) {
      const camera::CameraModel& cam = cameras[i];
      EyeGl eye;
      eye.T_eye_left = T_eye_left[i];
      eye.maps = camera::computeDistortionMaps(
          cam, camera::pinholeCanvasCovering(cam, look.canvas_margin_px));
      const camera::PinholeCanvas& canvas = eye.maps.canvas;
      eye.projection = render::glProjectionFromVisionIntrinsics(
          canvas.K, canvas.width, canvas.height, look.near_m, look.far_m);
      eye.colour = render::GlTexture::create2d(canvas.width, canvas.height, GL_RGBA8, GL_NEAREST);
      eye.ids = render::GlTexture::create2d(canvas.width, canvas.height, GL_R8, GL_NEAREST);
      eye.depth = render::GlRenderbuffer::create(canvas.width, canvas.height, GL_DEPTH_COMPONENT24);
      eye.fbo = render::GlFramebuffer::create();
      eye.fbo.attachTexture(GL_COLOR_ATTACHMENT0, eye.colour);
      eye.fbo.attachTexture(GL_COLOR_ATTACHMENT1, eye.ids);
      eye.fbo.attachRenderbuffer(GL_DEPTH_ATTACHMENT, eye.depth);
      const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
      glDrawBuffers(2, buffers);
      eye.fbo.requireComplete("EndoscopeRenderer canvas");
      eyes.push_back(std::move(eye));
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    render::checkGl("EndoscopeRenderer targets");
    // The light sits at the endoscope tip, between the lenses: halfway between the optical
    // centres (the left centre for a mono camera).
    if (T_eye_left.size() > 1) p_light_left = 0.5 * T_eye_left[1].inverse().translation();
  }

  void draw(const render::GlMesh& mesh, const Eigen::Matrix4f& view, const Pose& T_left_object,
            const Material& m, float id) const {
    const Eigen::Matrix4f model_view = view * T_left_object.matrix().cast<float>();
    program.set("u_model_view", model_view);
    program.set("u_albedo", m.albedo);
    program.set("u_specular", static_cast<float>(m.specular));
    program.set("u_shininess", static_cast<float>(m.shininess));
    program.set("u_textured", m.textured ? 1 : 0);
    program.set("u_id", id);
    mesh.draw();
  }

  cv::Mat finishImage(cv::Mat pinhole, const EyeGl& eye, std::uint64_t frame,
                      std::size_t eye_index) const {
    cv::Mat image = camera::applyDistortionMaps(pinhole, eye.maps, cv::INTER_LINEAR);
    applyBlur(image, look.blur_sigma_px);
    applyVignetting(image, look.vignetting);
    addGaussianNoise(image, look.noise_sigma, mixSeed(look.seed, frame, eye_index));
    return image;
  }

  /// Which tools `scene` draws, checked once for both eyes.
  [[nodiscard]] std::vector<ToolRenderStatus> toolStatus(const SceneState& scene) const {
    std::vector<ToolRenderStatus> status(tools.size(), ToolRenderStatus::kNotVisible);
    for (std::size_t t = 0; t < tools.size() && t < scene.tools.size(); ++t) {
      const ToolSceneState& s = scene.tools[t];
      if (!s.visible) continue;
      bool finite = finitePose(s.T_cam_base);
      for (const PartGl& part : tools[t])
        finite = finite && finitePose(s.fk.link(part.link));
      status[t] = finite ? ToolRenderStatus::kDrawn : ToolRenderStatus::kInvalidPose;
    }
    return status;
  }

  /// Draws `scene` into the eye's canvas (colour, and the tools' ids when asked).
  void drawEye(const EyeGl& eye, const SceneState& scene,
               const std::vector<ToolRenderStatus>& tool_status, bool want_silhouettes) const {
    const bool board_ok = finitePose(scene.T_cam_board);
    const int w = eye.maps.canvas.width;
    const int h = eye.maps.canvas.height;
    eye.fbo.bind();
    // Without silhouettes the id target is left out: llvmpipe then neither clears nor writes it.
    const GLenum buffers[] = {GL_COLOR_ATTACHMENT0,
                              want_silhouettes ? GLenum{GL_COLOR_ATTACHMENT1} : GLenum{GL_NONE}};
    glDrawBuffers(2, buffers);
    glViewport(0, 0, w, h);
    const GLfloat clear_colour[] = {0.0F, 0.0F, 0.0F, 1.0F};
    const GLfloat clear_id[] = {0.0F, 0.0F, 0.0F, 0.0F};
    glClearBufferfv(GL_COLOR, 0, clear_colour);
    glClearBufferfv(GL_COLOR, 1, clear_id);
    glClear(GL_DEPTH_BUFFER_BIT);

    // The left camera frame is the world; the eye's view is its pose in it.
    const Eigen::Matrix4f view = render::glViewFromVisionPose(eye.T_eye_left);
    program.set("u_projection", eye.projection);
    const Eigen::Vector4f light_eye =
        view * Eigen::Vector4f(static_cast<float>(p_light_left.x()),
                               static_cast<float>(p_light_left.y()),
                               static_cast<float>(p_light_left.z()), 1.0F);
    program.set("u_light_eye", Eigen::Vector3f(light_eye.head<3>()));
    // The light looks along the left camera's optical axis (the endoscope's).
    const Eigen::Vector4f axis_eye = view * Eigen::Vector4f(0.0F, 0.0F, 1.0F, 0.0F);
    program.set("u_light_axis_eye", Eigen::Vector3f(axis_eye.head<3>().normalized()));

    // Nearest first (a flap, the tools, what lies on the board, the board, the tissue), so
    // that the depth test rejects hidden fragments before they are shaded: llvmpipe's
    // shading is most of a frame. The image is the same in any order (GL_LESS keeps the
    // nearest), but for exact depth ties.
    // A flap of tissue: the tissue's texture and sheen, and id 0, so that a tool loses the
    // pixels it covers from its true silhouette.
    if (occluder)
      for (const Pose& T : scene.T_cam_occluder)
        if (finitePose(T))
          draw(*occluder, view, T,
               {look.tissue_colour, look.tissue_specular, look.tissue_shininess, true}, 0.0F);
    // A fold of tissue over the board: the same, wherever a tool goes under it.
    if (fold)
      for (const Pose& T : scene.T_cam_fold)
        if (finitePose(T))
          draw(*fold, view, T,
               {look.tissue_colour, look.tissue_specular, look.tissue_shininess, true}, 0.0F);

    const Material shaft{look.shaft_colour, look.shaft_specular, look.shaft_shininess, false};
    const Material metal{look.metal_colour, look.metal_specular, look.metal_shininess, false};
    for (std::size_t t = 0; t < tools.size(); ++t) {
      if (tool_status[t] != ToolRenderStatus::kDrawn) continue;
      const ToolSceneState& s = scene.tools[t];
      const auto id = static_cast<float>(t + 1) / 255.0F;
      for (const PartGl& part : tools[t])
        draw(part.mesh, view, s.T_cam_base * s.fk.link(part.link), part.shaft ? shaft : metal, id);
    }
    const Material ring_material{look.ring_colour, look.scene_specular, look.scene_shininess,
                                 false};
    if (ring)
      for (const Pose& T : scene.T_cam_ring)
        if (finitePose(T)) draw(*ring, view, T, ring_material, 0.0F);
    const Material peg_material{look.peg_colour, look.scene_specular, look.scene_shininess, false};
    if (peg)
      for (const Pose& T : scene.T_cam_peg)
        if (finitePose(T)) draw(*peg, view, T, peg_material, 0.0F);
    if (board_ok) {
      Pose T_board_tissue = Pose::Identity();
      T_board_tissue.translation() = geometry::Vec3(0.0, 0.0, -look.tissue_depth_m);
      if (board)
        draw(*board, view, scene.T_cam_board,
             {look.board_colour, look.scene_specular, look.scene_shininess, false}, 0.0F);
      draw(*tissue, view, scene.T_cam_board * T_board_tissue,
           {look.tissue_colour, look.tissue_specular, look.tissue_shininess, true}, 0.0F);
    }
    render::checkGl("EndoscopeRenderer draw");
  }

  /// The tools' silhouettes of what the eye's canvas holds, distorted.
  [[nodiscard]] std::vector<cv::Mat> readMasks(const EyeGl& eye,
                                               const std::vector<ToolRenderStatus>& status) const {
    const cv::Mat ids_pinhole = readAttachment(GL_COLOR_ATTACHMENT1, eye.maps.canvas.width,
                                               eye.maps.canvas.height, GL_RED, CV_8UC1);
    // Nearest: an id is a label, never to be interpolated.
    const cv::Mat ids = camera::applyDistortionMaps(ids_pinhole, eye.maps, cv::INTER_NEAREST);
    std::vector<cv::Mat> masks(tools.size());
    for (std::size_t t = 0; t < tools.size(); ++t) {
      if (status[t] == ToolRenderStatus::kDrawn) {
        cv::compare(ids, cv::Scalar(static_cast<double>(t + 1)), masks[t], cv::CMP_EQ);
      } else {
        masks[t] = cv::Mat::zeros(ids.size(), CV_8UC1);
      }
    }
    return masks;
  }

  /// `exposure`: the scene at instants spread evenly over the sensor's exposure, in time order
  /// (one: an instantaneous exposure). The image is the mean of their renders, finished once;
  /// the silhouettes and tool_status are the middle instant's.
  SimFrame render(const std::vector<SceneState>& exposure, EndoscopeOutputs outputs) {
    const bool want_images = outputs != EndoscopeOutputs::kSilhouettes;
    const bool want_silhouettes = outputs != EndoscopeOutputs::kImages;
    const std::size_t mid = exposure.size() / 2;
    const SceneState& scene = exposure[mid];
    SimFrame frame;
    frame.frame_index = scene.frame_index;
    std::vector<std::vector<ToolRenderStatus>> status;
    for (const SceneState& instant : exposure)
      status.push_back(toolStatus(instant));
    frame.tool_status = status[mid];

    const GlStateGuard guard;
    glDisable(GL_BLEND);
    glDisable(GL_SCISSOR_TEST);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    program.use();
    program.set("u_light_intensity", static_cast<float>(look.light_intensity));
    program.set("u_light_falloff", static_cast<float>(look.light_falloff_m));
    program.set("u_light_cone", static_cast<float>(look.light_cone_exponent));
    program.set("u_ambient", static_cast<float>(look.ambient));
    program.set("u_light_colour", look.light_colour);
    program.set("u_texture", 0);
    program.set("u_texture_size", static_cast<float>(look.tissue_size_m));
    tissue_texture.bind(0);

    for (std::size_t e = 0; e < eyes.size(); ++e) {
      const EyeGl& eye = eyes[e];
      const int w = eye.maps.canvas.width;
      const int h = eye.maps.canvas.height;
      cv::Mat pinhole;  // the colour the sensor integrates, before the lens's distortion
      cv::Mat sum;
      std::vector<cv::Mat> masks;
      for (std::size_t k = 0; k < exposure.size(); ++k) {
        const bool ids_now = want_silhouettes && k == mid;
        if (!want_images && !ids_now) continue;
        drawEye(eye, exposure[k], status[k], ids_now);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, eye.fbo.id());
        if (want_images) {
          pinhole = readAttachment(GL_COLOR_ATTACHMENT0, w, h, GL_BGR, CV_8UC3);
          if (exposure.size() > 1) {
            if (sum.empty()) sum = cv::Mat::zeros(pinhole.size(), CV_32FC3);
            cv::accumulate(pinhole, sum);
          }
        }
        if (ids_now) masks = readMasks(eye, status[k]);
        render::checkGl("EndoscopeRenderer readback");
      }
      cv::Mat image;
      if (want_images) {
        if (exposure.size() > 1)
          sum.convertTo(pinhole, CV_8UC3, 1.0 / static_cast<double>(exposure.size()));
        image = finishImage(pinhole, eye, scene.frame_index, e);
      }
      if (e == 0) {
        frame.left = std::move(image);
        frame.tool_masks_left = std::move(masks);
      } else {
        frame.right = std::move(image);
        frame.tool_masks_right = std::move(masks);
      }
    }
    return frame;
  }
};

EndoscopeRenderer::EndoscopeRenderer(const camera::StereoRig& true_rig,
                                     const std::vector<std::vector<render::ToolPartMesh>>& tools,
                                     const SceneMeshes& scene, const EndoscopeLookOptions& look)
    : impl_(std::make_unique<Impl>()) {
  true_rig.validate();
  impl_->init({true_rig.left, true_rig.right}, {Pose::Identity(), true_rig.T_right_left}, tools,
              scene, look);
}

EndoscopeRenderer::EndoscopeRenderer(const camera::CameraModel& true_camera,
                                     const std::vector<std::vector<render::ToolPartMesh>>& tools,
                                     const SceneMeshes& scene, const EndoscopeLookOptions& look)
    : impl_(std::make_unique<Impl>()) {
  true_camera.validate();
  impl_->init({true_camera}, {Pose::Identity()}, tools, scene, look);
}

EndoscopeRenderer::~EndoscopeRenderer() = default;
EndoscopeRenderer::EndoscopeRenderer(EndoscopeRenderer&&) noexcept = default;
EndoscopeRenderer& EndoscopeRenderer::operator=(EndoscopeRenderer&&) noexcept = default;

SimFrame EndoscopeRenderer::render(const SceneState& scene, EndoscopeOutputs outputs) {
  return impl_->render({scene}, outputs);
}

SimFrame EndoscopeRenderer::renderExposure(const std::vector<SceneState>& exposure,
                                           EndoscopeOutputs outputs) {
  if (exposure.empty()) throw Error("EndoscopeRenderer::renderExposure: no instant given");
  return impl_->render(exposure, outputs);
}

std::size_t EndoscopeRenderer::toolCount() const {
  return impl_->tools.size();
}

bool EndoscopeRenderer::stereo() const {
  return impl_->eyes.size() == 2;
}

const EndoscopeLookOptions& EndoscopeRenderer::look() const {
  return impl_->look;
}

const cv::Mat& EndoscopeRenderer::tissueTexture() const {
  return impl_->tissue_bgr;
}

}  // namespace sarpd::sim
