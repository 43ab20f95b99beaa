#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/tracking/tool_raster.hpp>

namespace sarpd::tracking {

namespace {

constexpr const char* kOptions = "ToolRasterOptions";

/// A vertex after projection: pixel, depth (m) and its headlight shade.
struct ScreenVertex {
  float u = 0.0F;
  float v = 0.0F;
  float z = 0.0F;
  float shade = 0.0F;
  bool valid = false;
};

double radialFactor(const camera::Distortion& D, double r2) {
  const auto& k = D.k;
  return (1.0 + r2 * (k[0] + r2 * (k[1] + r2 * k[4]))) /
         (1.0 + r2 * (k[5] + r2 * (k[6] + r2 * k[7])));
}

}  // namespace

void ToolRasterOptions::validate() const {
  if (!(std::isfinite(near_m) && near_m > 0.0))
    throw Error::inOptions(kOptions, "near_m",
                           fmt::format("must be finite and > 0, got {}", near_m));
  const auto level = [](const char* field, double v) {
    if (!(std::isfinite(v) && v >= 1.0 && v <= 255.0))
      throw Error::inOptions(kOptions, field, fmt::format("must be in [1, 255], got {}", v));
  };
  level("lit_level", lit_level);
  level("grazing_level", grazing_level);
}

bool ToolRaster::visible(const geometry::Vec2& uv, double z_m, double tolerance_m) const {
  if (roi.empty() || !uv.allFinite()) return false;
  const cv::Point p(static_cast<int>(std::lround(uv.x())) - roi.x,
                    static_cast<int>(std::lround(uv.y())) - roi.y);
  if (p.x < 0 || p.y < 0 || p.x >= roi.width || p.y >= roi.height) return false;
  return z_m <= static_cast<double>(depth.at<float>(p)) + tolerance_m;
}

double monotoneRadius(const camera::Distortion& D, double r_cap) {
  // d/dr (r radial(r)) > 0, checked on a fine grid: the first step that does not grow ends it.
  constexpr double kStep = 1e-3;
  double previous = 0.0;
  for (double r = kStep; r <= r_cap; r += kStep) {
    const double f = radialFactor(D, r * r);
    const double mapped = r * f;
    if (!(f > 0.0) || !(mapped > previous)) return r - kStep;
    previous = mapped;
  }
  return r_cap;
}

ToolRasterizer::ToolRasterizer(std::vector<render::ToolPartMesh> parts, ToolRasterOptions options)
    : parts_(std::move(parts)), options_(options) {
  options_.validate();
  if (parts_.empty()) throw Error("ToolRasterizer: the tool has no parts");
  if (parts_.size() > 254) throw Error("ToolRasterizer: at most 254 parts");
  for (const auto& part : parts_) {
    try {
      part.mesh_link.validate();
    } catch (const Error& e) {
      throw Error(fmt::format("ToolRasterizer: part '{}': {}", part.name, e.what()));
    }
  }
}

ToolRaster ToolRasterizer::draw(const camera::CameraModel& camera, const geometry::Pose& T_cam_base,
                                const kinematics::PsmFk& fk, int margin_px, cv::Rect clip) const {
  return draw(camera, monotoneRadius(camera.D), T_cam_base, fk, margin_px, clip);
}

ToolRaster ToolRasterizer::draw(const camera::CameraModel& camera, double monotone_radius,
                                const geometry::Pose& T_cam_base, const kinematics::PsmFk& fk,
                                int margin_px, cv::Rect clip) const {
  ToolRaster out;
  const double r_max = monotone_radius;
  std::vector<std::vector<ScreenVertex>> projected(parts_.size());
  double u_min = std::numeric_limits<double>::infinity();
  double v_min = u_min;
  double u_max = -u_min;
  double v_max = -u_min;
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    const render::Mesh& mesh = parts_[p].mesh_link;
    const geometry::Pose T_cam_link = T_cam_base * fk.link(parts_[p].link);
    if (!T_cam_link.matrix().allFinite()) continue;
    const Eigen::Matrix3d R = T_cam_link.linear();
    auto& vertices = projected[p];
    vertices.resize(mesh.positions.size());
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
      const geometry::Vec3 p_cam = T_cam_link * mesh.positions[i].cast<double>();
      ScreenVertex& s = vertices[i];
      if (p_cam.z() < options_.near_m) continue;
      const geometry::Vec2 xy = p_cam.head<2>() / p_cam.z();
      if (xy.norm() > r_max) continue;
      const auto uv = camera::project(camera, p_cam);
      if (!uv) continue;
      const geometry::Vec3 n = R * mesh.normals[i].cast<double>();
      // Headlight: the camera looks along p_cam; |cos| lights both faces of open meshes.
      const double c = std::abs(n.dot(p_cam.normalized()));
      s = {static_cast<float>(uv->x()), static_cast<float>(uv->y()), static_cast<float>(p_cam.z()),
           static_cast<float>(options_.grazing_level +
                              (options_.lit_level - options_.grazing_level) * c),
           true};
      u_min = std::min(u_min, uv->x());
      u_max = std::max(u_max, uv->x());
      v_min = std::min(v_min, uv->y());
      v_max = std::max(v_max, uv->y());
    }
  }
  if (!(u_min <= u_max)) return out;
  const cv::Rect image(0, 0, camera.width, camera.height);
  const int x0 = static_cast<int>(std::floor(std::max(u_min, -1e6))) - margin_px;
  const int y0 = static_cast<int>(std::floor(std::max(v_min, -1e6))) - margin_px;
  const int x1 = static_cast<int>(std::ceil(std::min(u_max, 1e6))) + margin_px + 1;
  const int y1 = static_cast<int>(std::ceil(std::min(v_max, 1e6))) + margin_px + 1;
  out.roi = cv::Rect(cv::Point(x0, y0), cv::Point(x1, y1)) & image;
  if (!clip.empty()) out.roi &= clip;
  if (out.roi.empty()) return out;
  out.shade = cv::Mat::zeros(out.roi.size(), CV_8UC1);
  out.part = cv::Mat::zeros(out.roi.size(), CV_8UC1);
  out.depth = cv::Mat(out.roi.size(), CV_32FC1, cv::Scalar(std::numeric_limits<float>::infinity()));
  cv::Mat& depth = out.depth;
  const float ox = static_cast<float>(out.roi.x);
  const float oy = static_cast<float>(out.roi.y);
  const int w = out.roi.width;
  const int h = out.roi.height;

  for (std::size_t p = 0; p < parts_.size(); ++p) {
    const auto& vertices = projected[p];
    if (vertices.empty()) continue;
    const auto& indices = parts_[p].mesh_link.indices;
    const auto label = static_cast<std::uint8_t>(p + 1);
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
      const ScreenVertex& a = vertices[indices[t]];
      const ScreenVertex& b = vertices[indices[t + 1]];
      const ScreenVertex& c = vertices[indices[t + 2]];
      if (!a.valid || !b.valid || !c.valid) continue;
      // Pixel centres at integers (OpenCV); the roi's origin moved to (0, 0).
      const float ax = a.u - ox, ay = a.v - oy;
      const float bx = b.u - ox, by = b.v - oy;
      const float cx = c.u - ox, cy = c.v - oy;
      const float area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
      if (std::abs(area) < 1e-6F) continue;  // edge-on: no pixel centre inside
      const int px0 = std::max(0, static_cast<int>(std::ceil(std::min({ax, bx, cx}))));
      const int px1 = std::min(w - 1, static_cast<int>(std::floor(std::max({ax, bx, cx}))));
      const int py0 = std::max(0, static_cast<int>(std::ceil(std::min({ay, by, cy}))));
      const int py1 = std::min(h - 1, static_cast<int>(std::floor(std::max({ay, by, cy}))));
      if (px0 > px1 || py0 > py1) continue;
      const float inv_area = 1.0F / area;
      // Along a row each weight times the area is linear in x: K + beta x. The row's pixels are
      // scanned only where all three can be >= 0, found in double with a margin (delta, in
      // px^2) some 20 times the float test's rounding, so that the test below still decides
      // every pixel (the raster is unchanged) but a long thin triangle (a shaft's side) is not
      // scanned over its whole bounding box.
      const double sign = area > 0.0F ? 1.0 : -1.0;
      const double extent = std::max({std::abs(ax), std::abs(ay), std::abs(bx), std::abs(by),
                                      std::abs(cx), std::abs(cy)}) +
                            static_cast<double>(w + h);
      const double delta =
          1.0 + 1e-5 * extent * extent + 1e-5 * std::abs(static_cast<double>(area));
      for (int y = py0; y <= py1; ++y) {
        const float fy = static_cast<float>(y);
        const double dy = fy;
        double lo = px0;
        double hi = px1;
        const auto bound = [&](double k, double beta) {
          k *= sign;
          beta *= sign;
          if (std::abs(beta) < 1e-9) {
            if (k < -delta) hi = lo - 2.0;  // never >= 0 on this row
            return;
          }
          const double x = (-delta - k) / beta;
          if (beta > 0.0)
            lo = std::max(lo, x);
          else
            hi = std::min(hi, x);
        };
        const double ka = double{bx} * (double{cy} - dy) - double{cx} * (double{by} - dy);
        const double kb = double{cx} * (double{ay} - dy) - double{ax} * (double{cy} - dy);
        bound(ka, double{by} - double{cy});
        bound(kb, double{cy} - double{ay});
        bound(static_cast<double>(area) - ka - kb, double{ay} - double{by});
        if (!(lo <= hi)) continue;
        const int x_from = std::max(px0, static_cast<int>(std::ceil(lo)) - 1);
        const int x_to = std::min(px1, static_cast<int>(std::floor(hi)) + 1);
        auto* depth_row = depth.ptr<float>(y);
        auto* shade_row = out.shade.ptr<std::uint8_t>(y);
        auto* part_row = out.part.ptr<std::uint8_t>(y);
        for (int x = x_from; x <= x_to; ++x) {
          const float fx = static_cast<float>(x);
          // Barycentric weights of a, b, c; same sign as the area inside the triangle.
          const float wa = ((bx - fx) * (cy - fy) - (by - fy) * (cx - fx)) * inv_area;
          const float wb = ((cx - fx) * (ay - fy) - (cy - fy) * (ax - fx)) * inv_area;
          const float wc = 1.0F - wa - wb;
          if (wa < 0.0F || wb < 0.0F || wc < 0.0F) continue;
          const float z = wa * a.z + wb * b.z + wc * c.z;
          if (z >= depth_row[x]) continue;
          depth_row[x] = z;
          const float s = wa * a.shade + wb * b.shade + wc * c.shade;
          shade_row[x] = static_cast<std::uint8_t>(std::clamp(s, 1.0F, 255.0F));
          part_row[x] = label;
        }
      }
    }
  }
  return out;
}

}  // namespace sarpd::tracking
