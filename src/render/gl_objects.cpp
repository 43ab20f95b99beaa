#include <epoxy/gl.h>
#include <string>

#include <sarpd/common/error.hpp>
#include <sarpd/render/gl_check.hpp>
#include <sarpd/render/gl_objects.hpp>

namespace sarpd::render {

namespace detail {
void deleteBuffer(unsigned int id) {
  glDeleteBuffers(1, &id);
}
void deleteVertexArray(unsigned int id) {
  glDeleteVertexArrays(1, &id);
}
void deleteTexture(unsigned int id) {
  glDeleteTextures(1, &id);
}
void deleteFramebuffer(unsigned int id) {
  glDeleteFramebuffers(1, &id);
}
void deleteRenderbuffer(unsigned int id) {
  glDeleteRenderbuffers(1, &id);
}
void deleteShader(unsigned int id) {
  glDeleteShader(id);
}
void deleteProgram(unsigned int id) {
  glDeleteProgram(id);
}
}  // namespace detail

GlBuffer GlBuffer::create() {
  GLuint id = 0;
  glGenBuffers(1, &id);
  checkGl("glGenBuffers");
  return GlBuffer(id);
}

void GlBuffer::setData(unsigned int target, const void* data, std::size_t bytes,
                       unsigned int usage) {
  glBindBuffer(target, id());
  glBufferData(target, static_cast<GLsizeiptr>(bytes), data, usage);
  checkGl("GlBuffer::setData");
}

GlVertexArray GlVertexArray::create() {
  GLuint id = 0;
  glGenVertexArrays(1, &id);
  checkGl("glGenVertexArrays");
  return GlVertexArray(id);
}

void GlVertexArray::bind() const {
  glBindVertexArray(id());
}

GlTexture GlTexture::create2d(int width, int height, unsigned int internal_format,
                              unsigned int filter) {
  GLuint id = 0;
  glGenTextures(1, &id);
  GlTexture texture(id);
  texture.width_ = width;
  texture.height_ = height;
  glBindTexture(GL_TEXTURE_2D, id);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, static_cast<GLint>(filter));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, static_cast<GLint>(filter));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  // Any format/type pair valid for the internal format will do for an empty allocation.
  GLenum format = GL_RGBA;
  GLenum type = GL_UNSIGNED_BYTE;
  if (internal_format == GL_RG32F) {
    format = GL_RG;
    type = GL_FLOAT;
  } else if (internal_format == GL_R32F) {
    format = GL_RED;
    type = GL_FLOAT;
  } else if (internal_format == GL_DEPTH_COMPONENT24) {
    format = GL_DEPTH_COMPONENT;
    type = GL_UNSIGNED_INT;
  } else if (internal_format == GL_RG8) {
    format = GL_RG;
  }
  glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal_format), width, height, 0, format,
               type, nullptr);
  checkGl("GlTexture::create2d");
  return texture;
}

void GlTexture::bind(int unit) const {
  glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
  glBindTexture(GL_TEXTURE_2D, id());
}

GlRenderbuffer GlRenderbuffer::create(int width, int height, unsigned int internal_format) {
  GLuint id = 0;
  glGenRenderbuffers(1, &id);
  glBindRenderbuffer(GL_RENDERBUFFER, id);
  glRenderbufferStorage(GL_RENDERBUFFER, internal_format, width, height);
  checkGl("GlRenderbuffer::create");
  return GlRenderbuffer(id);
}

GlFramebuffer GlFramebuffer::create() {
  GLuint id = 0;
  glGenFramebuffers(1, &id);
  checkGl("glGenFramebuffers");
  return GlFramebuffer(id);
}

void GlFramebuffer::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, id());
}

void GlFramebuffer::attachTexture(unsigned int attachment, const GlTexture& texture) {
  bind();
  glFramebufferTexture2D(GL_FRAMEBUFFER, attachment, GL_TEXTURE_2D, texture.id(), 0);
  checkGl("GlFramebuffer::attachTexture");
}

void GlFramebuffer::attachRenderbuffer(unsigned int attachment,
                                       const GlRenderbuffer& renderbuffer) {
  bind();
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, renderbuffer.id());
  checkGl("GlFramebuffer::attachRenderbuffer");
}

void GlFramebuffer::requireComplete(std::string_view what) const {
  bind();
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw Error("framebuffer " + std::string(what) + " is incomplete (status " +
                std::to_string(status) + ")");
  }
}

namespace {

std::string shaderLog(GLuint shader) {
  GLint length = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<std::size_t>(length > 0 ? length : 0), '\0');
  if (length > 0) glGetShaderInfoLog(shader, length, nullptr, log.data());
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n'))
    log.pop_back();
  return log;
}

std::string programLog(GLuint program) {
  GLint length = 0;
  glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<std::size_t>(length > 0 ? length : 0), '\0');
  if (length > 0) glGetProgramInfoLog(program, length, nullptr, log.data());
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n'))
    log.pop_back();
  return log;
}

}  // namespace

