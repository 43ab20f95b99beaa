#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <cmath>
#include <system_error>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/render/mesh_loader.hpp>

namespace sarpd::render {

namespace {

Eigen::Vector3f toEigen(const aiVector3D& v) {
  return Eigen::Vector3f(v.x, v.y, v.z);
}

// Appends one Assimp mesh's triangles (its lines and points are dropped: nothing to shade).
void appendTriangles(const aiMesh& in, float scale, Mesh& out) {
  const std::uint32_t offset = static_cast<std::uint32_t>(out.positions.size());
  const std::size_t first_index = out.indices.size();
  for (unsigned f = 0; f < in.mNumFaces; ++f) {
    const aiFace& face = in.mFaces[f];
    if (face.mNumIndices != 3) continue;
    for (unsigned k = 0; k < 3; ++k)
      out.indices.push_back(offset + face.mIndices[k]);
  }
  if (out.indices.size() == first_index) return;  // no triangles: keep none of its vertices
  for (unsigned v = 0; v < in.mNumVertices; ++v) {
    out.positions.push_back(scale * toEigen(in.mVertices[v]));
    out.normals.push_back(in.HasNormals() ? toEigen(in.mNormals[v]) : Eigen::Vector3f::Zero());
  }
  // Degenerate triangles leave GenSmoothNormals with zero or NaN normals: use the area-weighted
  // normal of the triangles around such a vertex instead, or +z for a vertex on none.
  std::vector<Eigen::Vector3f> face_sum(in.mNumVertices, Eigen::Vector3f::Zero());
  for (std::size_t t = first_index; t < out.indices.size(); t += 3) {
    const Eigen::Vector3f& a = out.positions[out.indices[t]];
    const Eigen::Vector3f& b = out.positions[out.indices[t + 1]];
    const Eigen::Vector3f& c = out.positions[out.indices[t + 2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    for (std::size_t k = 0; k < 3; ++k)
      face_sum[out.indices[t + k] - offset] += n;
  }
  for (unsigned v = 0; v < in.mNumVertices; ++v) {
    Eigen::Vector3f& n = out.normals[offset + v];
    const float length = n.norm();
    if (std::isfinite(length) && length > 1e-6F) {
      n /= length;
    } else if (face_sum[v].norm() > 0.0F) {
      n = face_sum[v].normalized();
    } else {
      n = Eigen::Vector3f::UnitZ();
    }
  }
}

}  // namespace

Mesh loadMesh(const std::filesystem::path& file, double scale) {
  const std::string name = file.string();
  if (!(std::isfinite(scale) && scale > 0.0)) {
    throw Error::inFile(name, "scale", fmt::format("{} is not a positive scale", scale));
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw Error::inFile(name, "", "cannot read mesh: no such file");
  }
  Assimp::Importer importer;
  // Triangulate polygons, generate normals only where the file has none, share equal vertices,
  // and bake the node hierarchy into the vertices so every mesh is in the file's root frame.
  const aiScene* scene =
      importer.ReadFile(name, aiProcess_Triangulate | aiProcess_GenSmoothNormals |
                                  aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0U) {
    throw Error::inFile(name, "", fmt::format("cannot read mesh: {}", importer.GetErrorString()));
  }
  Mesh mesh;
  const auto s = static_cast<float>(scale);
  for (unsigned i = 0; i < scene->mNumMeshes; ++i)
    appendTriangles(*scene->mMeshes[i], s, mesh);
  if (mesh.empty()) throw Error::inFile(name, "", "cannot read mesh: the file has no triangles");
  try {
    mesh.validate();
  } catch (const Error& e) {
    throw Error::inFile(name, "", fmt::format("cannot use mesh: {}", e.what()));
  }
  return mesh;
}

}  // namespace sarpd::render
