#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/render/mesh.hpp>

namespace sarpd::render {

namespace {

// Normals are stored as float: accept the rounding of a float normalisation, and a little more
// for normals that came through a file.
constexpr float kUnitTolerance = 1e-3F;

Eigen::Vector3f toFloat(const Eigen::Vector3d& v) {
  return v.cast<float>();
}

std::uint32_t nextIndex(const Mesh& m) {
  return static_cast<std::uint32_t>(m.positions.size());
}

void addVertex(Mesh& m, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  m.positions.push_back(toFloat(p));
  m.normals.push_back(toFloat(n.normalized()));
}

void addTriangle(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  m.indices.insert(m.indices.end(), {a, b, c});
}

// A flat planar convex polygon (loop of corners), wound so that its normal points away from
// `inside` (a point inside the convex solid it bounds).
void addFlatFace(Mesh& m, std::vector<Eigen::Vector3d> loop, const Eigen::Vector3d& inside) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < loop.size(); ++i) {  // Newell's normal: robust for any planar loop
    n += loop[i].cross(loop[(i + 1) % loop.size()]);
  }
  if (n.dot(loop[0] - inside) < 0.0) {
    std::reverse(loop.begin(), loop.end());
    n = -n;
  }
  const std::uint32_t first = nextIndex(m);
  for (const Eigen::Vector3d& p : loop)
    addVertex(m, p, n);
  for (std::uint32_t i = 1; i + 1 < loop.size(); ++i)
    addTriangle(m, first, first + i, first + i + 1);
}

}  // namespace

void Mesh::validate() const {
  if (normals.size() != positions.size()) {
    throw Error::inOptions("Mesh", "normals",
                           fmt::format("{} normals for {} positions (one per position expected)",
                                       normals.size(), positions.size()));
  }
  if (indices.size() % 3 != 0) {
    throw Error::inOptions("Mesh", "indices",
                           fmt::format("{} indices is not a multiple of 3", indices.size()));
  }
  for (std::size_t i = 0; i < indices.size(); ++i) {
    if (indices[i] >= positions.size()) {
      throw Error::inOptions(
          "Mesh", fmt::format("indices[{}]", i),
          fmt::format("{} is out of range (only {} positions)", indices[i], positions.size()));
    }
  }
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!positions[i].allFinite()) {
      throw Error::inOptions("Mesh", fmt::format("positions[{}]", i), "is not finite");
    }
    if (!normals[i].allFinite() || std::abs(normals[i].norm() - 1.0F) > kUnitTolerance) {
      throw Error::inOptions(
          "Mesh", fmt::format("normals[{}]", i),
          fmt::format("has length {} (unit length expected)", normals[i].norm()));
    }
  }
}

Mesh transformed(const Mesh& mesh, const geometry::Pose& T_out_in) {
  const Eigen::Matrix3f R = T_out_in.linear().cast<float>();
  const Eigen::Vector3f t = T_out_in.translation().cast<float>();
  Mesh out;
  out.indices = mesh.indices;
  out.positions.reserve(mesh.positions.size());
  out.normals.reserve(mesh.normals.size());
  for (const Eigen::Vector3f& p : mesh.positions)
    out.positions.push_back(R * p + t);
  for (const Eigen::Vector3f& n : mesh.normals)
    out.normals.push_back((R * n).normalized());
  return out;
}

void append(Mesh& into, const Mesh& other) {
  const std::uint32_t offset = nextIndex(into);
  into.positions.insert(into.positions.end(), other.positions.begin(), other.positions.end());
  into.normals.insert(into.normals.end(), other.normals.begin(), other.normals.end());
  into.indices.reserve(into.indices.size() + other.indices.size());
  for (const std::uint32_t i : other.indices)
    into.indices.push_back(i + offset);
}

