#pragma once

// Another window showing a StereoArRenderer's output: the console's two displays (one eye each)
// or a second monitor. The renderer draws in its own GLFW window context; a DisplayWindow is a
// window whose context shares that context's objects, so it reads the renderer's output
// textures directly, with no readback. What GL does not share between contexts (framebuffer
// objects) it keeps for itself.
//
// Needs the renderer's context to be a window (GlContextKind::kWindow, e.g. hidden): GLFW cannot
// share with the EGL headless context. Same threading rule as every GL object.

#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include <sarpd/render/gl_context.hpp>
#include <sarpd/render/gl_objects.hpp>
#include <sarpd/render/stereo_ar_renderer.hpp>

namespace sarpd::render {

struct DisplayWindowOptions {
  int width = 1280;  ///< the window's size; the eye is scaled to it (linear filtering)
  int height = 720;
  std::string title = "sarpd display";
  bool visible = true;
  bool vsync = false;
  /// The monitor to show it on (GlContextOptions::monitor: an index or a name; empty: any) and
  /// whether it fills it.
  std::string monitor{};
  bool fullscreen = false;
  /// What it shows: kLeftOnly, kRightOnly or kSideBySide (kAnaglyph needs the renderer's own
  /// context: StereoArRenderer::present).
  OutputLayout layout = OutputLayout::kLeftOnly;
  /// sarpd::Error naming the field.
  void validate() const;
};

class DisplayWindow {
 public:
  /// Opens the window, sharing `main`'s objects (main must be a window context), and makes
  /// `main` current again. Throws sarpd::Error for bad options or when no window can be made.
  DisplayWindow(GlContext& main, const DisplayWindowOptions& options);
  /// Deletes its framebuffer object in its own context, closes the window, makes `main` current.
  ~DisplayWindow();
  DisplayWindow(const DisplayWindow&) = delete;
  DisplayWindow& operator=(const DisplayWindow&) = delete;
  DisplayWindow(DisplayWindow&&) = delete;
  DisplayWindow& operator=(DisplayWindow&&) = delete;

  /// Shows the renderer's last frame: waits (on the GPU) for main's drawing to finish, draws into
  /// this window, swaps, and makes `main` current again. The renderer must belong to `main`.
  void show(const StereoArRenderer& renderer);

  /// show(), also returning the frame shown (CV_8UC3 BGR, rows top-down): for tests and
  /// screenshots.
  [[nodiscard]] cv::Mat showAndCapture(const StereoArRenderer& renderer);

  [[nodiscard]] GlContext& context() { return *window_; }
  [[nodiscard]] const DisplayWindowOptions& options() const { return options_; }

 private:
  /// Everything of show() but the swap; leaves this window's context current.
  void draw(const StereoArRenderer& renderer);

  GlContext* main_;
  DisplayWindowOptions options_;
  /// Optional only so the destructor can close it before making `main` current again (a
  /// GlContext leaves no context current when it goes).
  std::optional<GlContext> window_;
  GlFramebuffer read_fbo_;  // created in window_'s context
};

}  // namespace sarpd::render
