#include <algorithm>
#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <string>
#include <utility>
#include <vector>

#include <sarpd/render/gl_context.hpp>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/render/gl_check.hpp>

#include "driver_pin.hpp"

namespace sarpd::render {

void GlContextOptions::validate() const {
  if (width <= 0) throw Error::inOptions("GlContextOptions", "width", "must be positive");
  if (height <= 0) throw Error::inOptions("GlContextOptions", "height", "must be positive");
  if (share_with != nullptr && kind != GlContextKind::kWindow)
    throw Error::inOptions("GlContextOptions", "share_with", "only a window context can share");
}

struct GlContext::Impl {
  GlContextOptions options;
  std::string platform;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  GLFWwindow* window = nullptr;
  GLuint fbo = 0;
  GLuint color_rb = 0;
  GLuint depth_rb = 0;
  std::vector<GlDebugMessage> messages;
  std::vector<int> keys;

  ~Impl() {
    if (context != EGL_NO_CONTEXT || window != nullptr) {
      makeCurrent();
      if (fbo != 0) glDeleteFramebuffers(1, &fbo);
      if (color_rb != 0) glDeleteRenderbuffers(1, &color_rb);
      if (depth_rb != 0) glDeleteRenderbuffers(1, &depth_rb);
    }
    if (display != EGL_NO_DISPLAY) {
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
      eglTerminate(display);
    }
    // GLFW itself stays initialised (glfwTerminate would destroy every other window too).
    if (window != nullptr) glfwDestroyWindow(window);
  }

  void makeCurrent() const {
    if (window != nullptr) {
      glfwMakeContextCurrent(window);
    } else if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
      throw Error("GlContext: eglMakeCurrent failed");
    }
  }

  // Tries one EGL display: initialise, choose a pbuffer-less config, make a 3.3 core context.
  bool tryEgl(EGLDisplay candidate, const std::string& name, std::string& tried) {
    if (candidate == EGL_NO_DISPLAY) {
      tried += name + ": no display; ";
      return false;
    }
    EGLint major = 0;
    EGLint minor = 0;
    if (!eglInitialize(candidate, &major, &minor)) {
      tried += name + ": eglInitialize failed; ";
      return false;
    }
    detail::pinDriversForLeakReports();  // ASan builds only: driver_pin.hpp
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                     EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!eglChooseConfig(candidate, config_attribs, &config, 1, &count) || count < 1) {
      // Surfaceless displays may offer no pbuffer config; a context without a config works
      // there (EGL_KHR_no_config_context).
      config = nullptr;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      tried += name + ": no desktop OpenGL API; ";
      eglTerminate(candidate);
      return false;
    }
    const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                      3,
                                      EGL_CONTEXT_MINOR_VERSION,
                                      3,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                      EGL_CONTEXT_OPENGL_DEBUG,
                                      options.debug ? EGL_TRUE : EGL_FALSE,
                                      EGL_NONE};
    EGLContext made = eglCreateContext(candidate, config, EGL_NO_CONTEXT, context_attribs);
    if (made == EGL_NO_CONTEXT) {
      tried += name + ": no GL 3.3 core context; ";
      eglTerminate(candidate);
      return false;
    }
    if (!eglMakeCurrent(candidate, EGL_NO_SURFACE, EGL_NO_SURFACE, made)) {
      tried += name + ": surfaceless eglMakeCurrent failed; ";
      eglDestroyContext(candidate, made);
      eglTerminate(candidate);
      return false;
    }
    display = candidate;
    context = made;
    platform = name;
    return true;
  }

  void createHeadless() {
    std::string tried;
    const bool client_ext = epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_EXT_platform_base");
    if (client_ext && epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless")) {
      if (tryEgl(
              eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
              "EGL surfaceless Mesa", tried))
        return;
    }
    if (client_ext && epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_EXT_device_enumeration")) {
      EGLDeviceEXT devices[8];
      EGLint n = 0;
      if (eglQueryDevicesEXT(8, devices, &n)) {
        for (EGLint i = 0; i < n; ++i) {
          if (tryEgl(eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr),
                     "EGL device", tried))
            return;
        }
      }
    }
    if (tryEgl(eglGetDisplay(EGL_DEFAULT_DISPLAY), "EGL default display", tried)) return;
    throw Error("GlContext: no headless OpenGL 3.3 core context (" + tried + ")");
  }

  /// The monitor options.monitor names (an index or a name), nullptr for none named.
  [[nodiscard]] GLFWmonitor* chosenMonitor() const {
    if (options.monitor.empty()) return nullptr;
    int count = 0;
    GLFWmonitor** monitors = glfwGetMonitors(&count);
    const bool index = std::all_of(options.monitor.begin(), options.monitor.end(),
                                   [](char c) { return c >= '0' && c <= '9'; });
    std::string known;
    for (int i = 0; i < count; ++i) {
      const char* name = glfwGetMonitorName(monitors[i]);
      const std::string n = name != nullptr ? name : "";
      if (index ? std::to_string(i) == options.monitor : n == options.monitor) return monitors[i];
      const GLFWvidmode* mode = glfwGetVideoMode(monitors[i]);
      known += fmt::format("{}{} '{}' {}x{}", i == 0 ? "" : ", ", i, n,
                           mode != nullptr ? mode->width : 0, mode != nullptr ? mode->height : 0);
    }
    throw Error::inOptions("GlContextOptions", "monitor",
                           fmt::format("no monitor '{}'; the monitors are: {}", options.monitor,
                                       count == 0 ? std::string("none") : known));
  }

  void createWindow() {
    if (glfwInit() != GLFW_TRUE) {
      const char* description = nullptr;
      glfwGetError(&description);
      throw Error(std::string("GlContext: glfwInit failed: ") +
                  (description != nullptr ? description : "no display?"));
    }
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, options.debug ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
    GLFWwindow* share = nullptr;
    if (options.share_with != nullptr) {
      share = options.share_with->impl_->window;
      if (share == nullptr)
        throw Error::inOptions("GlContextOptions", "share_with",
                               "must be a window context (GLFW cannot share with EGL headless)");
    }
    GLFWmonitor* monitor = chosenMonitor();
    if (options.fullscreen) {
      if (monitor == nullptr) monitor = glfwGetPrimaryMonitor();
      if (monitor == nullptr) throw Error("GlContext: full screen, but GLFW finds no monitor");
      const GLFWvidmode* mode = glfwGetVideoMode(monitor);
      window = glfwCreateWindow(mode->width, mode->height, options.title.c_str(), monitor, share);
    } else {
      window =
          glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, share);
      if (window != nullptr && monitor != nullptr) {
        int x = 0;
        int y = 0;
        glfwGetMonitorPos(monitor, &x, &y);
        glfwSetWindowPos(window, x + 32, y + 32);
      }
    }
    if (window == nullptr) {
      const char* description = nullptr;
      glfwGetError(&description);
      throw Error(std::string("GlContext: glfwCreateWindow failed: ") +
                  (description != nullptr ? description : "unknown reason"));
    }
    glfwSetWindowUserPointer(window, this);
    glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int) {
      if (action == GLFW_PRESS) {
        static_cast<Impl*>(glfwGetWindowUserPointer(w))->keys.push_back(key);
      }
    });
    glfwMakeContextCurrent(window);
    glfwSwapInterval(options.vsync ? 1 : 0);
    platform = "GLFW";
  }

  void createOffscreenTarget() {
    glGenFramebuffers(1, &fbo);
    glGenRenderbuffers(1, &color_rb);
    glGenRenderbuffers(1, &depth_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, color_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, options.width, options.height);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, options.width, options.height);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw Error("GlContext: the offscreen framebuffer is incomplete");
    }
    glViewport(0, 0, options.width, options.height);
    checkGl("GlContext offscreen framebuffer");
  }

  static void GLAPIENTRY onDebug(GLenum, GLenum type, GLuint, GLenum severity, GLsizei length,
                                 const GLchar* message, const void* user) {
    auto* self = static_cast<Impl*>(const_cast<void*>(user));
    self->messages.push_back(
        {type, severity,
         length >= 0 ? std::string(message, static_cast<std::size_t>(length)) : message});
  }

  void enableDebug() {
    if (!options.debug || !epoxy_has_gl_extension("GL_KHR_debug")) return;
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(&Impl::onDebug, this);
    checkGl("glDebugMessageCallback");
  }
};

