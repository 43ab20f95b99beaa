#include <epoxy/gl.h>
#include <string>
#include <vector>

#include <sarpd/common/error.hpp>
#include <sarpd/render/gl_check.hpp>
#include <sarpd/render/gl_mesh.hpp>

namespace sarpd::render {

namespace {
std::vector<float> interleave(const Mesh& mesh) {
  std::vector<float> interleaved;
  interleaved.reserve(mesh.positions.size() * 6);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k)
      interleaved.push_back(mesh.positions[i][k]);
    for (int k = 0; k < 3; ++k)
      interleaved.push_back(mesh.normals[i][k]);
  }
  return interleaved;
}
}  // namespace

GlMesh::GlMesh(const Mesh& mesh, const std::string& name) {
  try {
    mesh.validate();
  } catch (const Error& e) {
    throw Error("mesh " + name + ": " + e.what());
  }
  if (mesh.empty()) throw Error("mesh " + name + ": has no triangles");
  bounds_ = render::bounds(mesh);
  const std::vector<float> interleaved = interleave(mesh);
  vertex_count_ = mesh.positions.size();
  vao_ = GlVertexArray::create();
  vao_.bind();
  vertices_ = GlBuffer::create();
  vertices_.setData(GL_ARRAY_BUFFER, interleaved.data(), interleaved.size() * sizeof(float),
                    GL_STATIC_DRAW);
  indices_ = GlBuffer::create();
  indices_.setData(GL_ELEMENT_ARRAY_BUFFER, mesh.indices.data(),
                   mesh.indices.size() * sizeof(std::uint32_t), GL_STATIC_DRAW);
  constexpr auto kStride = static_cast<GLsizei>(6 * sizeof(float));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, kStride, nullptr);
  glEnableVertexAttribArray(1);
  // GL takes buffer offsets as pointers.
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, kStride,
                        reinterpret_cast<const void*>(3 * sizeof(float)));  // NOLINT
  glBindVertexArray(0);
  index_count_ = static_cast<int>(mesh.indices.size());
  checkGl("GlMesh upload of " + name);
}

void GlMesh::updateVertices(const Mesh& mesh) {
  if (mesh.positions.size() != vertex_count_ || mesh.normals.size() != vertex_count_)
    throw Error("GlMesh::updateVertices: " + std::to_string(mesh.positions.size()) +
                " vertices for a mesh of " + std::to_string(vertex_count_));
  const std::vector<float> interleaved = interleave(mesh);
  vertices_.setData(GL_ARRAY_BUFFER, interleaved.data(), interleaved.size() * sizeof(float),
                    GL_STREAM_DRAW);
  checkGl("GlMesh::updateVertices");
}

void GlMesh::draw() const {
  vao_.bind();
  glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_INT, nullptr);
}

}  // namespace sarpd::render