std::pair<Eigen::Vector3f, Eigen::Vector3f> bounds(const Mesh& mesh) {
  if (mesh.positions.empty()) return {Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()};
  Eigen::Vector3f lo = mesh.positions.front();
  Eigen::Vector3f hi = lo;
  for (const Eigen::Vector3f& p : mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

double signedVolume(const Mesh& mesh) {
  double six_v = 0.0;
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const Eigen::Vector3d a = mesh.positions[mesh.indices[t]].cast<double>();
    const Eigen::Vector3d b = mesh.positions[mesh.indices[t + 1]].cast<double>();
    const Eigen::Vector3d c = mesh.positions[mesh.indices[t + 2]].cast<double>();
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

bool isClosed(const Mesh& mesh) {
  // Merge vertices by exact position: the generators compute each shared corner once, and
  // Assimp's JoinIdenticalVertices does the same for files.
  std::map<std::tuple<float, float, float>, std::uint32_t> ids;
  std::vector<std::uint32_t> welded(mesh.positions.size());
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const Eigen::Vector3f& p = mesh.positions[i];
    welded[i] = ids.try_emplace({p.x(), p.y(), p.z()}, static_cast<std::uint32_t>(ids.size()))
                    .first->second;
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t a = welded[mesh.indices[t + k]];
      const std::uint32_t b = welded[mesh.indices[t + (k + 1) % 3]];
      if (a == b) return false;  // a degenerate triangle
      ++directed[{a, b}];
    }
  }
  if (directed.empty()) return false;
  for (const auto& [edge, count] : directed) {
    if (count != 1) return false;
    const auto reverse = directed.find({edge.second, edge.first});
    if (reverse == directed.end() || reverse->second != 1) return false;
  }
  return true;
}

Mesh prismMesh(std::span<const ProfilePoint> profile, double z_begin, double z_end) {
  if (z_end < z_begin) std::swap(z_begin, z_end);  // the windings below assume z grows
  const std::array<double, 2> rings{z_begin, z_end};
  return prismMesh(profile, rings);
}

Mesh prismMesh(std::span<const ProfilePoint> profile, std::span<const double> z_rings) {
  if (z_rings.size() < 2 || !std::is_sorted(z_rings.begin(), z_rings.end()))
    throw Error("prismMesh: needs at least two rings in increasing z");
  Mesh m;
  const std::size_t n = profile.size();
  // Sides: one ring of smooth vertices per z; quad i of a band joins profile points i and i+1.
  std::vector<std::uint32_t> ring_start;
  for (const double z : z_rings) {
    ring_start.push_back(nextIndex(m));
    for (const ProfilePoint& q : profile)
      addVertex(m, Eigen::Vector3d(q.p.x(), q.p.y(), z), Eigen::Vector3d(q.n.x(), q.n.y(), 0.0));
  }
  for (std::size_t r = 0; r + 1 < ring_start.size(); ++r) {
    const std::uint32_t bottom = ring_start[r];
    const std::uint32_t top = ring_start[r + 1];
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t j = static_cast<std::uint32_t>((i + 1) % n);
      // Counter-clockwise profile, z up: (i, j, top j) faces outward.
      addTriangle(m, bottom + i, bottom + j, top + j);
      addTriangle(m, bottom + i, top + j, top + i);
    }
  }
  const double z_begin = z_rings.front();
  const double z_end = z_rings.back();
  // Caps: flat fans, with their own vertices for the flat normal (positions equal the rings').
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const std::uint32_t top_cap = nextIndex(m);
  for (const ProfilePoint& q : profile)
    addVertex(m, Eigen::Vector3d(q.p.x(), q.p.y(), z_end), up);
  for (std::uint32_t i = 1; i + 1 < n; ++i)
    addTriangle(m, top_cap, top_cap + i, top_cap + i + 1);
  const std::uint32_t bottom_cap = nextIndex(m);
  for (const ProfilePoint& q : profile) {
    addVertex(m, Eigen::Vector3d(q.p.x(), q.p.y(), z_begin), -up);
  }
  for (std::uint32_t i = 1; i + 1 < n; ++i) {
    addTriangle(m, bottom_cap, bottom_cap + i + 1, bottom_cap + i);
  }
  return m;
}

Mesh cylinderMesh(double radius, double z_begin, double z_end, int segments) {
  if (z_end < z_begin) std::swap(z_begin, z_end);
  const std::array<double, 2> rings{z_begin, z_end};
  return cylinderMesh(radius, rings, segments);
}

Mesh cylinderMesh(double radius, std::span<const double> z_rings, int segments) {
  std::vector<ProfilePoint> circle;
  circle.reserve(static_cast<std::size_t>(segments));
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    const Eigen::Vector2d n(std::cos(a), std::sin(a));
    circle.push_back({radius * n, n});
  }
  return prismMesh(circle, z_rings);
}

Mesh rectangleMesh(double size_x, double size_y) {
  if (!(std::isfinite(size_x) && size_x > 0.0 && std::isfinite(size_y) && size_y > 0.0))
    throw Error(fmt::format("rectangleMesh: sizes {} x {} must be finite and > 0", size_x, size_y));
  const auto hx = static_cast<float>(0.5 * size_x);
  const auto hy = static_cast<float>(0.5 * size_y);
  Mesh m;
  m.positions = {{-hx, -hy, 0.0F}, {hx, -hy, 0.0F}, {hx, hy, 0.0F}, {-hx, hy, 0.0F}};
  m.normals.assign(4, Eigen::Vector3f::UnitZ());
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

Mesh boxMesh(const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
  std::array<Eigen::Vector3d, 8> c;
  c[0] = Eigen::Vector3d(min.x(), min.y(), min.z());
  c[1] = Eigen::Vector3d(max.x(), min.y(), min.z());
  c[2] = Eigen::Vector3d(max.x(), max.y(), min.z());
  c[3] = Eigen::Vector3d(min.x(), max.y(), min.z());
  for (std::size_t i = 0; i < 4; ++i)
    c[i + 4] = Eigen::Vector3d(c[i].x(), c[i].y(), max.z());
  return hexahedronMesh(c);
}

Mesh hexahedronMesh(const std::array<Eigen::Vector3d, 8>& c, int segments) {
  if (segments < 1)
    throw Error(fmt::format("hexahedronMesh: segments must be >= 1, got {}", segments));
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : c)
    centre += p / 8.0;
  Mesh m;
  addFlatFace(m, {c[0], c[1], c[2], c[3]}, centre);
  addFlatFace(m, {c[4], c[5], c[6], c[7]}, centre);
  // Corner i of the cut at s / segments between the two faces (the same expression for both
  // strips that share it, so their vertices coincide exactly).
  const auto at = [&](std::size_t i, int s) {
    return Eigen::Vector3d(c[i] + (c[i + 4] - c[i]) * (static_cast<double>(s) / segments));
  };
  for (std::size_t i = 0; i < 4; ++i) {
    const std::size_t j = (i + 1) % 4;
    for (int s = 0; s < segments; ++s)
      addFlatFace(m, {at(i, s), at(j, s), at(j, s + 1), at(i, s + 1)}, centre);
  }
  return m;
}

}  // namespace sarpd::render
