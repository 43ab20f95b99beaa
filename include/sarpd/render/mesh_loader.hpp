#pragma once

// Mesh files through Assimp: STL (ascii and binary), OBJ, DAE and whatever else Assimp reads.

#include <filesystem>

#include <sarpd/render/mesh.hpp>

namespace sarpd::render {

/// STL (ascii/binary), OBJ, DAE via Assimp (triangulated, normals generated if missing, all
/// meshes of the file merged, node transforms applied), positions multiplied by `scale` (0.001 for
/// a file in mm). Lines and points in the file are dropped. Missing/corrupt/empty files, files
/// without triangles and a scale that is not positive: sarpd::Error naming the file and Assimp's
/// reason.
[[nodiscard]] Mesh loadMesh(const std::filesystem::path& file, double scale = 1.0);

}  // namespace sarpd::render
