#include <cstdlib>
#include <epoxy/gl.h>
#include <string>
#include <type_traits>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/render/gl_check.hpp>
#include <sarpd/render/gl_context.hpp>
#include <sarpd/render/gl_objects.hpp>

namespace sarpd::render {
namespace {

static_assert(!std::is_copy_constructible_v<GlContext>);
static_assert(std::is_nothrow_move_constructible_v<GlContext>);
static_assert(!std::is_copy_constructible_v<GlBuffer>);
static_assert(!std::is_copy_assignable_v<GlTexture>);
static_assert(std::is_nothrow_move_constructible_v<GlProgram>);

TEST(GlContext, HeadlessIsGl33CoreWithItsOwnFramebuffer) {
  GlContext context({.width = 64, .height = 32});
  EXPECT_FALSE(context.renderer().empty());
  EXPECT_FALSE(context.platform().empty());
  GLint major = 0;
  GLint minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  EXPECT_GE(major * 10 + minor, 33);
  GLint profile = 0;
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_NE(profile & GL_CONTEXT_CORE_PROFILE_BIT, 0);
  // Clear the offscreen target and read a known colour back.
  glBindFramebuffer(GL_FRAMEBUFFER, context.defaultFramebuffer());
  glClearColor(1.0F, 0.0F, 0.0F, 1.0F);
  glClear(GL_COLOR_BUFFER_BIT);
  unsigned char rgba[4] = {};
  glReadPixels(63, 31, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
  EXPECT_EQ(rgba[0], 255);
  EXPECT_EQ(rgba[1], 0);
  EXPECT_NO_THROW(checkGl("readback"));
}

TEST(GlContext, RejectsBadSize) {
  EXPECT_THROW(GlContext({.width = 0}), Error);
}

TEST(GlContext, MovedContextKeepsWorking) {
  GlContext a({.width = 8, .height = 8});
  GlContext b(std::move(a));
  b.makeCurrent();
  EXPECT_FALSE(b.renderer().empty());
}

TEST(GlCheck, ThrowsNamingTheCallSite) {
  GlContext context({.width = 8, .height = 8});
  glEnable(0x7FFF);  // not a capability: GL_INVALID_ENUM
  try {
    checkGl("the enable in the test");
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("GL_INVALID_ENUM"), std::string::npos) << message;
    EXPECT_NE(message.find("the enable in the test"), std::string::npos) << message;
  }
  EXPECT_NO_THROW(checkGl("nothing pending"));
}

TEST(GlContext, DebugOutputIsRecorded) {
  GlContext context({.width = 8, .height = 8, .debug = true});
  if (!epoxy_has_gl_extension("GL_KHR_debug")) GTEST_SKIP() << "driver has no KHR_debug";
  const std::string text = "hello from the test";
  glDebugMessageInsert(GL_DEBUG_SOURCE_APPLICATION, GL_DEBUG_TYPE_MARKER, 1,
                       GL_DEBUG_SEVERITY_NOTIFICATION, -1, text.c_str());
  bool found = false;
  for (const auto& m : context.debugMessages())
    found = found || m.text == text;
  EXPECT_TRUE(found);
}

TEST(GlProgram, CompileErrorNamesTheShaderAndGivesTheLog) {
  GlContext context({.width = 8, .height = 8});
  try {
    (void)GlShader::compile(GL_FRAGMENT_SHADER, "#version 330 core\nvoid main() { oops; }\n",
                            "broken.frag");
    FAIL() << "compiled";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("broken.frag"), std::string::npos) << message;
    EXPECT_NE(message.find("oops"), std::string::npos) << message;
  }
}

TEST(GlProgram, LinkErrorNamesTheProgram) {
  GlContext context({.width = 8, .height = 8});
  const char* vs = "#version 330 core\nvoid main() { gl_Position = vec4(0.0); }\n";
  // The fragment shader calls a function nobody defines: a link error.
  const char* fs =
      "#version 330 core\nvec4 undefinedColour();\nout vec4 o;\nvoid main() { o = "
      "undefinedColour(); }\n";
  try {
    (void)GlProgram::build(vs, fs, "mismatched");
    FAIL() << "linked";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("program mismatched: link failed"), std::string::npos)
        << e.what();
  }
}

TEST(GlObjects, MoveTransfersOwnership) {
  GlContext context({.width = 8, .height = 8});
  GlBuffer a = GlBuffer::create();
  a.setData(GL_ARRAY_BUFFER, nullptr, 16, GL_STATIC_DRAW);  // a name becomes a buffer when bound
  const unsigned int id = a.id();
  ASSERT_NE(id, 0U);
  GlBuffer b = std::move(a);
  EXPECT_EQ(a.id(), 0U);  // NOLINT(bugprone-use-after-move): the moved-from state is the point
  EXPECT_EQ(b.id(), id);
  EXPECT_TRUE(glIsBuffer(id));
  b.reset();
  EXPECT_FALSE(glIsBuffer(id));
  GlProgram program = GlProgram::build(
      "#version 330 core\nuniform float u_x;\nvoid main() { gl_Position = "
      "vec4(u_x); }\n",
      "#version 330 core\nout vec4 o;\nvoid main() { o = vec4(1.0); }\n", "p");
  program.use();
  program.set("u_x", 0.5F);
  program.set("u_not_there", 1.0F);  // location -1: ignored, as GL does
  EXPECT_GE(program.location("u_x"), 0);
  EXPECT_NO_THROW(checkGl("uniforms"));
}

TEST(GlContext, HiddenWindowUnderX) {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    GTEST_SKIP() << "no DISPLAY: run under xvfb-run -a to test GLFW windows";
  }
  GlContext window({.kind = GlContextKind::kWindow, .width = 64, .height = 48, .visible = false});
  EXPECT_EQ(window.platform(), "GLFW");
  EXPECT_FALSE(window.renderer().empty());
  glClearColor(0.0F, 1.0F, 0.0F, 1.0F);
  glClear(GL_COLOR_BUFFER_BIT);
  window.swapBuffers();
  window.pollEvents();
  EXPECT_FALSE(window.shouldClose());
  EXPECT_NO_THROW(checkGl("window"));
}

}  // namespace
}  // namespace sarpd::render
