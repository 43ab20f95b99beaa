// Silhouette edges and outline quads (silhouette_edges.hpp).

#include "silhouette_edges.hpp"

#include <array>
#include <map>
#include <tuple>

#include "vertex_warp.hpp"

namespace sarpd::render::detail {

namespace {
constexpr std::uint32_t kNoFace = 0xFFFFFFFFU;
}  // namespace

SilhouetteEdges::SilhouetteEdges(const Mesh& mesh) {
  // Merge vertices by exact position; an edge is keyed by its merged ends, but remembers one
  // pair of the mesh's own indices to read its positions from.
  std::map<std::tuple<float, float, float>, std::uint32_t> ids;
  std::vector<std::uint32_t> merged(mesh.positions.size());
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const Eigen::Vector3f& p = mesh.positions[i];
    merged[i] = ids.try_emplace({p.x(), p.y(), p.z()}, static_cast<std::uint32_t>(ids.size()))
                    .first->second;
  }
  struct Shared {
    std::uint32_t a = 0;
    std::uint32_t b = 0;
    std::vector<std::uint32_t> faces;
  };
  std::map<std::pair<std::uint32_t, std::uint32_t>, Shared> by_ends;
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const auto face = static_cast<std::uint32_t>(faces_.size() / 3);
    const std::array<std::uint32_t, 3> v{mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
    faces_.insert(faces_.end(), v.begin(), v.end());
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t i = v[k];
      const std::uint32_t j = v[(k + 1) % 3];
      const std::uint32_t mi = merged[i];
      const std::uint32_t mj = merged[j];
      if (mi == mj) continue;
      Shared& e = by_ends[{std::min(mi, mj), std::max(mi, mj)}];
      if (e.faces.empty()) {
        e.a = i;
        e.b = j;
      }
      e.faces.push_back(face);
    }
  }
  for (const auto& [key, e] : by_ends) {
    edges_.push_back({e.a, e.b, static_cast<std::uint32_t>(edge_faces_.size()),
                      static_cast<std::uint32_t>(e.faces.size())});
    edge_faces_.insert(edge_faces_.end(), e.faces.begin(), e.faces.end());
  }
}

void SilhouetteEdges::silhouette(std::span<const Eigen::Vector3f> positions,
                                 const Eigen::Vector3f& eye,
                                 std::vector<SilhouetteEdge>& out) const {
  std::vector<bool> front(faces_.size() / 3);
  for (std::size_t f = 0; f < front.size(); ++f) {
    const Eigen::Vector3f& a = positions[faces_[3 * f]];
    const Eigen::Vector3f n =
        (positions[faces_[3 * f + 1]] - a).cross(positions[faces_[3 * f + 2]] - a);
    front[f] = n.dot(eye - a) > 0.0F;
  }
  for (const Edge& e : edges_) {
    bool any_back = false;
    std::uint32_t front_face = kNoFace;
    for (std::uint32_t k = 0; k < e.face_count; ++k) {
      const std::uint32_t f = edge_faces_[e.first_face + k];
      if (front[f]) {
        front_face = f;
      } else {
        any_back = true;
      }
    }
    if (front_face == kNoFace || (!any_back && e.face_count > 1)) continue;
    // The front face's corner that is not on the edge (by position: a duplicated vertex counts
    // as on the edge).
    Eigen::Vector3f inside = positions[faces_[3 * front_face]];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& p = positions[faces_[3 * front_face + static_cast<std::size_t>(k)]];
      if (p != positions[e.a] && p != positions[e.b]) inside = p;
    }
    out.push_back({positions[e.a], positions[e.b], inside});
  }
}

void appendOutlineSegments(const std::vector<SilhouetteEdge>& edges_link,
                           const geometry::Pose& T_cam_link, const OutlineCamera& camera,
                           double width_px, std::vector<OutlineVertex>& out) {
  const double h = 0.5 * width_px;
  for (const SilhouetteEdge& edge : edges_link) {
    const camera::Vec3 a = T_cam_link * edge.a.cast<double>();
    const camera::Vec3 b = T_cam_link * edge.b.cast<double>();
    if (a.z() < camera.near_m || b.z() < camera.near_m) continue;
    const camera::Vec3 in = T_cam_link * edge.inside.cast<double>();
    const camera::Vec2 pi = warpProject(*camera.camera, camera.r_max, camera.near_m, in);
    camera::Vec2 pa = warpProject(*camera.camera, camera.r_max, camera.near_m, a);
    camera::Vec2 pb = warpProject(*camera.camera, camera.r_max, camera.near_m, b);
    // Wholly beyond one side of the image: GL would clip it, but only after setting it up.
    const double w = camera.camera->width + width_px;
    const double hh = camera.camera->height + width_px;
    if ((pa.x() < -width_px - 1.0 && pb.x() < -width_px - 1.0) || (pa.x() > w && pb.x() > w) ||
        (pa.y() < -width_px - 1.0 && pb.y() < -width_px - 1.0) || (pa.y() > hh && pb.y() > hh))
      continue;
    const camera::Vec2 d = pb - pa;
    const double length = d.norm();
    const camera::Vec2 along = length > 1e-9 ? camera::Vec2(d / length) : camera::Vec2(1.0, 0.0);
    camera::Vec2 across(-along.y(), along.x());
    if (across.dot(pi - pa) > 0.0) across = -across;  // outward
    const camera::Vec2 shift = (h + 0.25) * across;
    pa += shift;
    pb += shift;
    const auto vertex = [&](const camera::Vec2& p, double z) {
      out.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(z)});
    };
    if (width_px <= 1.0) {
      vertex(pa, a.z());
      vertex(pb, b.z());
      continue;
    }
    const camera::Vec2 a0 = pa - h * along - h * across;
    const camera::Vec2 a1 = pa - h * along + h * across;
    const camera::Vec2 b0 = pb + h * along - h * across;
    const camera::Vec2 b1 = pb + h * along + h * across;
    vertex(a0, a.z());
    vertex(b0, b.z());
    vertex(b1, b.z());
    vertex(a0, a.z());
    vertex(b1, b.z());
    vertex(a1, a.z());
  }
}

}  // namespace sarpd::render::detail