GlShader GlShader::compile(unsigned int stage, std::string_view source, std::string_view name) {
  GlShader shader(glCreateShader(stage));
  if (!shader) throw Error("shader " + std::string(name) + ": glCreateShader failed");
  const GLchar* text = source.data();
  const auto length = static_cast<GLint>(source.size());
  glShaderSource(shader.id(), 1, &text, &length);
  glCompileShader(shader.id());
  GLint ok = GL_FALSE;
  glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    throw Error("shader " + std::string(name) + ": compile failed: " + shaderLog(shader.id()));
  }
  checkGl("GlShader::compile " + std::string(name));
  return shader;
}

GlProgram GlProgram::link(const GlShader& vertex, const GlShader& fragment, std::string_view name) {
  GlProgram program(glCreateProgram());
  glAttachShader(program.id(), vertex.id());
  glAttachShader(program.id(), fragment.id());
  glLinkProgram(program.id());
  GLint ok = GL_FALSE;
  glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    throw Error("program " + std::string(name) + ": link failed: " + programLog(program.id()));
  }
  glDetachShader(program.id(), vertex.id());
  glDetachShader(program.id(), fragment.id());
  checkGl("GlProgram::link " + std::string(name));
  return program;
}

GlProgram GlProgram::build(std::string_view vertex_source, std::string_view fragment_source,
                           std::string_view name) {
  const std::string n(name);
  const GlShader vs = GlShader::compile(GL_VERTEX_SHADER, vertex_source, n + ".vert");
  const GlShader fs = GlShader::compile(GL_FRAGMENT_SHADER, fragment_source, n + ".frag");
  return link(vs, fs, name);
}

void GlProgram::use() const {
  glUseProgram(id());
}
int GlProgram::location(const char* uniform) const {
  return glGetUniformLocation(id(), uniform);
}
void GlProgram::set(const char* uniform, int value) const {
  glUniform1i(location(uniform), value);
}
void GlProgram::set(const char* uniform, float value) const {
  glUniform1f(location(uniform), value);
}
void GlProgram::set(const char* uniform, const Eigen::Vector2f& value) const {
  glUniform2fv(location(uniform), 1, value.data());
}
void GlProgram::set(const char* uniform, const Eigen::Vector3f& value) const {
  glUniform3fv(location(uniform), 1, value.data());
}
void GlProgram::set(const char* uniform, const Eigen::Vector4f& value) const {
  glUniform4fv(location(uniform), 1, value.data());
}
// Eigen is column-major like GL, so no transpose.
void GlProgram::set(const char* uniform, const Eigen::Matrix3f& value) const {
  glUniformMatrix3fv(location(uniform), 1, GL_FALSE, value.data());
}
void GlProgram::set(const char* uniform, const Eigen::Matrix4f& value) const {
  glUniformMatrix4fv(location(uniform), 1, GL_FALSE, value.data());
}

GlPixelBuffer GlPixelBuffer::create(unsigned int target) {
  GLuint id = 0;
  glGenBuffers(1, &id);
  checkGl("GlPixelBuffer::create");
  GlPixelBuffer pbo(id);
  pbo.target_ = target;
  return pbo;
}

void GlPixelBuffer::bind() const {
  glBindBuffer(target_, id());
}
void GlPixelBuffer::unbind(unsigned int target) {
  glBindBuffer(target, 0);
}

void* GlPixelBuffer::mapForWrite(std::size_t bytes) {
  bind();
  // Reallocate only on a size change: a fresh store every frame costs page faults (measured on
  // llvmpipe), and the renderer alternates two PBOs, so the one mapped here is not in flight.
  if (bytes != size_) {
    glBufferData(target_, static_cast<GLsizeiptr>(bytes), nullptr, GL_STREAM_DRAW);
    size_ = bytes;
  }
  void* data = glMapBufferRange(target_, 0, static_cast<GLsizeiptr>(bytes),
                                GL_MAP_WRITE_BIT | GL_MAP_INVALIDATE_RANGE_BIT);
  if (data == nullptr) throw Error("GlPixelBuffer: glMapBufferRange for writing failed");
  return data;
}

void GlPixelBuffer::allocate(std::size_t bytes, unsigned int usage) {
  bind();
  glBufferData(target_, static_cast<GLsizeiptr>(bytes), nullptr, usage);
  size_ = bytes;
  checkGl("GlPixelBuffer::allocate");
}

const void* GlPixelBuffer::mapForRead() {
  bind();
  const void* data = glMapBufferRange(target_, 0, static_cast<GLsizeiptr>(size_), GL_MAP_READ_BIT);
  if (data == nullptr) throw Error("GlPixelBuffer: glMapBufferRange for reading failed");
  return data;
}

void GlPixelBuffer::unmap() const {
  bind();
  glUnmapBuffer(target_);
}

}  // namespace sarpd::render
