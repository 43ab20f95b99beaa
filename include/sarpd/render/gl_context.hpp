#pragma once

// An OpenGL 3.3 core context, headless (EGL, no window system) or in a GLFW window.
//
// THREADING: a GL context belongs to one thread. Create a GlContext, make it current and use every
// GL object made with it on the same thread; do not share one across threads. Each headless
// context draws into its own offscreen framebuffer (defaultFramebuffer()), sized at creation.

#include <memory>
#include <string>
#include <vector>

namespace sarpd::render {

enum class GlContextKind {
  kHeadless,  ///< EGL: surfaceless Mesa, else the EGL device platform (NVIDIA), else the default
  kWindow,    ///< a GLFW window (visible or hidden)
};

class GlContext;

struct GlContextOptions {
  GlContextKind kind = GlContextKind::kHeadless;
  int width = 640;  ///< the offscreen target's or the window's size, pixels
  int height = 480;
  std::string title = "sarpd";  ///< window only
  bool visible = true;          ///< window only: false gives a hidden window
  bool vsync = false;           ///< window only: swap interval 1
  /// Window only: the monitor to put the window on, by index ("0", "1", ... in GLFW's order,
  /// the primary first) or by the name GLFW reports ("DP-1", ...); empty: wherever the window
  /// system puts it. An unknown one is a sarpd::Error that lists the monitors.
  std::string monitor{};
  /// Window only: full screen on `monitor` (the primary when empty), at its current video mode.
  bool fullscreen = false;
  /// Window only: a window context whose objects (textures, buffers, programs) this one shares,
  /// e.g. a second display of the same renderer (display_window.hpp). Must outlive this context.
  const GlContext* share_with = nullptr;
  /// KHR_debug output recorded in debugMessages(); on by default in debug builds only.
#ifdef NDEBUG
  bool debug = false;
#else
  bool debug = true;
#endif
  /// Throws sarpd::Error naming the field (size not positive).
  void validate() const;
};

/// One message from the driver's KHR_debug output.
struct GlDebugMessage {
  unsigned int type = 0;
  unsigned int severity = 0;
  std::string text;
};

class GlContext {
 public:
  /// Creates the context and makes it current on the calling thread; throws sarpd::Error when no
  /// GL 3.3 core context can be had (the message lists what was tried).
  explicit GlContext(const GlContextOptions& options = {});
  ~GlContext();
  GlContext(GlContext&&) noexcept;
  GlContext& operator=(GlContext&&) noexcept;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  void makeCurrent();
  [[nodiscard]] GlContextKind kind() const;
  [[nodiscard]] int width() const;
  [[nodiscard]] int height() const;
  /// GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  [[nodiscard]] std::string renderer() const;
  /// How the context was made: "EGL surfaceless Mesa", "EGL device", "EGL default display", "GLFW".
  [[nodiscard]] std::string platform() const;
  /// The framebuffer that stands for the screen: the offscreen FBO (headless) or 0 (window).
  [[nodiscard]] unsigned int defaultFramebuffer() const;

  /// KHR_debug messages recorded so far (empty unless options.debug and the driver has KHR_debug).
  [[nodiscard]] const std::vector<GlDebugMessage>& debugMessages() const;
  void clearDebugMessages();

  // Window only (no-ops or false for a headless context).
  void swapBuffers();
  void pollEvents();
  [[nodiscard]] bool shouldClose() const;
  /// The GLFWwindow* of a window context, nullptr for a headless one: for code that needs GLFW
  /// itself (a GUI's backend, the mouse and gamepads). This class keeps owning it.
  [[nodiscard]] void* nativeWindow() const;
  /// Keys pressed since the last call (GLFW key codes), e.g. GLFW_KEY_ESCAPE = 256.
  [[nodiscard]] std::vector<int> takeKeyPresses();

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace sarpd::render
