#pragma once

// Move-only owners of GL objects. Each is created and destroyed with a current context on the
// thread that owns it (gl_context.hpp); a moved-from or default object holds 0 and deletes nothing.

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

#include <Eigen/Core>

namespace sarpd::render {

/// The common part: a GL name and the function that deletes it.
template <void (*Delete)(unsigned int)>
class GlName {
 public:
  GlName() = default;
  explicit GlName(unsigned int id) : id_(id) {}
  ~GlName() { reset(); }
  GlName(GlName&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
  GlName& operator=(GlName&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, 0);
    }
    return *this;
  }
  GlName(const GlName&) = delete;
  GlName& operator=(const GlName&) = delete;

  [[nodiscard]] unsigned int id() const { return id_; }
  [[nodiscard]] explicit operator bool() const { return id_ != 0; }
  void reset() {
    if (id_ != 0) Delete(id_);
    id_ = 0;
  }

 private:
  unsigned int id_ = 0;
};

namespace detail {
void deleteBuffer(unsigned int id);
void deleteVertexArray(unsigned int id);
void deleteTexture(unsigned int id);
void deleteFramebuffer(unsigned int id);
void deleteRenderbuffer(unsigned int id);
void deleteShader(unsigned int id);
void deleteProgram(unsigned int id);
}  // namespace detail

/// A buffer object (vertex, index, uniform data).
class GlBuffer : public GlName<detail::deleteBuffer> {
 public:
  static GlBuffer create();
  /// Binds to `target` (GL_ARRAY_BUFFER, ...) and replaces the data store.
  void setData(unsigned int target, const void* data, std::size_t bytes, unsigned int usage);

 private:
  using GlName::GlName;
};

class GlVertexArray : public GlName<detail::deleteVertexArray> {
 public:
  static GlVertexArray create();
  void bind() const;

 private:
  using GlName::GlName;
};

class GlTexture : public GlName<detail::deleteTexture> {
 public:
  /// A 2-D texture with storage: internal format (GL_RGBA8, GL_RG32F, ...), filter for both
  /// min and mag (GL_NEAREST or GL_LINEAR), clamped to the edge.
  static GlTexture create2d(int width, int height, unsigned int internal_format,
                            unsigned int filter);
  void bind(int unit) const;
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }

 private:
  using GlName::GlName;
  int width_ = 0;
  int height_ = 0;
};

class GlRenderbuffer : public GlName<detail::deleteRenderbuffer> {
 public:
  static GlRenderbuffer create(int width, int height, unsigned int internal_format);

 private:
  using GlName::GlName;
};

class GlFramebuffer : public GlName<detail::deleteFramebuffer> {
 public:
  static GlFramebuffer create();
  void bind() const;
  void attachTexture(unsigned int attachment, const GlTexture& texture);
  void attachRenderbuffer(unsigned int attachment, const GlRenderbuffer& renderbuffer);
  /// Throws sarpd::Error naming `what` unless the framebuffer is complete.
  void requireComplete(std::string_view what) const;

 private:
  using GlName::GlName;
};

class GlShader : public GlName<detail::deleteShader> {
 public:
  /// Compiles; throws sarpd::Error "shader <name>: compile failed: <log>".
  static GlShader compile(unsigned int stage, std::string_view source, std::string_view name);

 private:
  using GlName::GlName;
};

class GlProgram : public GlName<detail::deleteProgram> {
 public:
  /// Links the two shaders; throws sarpd::Error "program <name>: link failed: <log>".
  static GlProgram link(const GlShader& vertex, const GlShader& fragment, std::string_view name);
  /// Compiles and links vertex and fragment sources; `name` appears in every error.
  static GlProgram build(std::string_view vertex_source, std::string_view fragment_source,
                         std::string_view name);
  void use() const;
  /// Uniform location, -1 when the program has no active uniform of that name (the setters then
  /// do nothing, as GL does).
  [[nodiscard]] int location(const char* uniform) const;
  // Setters: the program must be in use.
  void set(const char* uniform, int value) const;
  void set(const char* uniform, float value) const;
  void set(const char* uniform, const Eigen::Vector2f& value) const;
  void set(const char* uniform, const Eigen::Vector3f& value) const;
  void set(const char* uniform, const Eigen::Vector4f& value) const;
  void set(const char* uniform, const Eigen::Matrix3f& value) const;
  void set(const char* uniform, const Eigen::Matrix4f& value) const;

 private:
  using GlName::GlName;
};

/// A pixel buffer object for streaming uploads (GL_PIXEL_UNPACK_BUFFER) or readbacks
/// (GL_PIXEL_PACK_BUFFER).
class GlPixelBuffer : public GlName<detail::deleteBuffer> {
 public:
  static GlPixelBuffer create(unsigned int target);
  [[nodiscard]] unsigned int target() const { return target_; }
  void bind() const;
  static void unbind(unsigned int target);
  /// Maps `bytes` for writing (reallocating the store when the size changes; the old contents
  /// are invalidated); unmap() before use. Throws sarpd::Error when mapping fails.
  [[nodiscard]] void* mapForWrite(std::size_t bytes);
  /// Maps the whole store for reading (after a glReadPixels into it).
  [[nodiscard]] const void* mapForRead();
  void unmap() const;
  [[nodiscard]] std::size_t size() const { return size_; }
  /// Allocates `bytes` without data (for readbacks).
  void allocate(std::size_t bytes, unsigned int usage);

 private:
  using GlName::GlName;
  unsigned int target_ = 0;
  std::size_t size_ = 0;
};

}  // namespace sarpd::render
