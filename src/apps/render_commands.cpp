// `sarpd bench render`: frame rate and latency of the stereo AR compositor against a bare
// upload-and-draw of the same images.

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/kinematics/tool_placement.hpp>
#include <sarpd/render/gl_context.hpp>
#include <sarpd/render/stereo_ar_renderer.hpp>
#include <sarpd/render/tool_mesh.hpp>

#include "commands.hpp"

namespace sarpd::apps {

namespace {

using geometry::Pose;
using geometry::Vec3;

struct BenchRenderArgs {
  std::string size = "1920x1080";
  int frames = 200;
  int warmup = 10;
  std::string calibration = davinciCalibrationFile();
  double canvas_scale = 1.0;
  std::string distortion = "vertex-warp";
  bool occluder_depth = false;
  bool json = false;
};

struct Timing {
  double fps = 0.0;
  double latency_ms = 0.0;
};

/// Times `a` and `b` frame by frame, alternating, so that a change of machine load (other
/// processes on the same cores) moves both alike and the ratio stays meaningful.
template <typename FrameA, typename FrameB>
std::pair<Timing, Timing> timeAlternating(int warmup, int frames, FrameA&& a, FrameB&& b) {
  for (int i = 0; i < warmup; ++i) {
    a(i);
    render::StereoArRenderer::finish();
    b(i);
    render::StereoArRenderer::finish();
  }
  double total_a = 0.0;
  double total_b = 0.0;
  const auto timed = [](auto&& frame, int i) {
    // A frame "arrives" here; it is displayed when the GPU has finished drawing it.
    const auto t0 = std::chrono::steady_clock::now();
    frame(i);
    render::StereoArRenderer::finish();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  for (int i = 0; i < frames; ++i) {
    total_a += timed(a, i);
    total_b += timed(b, i);
  }
  return {Timing{frames / total_a, 1e3 * total_a / frames},
          Timing{frames / total_b, 1e3 * total_b / frames}};
}

void benchRender(const BenchRenderArgs& args) {
  if (args.frames < 1) throw Error("--frames: must be at least 1");
  if (args.warmup < 0) throw Error("--warmup: must be >= 0");
  const cv::Size size = parseSize(args.size, "--size");
  camera::StereoRig rig = camera::readOpenCvStereoCalibration(args.calibration, 1e-3);
  const bool native = rig.left.width == size.width && rig.left.height == size.height;
  rig = rig.resampled(size.width, size.height);

  render::GlContext context({.width = 2 * size.width, .height = size.height});
  render::StereoArRendererOptions options;
  options.canvas_scale = args.canvas_scale;
  if (args.distortion == "vertex-warp") {
    options.distortion = render::DistortionMethod::kVertexWarp;
  } else if (args.distortion == "map-composite") {
    options.distortion = render::DistortionMethod::kMapComposite;
  } else {
    throw Error("--distortion: expected vertex-warp or map-composite, got '" + args.distortion +
                "'");
  }
  render::StereoArRenderer renderer(rig, options);

  const kinematics::Psm psm(kinematics::builtinArm("PSM-Classic"),
                            kinematics::builtinTool("LND400006"));
  const std::vector<render::ToolPartMesh> parts = render::buildToolMeshes(psm.tool().geometry);
  renderer.addTool(parts);
  renderer.addTool(parts);
  const std::vector<double> q1{0.1, -0.1, 0.12, 0.3, 0.4, -0.3};
  const std::vector<double> q2{-0.1, 0.1, 0.12, -0.5, -0.3, 0.4};
  std::vector<render::ToolFrameInput> tools(2);
  tools[0].fk = psm.fk(q1, 0.6);
  tools[0].T_cam_base = kinematics::cameraFromBasePlacingWrist(
      tools[0].fk, Vec3(0.018, 0.006, 0.12), Vec3(0.5, -0.45, 0.75));
  tools[0].colour_rgb = {0.85F, 0.85F, 0.9F};
  tools[1].fk = psm.fk(q2, 0.3);
  tools[1].T_cam_base = kinematics::cameraFromBasePlacingWrist(
      tools[1].fk, Vec3(-0.02, 0.008, 0.125), Vec3(-0.5, -0.4, 0.75));
  tools[1].colour_rgb = {0.6F, 0.8F, 1.0F};
  for (auto& t : tools) {
    t.alpha = 0.6F;
    t.outline = true;
  }

  // Two different image pairs, alternated, so no frame reuses the last upload.
  std::vector<cv::Mat> images(4, cv::Mat(size, CV_8UC3));
  cv::RNG rng(7);
  for (auto& image : images) {
    image = cv::Mat(size, CV_8UC3);
    rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  }
  const auto upload = [&](int i) {
    const auto k = static_cast<std::size_t>(2 * (i % 2));
    renderer.setImages(images[k], images[k + 1]);
  };

  // The display: both eyes side by side in a window-like framebuffer (rows bottom-up, so the
  // present is a flipped draw, as a real window needs).
  render::GlContext& screen = context;
  const auto display = [&] {
    renderer.present(render::OutputLayout::kSideBySide, screen.defaultFramebuffer(), 2 * size.width,
                     size.height, true);
  };
  long long pixels = 0;
  const auto [passthrough, ar] = timeAlternating(
      args.warmup, args.frames,
      [&](int i) {
        upload(i);
        renderer.render({});
        display();
      },
      [&](int i) {
        upload(i);
        const render::FrameReport report = renderer.render(tools);
        pixels = report.composited_pixels;
        display();
        for (const auto status : report.tools) {
          if (status != render::ToolStatus::kDrawn)
            throw Error("bench render: a tool was not drawn");
        }
      });

  nlohmann::json out;
  if (args.occluder_depth) {
    // Issue 31's occluded overlay: the same AR frames with a depth to test against (tissue 5 cm
    // away over the left half of the left image, at half size as the console's), uploaded each
    // frame as the console does, alternated with the frames without it.
    cv::Mat z(size.height / 2, size.width / 2, CV_32FC1, cv::Scalar(0.0));
    z.colRange(0, z.cols / 2).setTo(0.05);
    const auto [plain, occluded] = timeAlternating(
        args.warmup, args.frames,
        [&](int i) {
          upload(i);
          renderer.setOccluderDepth({});
          (void)renderer.render(tools);
          display();
        },
        [&](int i) {
          upload(i);
          renderer.setOccluderDepth({.z_left_m = z});
          (void)renderer.render(tools);
          display();
        });
    out["occluder_plain_ar_fps"] = plain.fps;
    out["occluder_ar_fps"] = occluded.fps;
    out["occluder_ratio"] = plain.fps / occluded.fps;
    renderer.setOccluderDepth({});
  }
  out["passthrough_fps"] = passthrough.fps;
  out["ar_fps"] = ar.fps;
  out["ratio"] = passthrough.fps / ar.fps;
  out["passthrough_latency_ms"] = passthrough.latency_ms;
  out["ar_latency_ms"] = ar.latency_ms;
  out["gl_renderer"] = context.renderer();
  out["gl_platform"] = context.platform();
  out["size"] = fmt::format("{}x{}", size.width, size.height);
  out["frames"] = args.frames;
  out["canvas_scale"] = args.canvas_scale;
  out["distortion"] = std::string(render::distortionMethodName(options.distortion));
  out["composited_fraction"] =
      static_cast<double>(pixels) / (2.0 * static_cast<double>(size.area()));
  out["calibration"] = native ? "recorded da Vinci rig"
                              : "recorded da Vinci rig (720x576) scaled to the requested size";
  if (args.json) {
    std::cout << out.dump() << '\n';
  } else {
    std::cout << out.dump(2) << '\n';
  }
}

}  // namespace

cv::Size parseSize(const std::string& text, const std::string& option) {
  int w = 0;
  int h = 0;
  char x = 0;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x' || w <= 0 ||
      h <= 0) {
    throw Error(option + ": expected WIDTHxHEIGHT, e.g. 1920x1080, got '" + text + "'");
  }
  return {w, h};
}

void addRenderCommands(CLI::App& app) {
  CLI::App* bench =
      app.get_subcommands([](CLI::App* s) { return s->get_name() == "bench"; }).empty()
          ? app.add_subcommand("bench", "benchmarks")
          : app.get_subcommand("bench");
  bench->require_subcommand(1);
  auto args = std::make_shared<BenchRenderArgs>();
  CLI::App* sub = bench->add_subcommand(
      "render", "stereo AR compositor frame rate against a plain image pass-through (headless)");
  sub->add_option("--size", args->size, "per-eye image size WIDTHxHEIGHT")->capture_default_str();
  sub->add_option("--frames", args->frames, "timed frames per mode")->capture_default_str();
  sub->add_option("--warmup", args->warmup, "untimed frames first")->capture_default_str();
  sub->add_option("--calibration", args->calibration,
                  "OpenCV stereo calibration, T in mm (default: the recorded da Vinci rig)");
  sub->add_option("--canvas-scale", args->canvas_scale,
                  "map composite: pinhole pass resolution relative to the display")
      ->capture_default_str();
  sub->add_option("--distortion", args->distortion,
                  "vertex-warp or map-composite (the paper's pinhole pass + map)")
      ->capture_default_str();
  sub->add_flag("--occluder-depth", args->occluder_depth,
                "also time the AR frames with a tissue depth to fade the tools behind "
                "(docs/tissue.md), against the same frames without");
  sub->add_flag("--json", args->json, "print one JSON object on one line");
  sub->callback([args] { benchRender(*args); });
}

}  // namespace sarpd::apps