GlContext::GlContext(const GlContextOptions& options) : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->options = options;
  if (options.kind == GlContextKind::kHeadless) {
    impl_->createHeadless();
    impl_->createOffscreenTarget();
  } else {
    impl_->createWindow();
  }
  impl_->enableDebug();
  glBindFramebuffer(GL_FRAMEBUFFER, impl_->fbo);
  checkGl("GlContext creation");
}

GlContext::~GlContext() = default;
GlContext::GlContext(GlContext&&) noexcept = default;
GlContext& GlContext::operator=(GlContext&&) noexcept = default;

void GlContext::makeCurrent() {
  impl_->makeCurrent();
}
GlContextKind GlContext::kind() const {
  return impl_->options.kind;
}
int GlContext::width() const {
  return impl_->options.width;
}
int GlContext::height() const {
  return impl_->options.height;
}
std::string GlContext::platform() const {
  return impl_->platform;
}
unsigned int GlContext::defaultFramebuffer() const {
  return impl_->fbo;
}

std::string GlContext::renderer() const {
  const auto* text = glGetString(GL_RENDERER);
  return text != nullptr ? reinterpret_cast<const char*>(text) : "";
}

const std::vector<GlDebugMessage>& GlContext::debugMessages() const {
  return impl_->messages;
}
void GlContext::clearDebugMessages() {
  impl_->messages.clear();
}

void GlContext::swapBuffers() {
  if (impl_->window != nullptr) glfwSwapBuffers(impl_->window);
}
void GlContext::pollEvents() {
  if (impl_->window != nullptr) glfwPollEvents();
}
bool GlContext::shouldClose() const {
  return impl_->window != nullptr && glfwWindowShouldClose(impl_->window) == GLFW_TRUE;
}
void* GlContext::nativeWindow() const {
  return impl_->window;
}

std::vector<int> GlContext::takeKeyPresses() {
  return std::exchange(impl_->keys, {});
}

}  // namespace sarpd::render
