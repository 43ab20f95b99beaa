// Where the tools are: rectangles in the pinhole canvas and the display (tool_footprint.hpp).

#include "tool_footprint.hpp"

#include <algorithm>
#include <cmath>

namespace sarpd::render::detail {

Rect unite(const Rect& a, const Rect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

bool intersects(const Rect& a, const Rect& b) {
  return !a.empty() && !b.empty() && a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

Rect clip(const Rect& r, int width, int height) {
  return {std::clamp(r.x0, 0, width), std::clamp(r.y0, 0, height), std::clamp(r.x1, 0, width),
          std::clamp(r.y1, 0, height)};
}

Rect BlockTable::displayRectSampling(const Rect& canvas, int width, int height) const {
  Rect out;
  const auto x_lo = static_cast<float>(canvas.x0) - 1.0F;
  const auto y_lo = static_cast<float>(canvas.y0) - 1.0F;
  const auto x_hi = static_cast<float>(canvas.x1);
  const auto y_hi = static_cast<float>(canvas.y1);
  const auto misses = [&](const Eigen::Vector4f& b) {
    return b[0] > b[2] || b[2] < x_lo || b[0] > x_hi || b[3] < y_lo || b[1] > y_hi;
  };
  for (int gy = 0; gy < groups_y; ++gy) {
    for (int gx = 0; gx < groups_x; ++gx) {
      if (misses(group_bounds[static_cast<std::size_t>(gy * groups_x + gx)])) continue;
      for (int by = gy * kGroup; by < std::min(blocks_y, (gy + 1) * kGroup); ++by) {
        for (int bx = gx * kGroup; bx < std::min(blocks_x, (gx + 1) * kGroup); ++bx) {
          if (misses(bounds[static_cast<std::size_t>(by * blocks_x + bx)])) continue;
          out = unite(out, Rect{bx * block, by * block, (bx + 1) * block, (by + 1) * block});
        }
      }
    }
  }
  return clip(out, width, height);
}

BlockTable makeBlockTable(const cv::Mat& map_x, const cv::Mat& map_y, int block) {
  BlockTable table;
  table.block = block;
  table.blocks_x = (map_x.cols + block - 1) / block;
  table.blocks_y = (map_x.rows + block - 1) / block;
  table.bounds.assign(static_cast<std::size_t>(table.blocks_x * table.blocks_y),
                      Eigen::Vector4f(1.0F, 1.0F, 0.0F, 0.0F));
  std::vector<bool> seen(table.bounds.size(), false);
  for (int y = 0; y < map_x.rows; ++y) {
    const auto* mx = map_x.ptr<float>(y);
    const auto* my = map_y.ptr<float>(y);
    for (int x = 0; x < map_x.cols; ++x) {
      if (mx[x] < 0.0F || my[x] < 0.0F) continue;
      const auto i = static_cast<std::size_t>((y / block) * table.blocks_x + x / block);
      Eigen::Vector4f& b = table.bounds[i];
      if (!seen[i]) {
        b = Eigen::Vector4f(mx[x], my[x], mx[x], my[x]);
        seen[i] = true;
      } else {
        b[0] = std::min(b[0], mx[x]);
        b[1] = std::min(b[1], my[x]);
        b[2] = std::max(b[2], mx[x]);
        b[3] = std::max(b[3], my[x]);
      }
    }
  }
  table.groups_x = (table.blocks_x + BlockTable::kGroup - 1) / BlockTable::kGroup;
  table.groups_y = (table.blocks_y + BlockTable::kGroup - 1) / BlockTable::kGroup;
  table.group_bounds.assign(static_cast<std::size_t>(table.groups_x * table.groups_y),
                            Eigen::Vector4f(1.0F, 1.0F, 0.0F, 0.0F));
  std::vector<bool> group_seen(table.group_bounds.size(), false);
  for (int by = 0; by < table.blocks_y; ++by) {
    for (int bx = 0; bx < table.blocks_x; ++bx) {
      const auto i = static_cast<std::size_t>(by * table.blocks_x + bx);
      if (!seen[i]) continue;
      const Eigen::Vector4f& b = table.bounds[i];
      const auto g = static_cast<std::size_t>((by / BlockTable::kGroup) * table.groups_x +
                                              bx / BlockTable::kGroup);
      Eigen::Vector4f& gb = table.group_bounds[g];
      if (!group_seen[g]) {
        gb = b;
        group_seen[g] = true;
      } else {
        gb = Eigen::Vector4f(std::min(gb[0], b[0]), std::min(gb[1], b[1]), std::max(gb[2], b[2]),
                             std::max(gb[3], b[3]));
      }
    }
  }
  return table;
}

void partCanvasRects(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                     const geometry::Pose& T_eye_link, const camera::PinholeCanvas& canvas,
                     double near_m, int margin, std::vector<Rect>& rects) {
  const int w = canvas.width;
  const int h = canvas.height;
  {
    const Eigen::Vector3d extent = hi - lo;
    Eigen::Index axis = 0;
    extent.maxCoeff(&axis);
    double others = 0.0;
    for (Eigen::Index k = 0; k < 3; ++k) {
      if (k != axis) others = std::max(others, extent[k]);
    }
    const int slices =
        others > 0.0 ? std::clamp(static_cast<int>(std::ceil(extent[axis] / others)), 1, 48) : 1;
    for (int s = 0; s < slices; ++s) {
      Eigen::Vector3d slo = lo;
      Eigen::Vector3d shi = hi;
      slo[axis] = lo[axis] + extent[axis] * s / slices;
      shi[axis] = lo[axis] + extent[axis] * (s + 1) / slices;
      double u_min = 1e300;
      double v_min = 1e300;
      double u_max = -1e300;
      double v_max = -1e300;
      int in_front = 0;
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d p_link((corner & 1) != 0 ? shi.x() : slo.x(),
                                     (corner & 2) != 0 ? shi.y() : slo.y(),
                                     (corner & 4) != 0 ? shi.z() : slo.z());
        const Eigen::Vector3d p = T_eye_link * p_link;
        if (p.z() <= near_m) continue;
        ++in_front;
        const double u = canvas.K.fx * p.x() / p.z() + canvas.K.cx;
        const double v = canvas.K.fy * p.y() / p.z() + canvas.K.cy;
        u_min = std::min(u_min, u);
        u_max = std::max(u_max, u);
        v_min = std::min(v_min, v);
        v_max = std::max(v_max, v);
      }
      if (in_front == 0) continue;  // wholly behind the near plane: nothing drawn
      if (in_front < 8) {           // crosses the near plane: its projection is unbounded
        rects.push_back({0, 0, w, h});
        continue;
      }
      const double big = 1e7;  // keeps the int conversion defined for points near z = near
      const Rect r = clip(Rect{static_cast<int>(std::floor(std::max(u_min, -big))) - margin,
                               static_cast<int>(std::floor(std::max(v_min, -big))) - margin,
                               static_cast<int>(std::ceil(std::min(u_max, big))) + margin + 1,
                               static_cast<int>(std::ceil(std::min(v_max, big))) + margin + 1},
                          w, h);
      if (!r.empty()) rects.push_back(r);
    }
  }
}

Rect intersection(const Rect& a, const Rect& b) {
  return {std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
}

/// Merges rectangles whose bounding rectangle adds at most 15 % to the pixels they cover
/// (fewer draw calls for hardly more pixels). Each merged rectangle remembers the pixels its parts
/// cover, so that a diagonal staircase stays a staircase instead of growing into its bounding box.
void mergeRects(std::vector<Rect>& rects) {
  std::vector<double> covered;
  for (const Rect& r : rects)
    covered.push_back(static_cast<double>(r.area()));
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < rects.size() && !merged; ++i) {
      for (std::size_t j = i + 1; j < rects.size() && !merged; ++j) {
        const Rect u = unite(rects[i], rects[j]);
        const double both =
            covered[i] + covered[j] - static_cast<double>(intersection(rects[i], rects[j]).area());
        if (static_cast<double>(u.area()) <= 1.15 * both) {
          rects[i] = u;
          covered[i] = both;
          rects.erase(rects.begin() + static_cast<std::ptrdiff_t>(j));
          covered.erase(covered.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
        }
      }
    }
  }
}

/// The parts of a not covered by b (up to four rectangles).
void subtract(const Rect& a, const Rect& b, std::vector<Rect>& out) {
  if (!intersects(a, b)) {
    out.push_back(a);
    return;
  }
  if (b.y0 > a.y0) out.push_back({a.x0, a.y0, a.x1, b.y0});
  if (b.y1 < a.y1) out.push_back({a.x0, b.y1, a.x1, a.y1});
  const int y0 = std::max(a.y0, b.y0);
  const int y1 = std::min(a.y1, b.y1);
  if (b.x0 > a.x0) out.push_back({a.x0, y0, b.x0, y1});
  if (b.x1 < a.x1) out.push_back({b.x1, y0, a.x1, y1});
}

/// Disjoint rectangles covering the union of `rects` (each display pixel composited once).
std::vector<Rect> disjoint(const std::vector<Rect>& rects) {
  std::vector<Rect> done;
  for (const Rect& r : rects) {
    std::vector<Rect> pieces{r};
    for (const Rect& d : done) {
      std::vector<Rect> next;
      for (const Rect& p : pieces)
        subtract(p, d, next);
      pieces = std::move(next);
    }
    done.insert(done.end(), pieces.begin(), pieces.end());
  }
  return done;
}

/// The same field of view at `scale` times the resolution (pixel centres map as (u + 0.5) s - 0.5).
camera::PinholeCanvas scaledCanvas(const camera::PinholeCanvas& canvas, double scale) {
  if (scale == 1.0) return canvas;
  camera::PinholeCanvas out = canvas;
  out.width = static_cast<int>(std::ceil(canvas.width * scale));
  out.height = static_cast<int>(std::ceil(canvas.height * scale));
  out.K.fx = canvas.K.fx * scale;
  out.K.fy = canvas.K.fy * scale;
  out.K.cx = (canvas.K.cx + 0.5) * scale - 0.5;
  out.K.cy = (canvas.K.cy + 0.5) * scale - 0.5;
  return out;
}

}  // namespace sarpd::render::detail
