// DisplayWindow (display_window.hpp): another window reading the renderer's shared textures.

#include <epoxy/gl.h>

#include <sarpd/common/error.hpp>
#include <sarpd/render/display_window.hpp>
#include <sarpd/render/gl_check.hpp>

namespace sarpd::render {

void DisplayWindowOptions::validate() const {
  if (width <= 0) throw Error::inOptions("DisplayWindowOptions", "width", "must be positive");
  if (height <= 0) throw Error::inOptions("DisplayWindowOptions", "height", "must be positive");
  if (layout == OutputLayout::kAnaglyph)
    throw Error::inOptions("DisplayWindowOptions", "layout",
                           "anaglyph needs the renderer's own context (StereoArRenderer::present)");
}

namespace {
GlContextOptions windowOptions(const GlContext& main, const DisplayWindowOptions& options) {
  options.validate();
  GlContextOptions out;
  out.kind = GlContextKind::kWindow;
  out.width = options.width;
  out.height = options.height;
  out.title = options.title;
  out.visible = options.visible;
  out.vsync = options.vsync;
  out.monitor = options.monitor;
  out.fullscreen = options.fullscreen;
  out.share_with = &main;
  return out;
}
}  // namespace

DisplayWindow::DisplayWindow(GlContext& main, const DisplayWindowOptions& options)
    : main_(&main), options_(options), window_(std::in_place, windowOptions(main, options)) {
  // window_ is current now: its own framebuffer object, then back to the renderer's context.
  read_fbo_ = GlFramebuffer::create();
  checkGl("DisplayWindow");
  main_->makeCurrent();
}

DisplayWindow::~DisplayWindow() {
  window_->makeCurrent();
  read_fbo_.reset();  // a framebuffer name belongs to the context that made it
  window_.reset();
  main_->makeCurrent();
}

void DisplayWindow::draw(const StereoArRenderer& renderer) {
  // Textures drawn in one context are safe to read in another once a fence placed after the
  // drawing has been reached: wait for it on the GPU, not here.
  GLsync done = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  glFlush();
  window_->makeCurrent();
  glWaitSync(done, 0, GL_TIMEOUT_IGNORED);
  glDeleteSync(done);
  const int w = renderer.width();
  const int h = renderer.height();
  const bool both = options_.layout == OutputLayout::kSideBySide;
  const int eyes = both ? 2 : 1;
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glViewport(0, 0, window_->width(), window_->height());
  glClearColor(0.0F, 0.0F, 0.0F, 1.0F);
  glClear(GL_COLOR_BUFFER_BIT);
  for (int i = 0; i < eyes; ++i) {
    const Eye eye = both ? static_cast<Eye>(i)
                         : (options_.layout == OutputLayout::kRightOnly ? Eye::kRight : Eye::kLeft);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, read_fbo_.id());
    glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D,
                           renderer.outputTexture(eye), 0);
    // The textures' rows run top-down, a window's bottom-up: a flipped, scaled blit.
    const int x0 = window_->width() * i / eyes;
    const int x1 = window_->width() * (i + 1) / eyes;
    glBlitFramebuffer(0, 0, w, h, x0, window_->height(), x1, 0, GL_COLOR_BUFFER_BIT,
                      (x1 - x0 == w && window_->height() == h) ? GL_NEAREST : GL_LINEAR);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  checkGl("DisplayWindow::show");
}

void DisplayWindow::show(const StereoArRenderer& renderer) {
  draw(renderer);
  window_->swapBuffers();
  main_->makeCurrent();
}

cv::Mat DisplayWindow::showAndCapture(const StereoArRenderer& renderer) {
  draw(renderer);
  // The back buffer before the swap: a hidden window's front buffer need not hold anything.
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  cv::Mat bottom_up(window_->height(), window_->width(), CV_8UC3);
  glReadPixels(0, 0, window_->width(), window_->height(), GL_BGR, GL_UNSIGNED_BYTE, bottom_up.data);
  checkGl("DisplayWindow::showAndCapture");
  window_->swapBuffers();
  main_->makeCurrent();
  cv::Mat out;
  cv::flip(bottom_up, out, 0);
  return out;
}

}  // namespace sarpd::render
