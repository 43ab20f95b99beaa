#include <epoxy/gl.h>
#include <string>

#include <sarpd/common/error.hpp>
#include <sarpd/render/gl_check.hpp>

namespace sarpd::render {

const char* glErrorName(unsigned int code) {
  switch (code) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    default:
      return "unknown GL error";
  }
}

void checkGl(std::string_view where) {
  std::string errors;
  // Bounded: a lost context can report errors forever.
  for (int i = 0; i < 16; ++i) {
    const GLenum code = glGetError();
    if (code == GL_NO_ERROR) break;
    if (!errors.empty()) errors += ", ";
    errors += glErrorName(code);
  }
  if (!errors.empty()) throw Error("GL error " + errors + " after " + std::string(where));
}

}  // namespace sarpd::render
