#pragma once

// glGetError after a group of GL calls. A GL error in sarpd is a programming error or an
// unsupported driver, never a per-frame condition, so it throws sarpd::Error naming the call site.

#include <string_view>

namespace sarpd::render {

/// Drains glGetError; throws sarpd::Error "GL error GL_INVALID_ENUM after <where>" when any
/// error was pending. Needs a current context.
void checkGl(std::string_view where);

/// "GL_INVALID_ENUM" etc., or "0x...." for a code without a name.
[[nodiscard]] const char* glErrorName(unsigned int code);

}  // namespace sarpd::render
