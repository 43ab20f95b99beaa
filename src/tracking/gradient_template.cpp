// Template extraction from a rendered patch (gradient_template.hpp).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/tracking/gradient_template.hpp>

namespace sarpd::tracking {

namespace {

constexpr const char* kOptions = "TemplateOptions";

struct Candidate {
  int x = 0;  ///< pixel of the render
  int y = 0;
  int bin = 0;
  float magnitude = 0.0f;
};

/// The pixel step across an edge of each orientation bin (the gradient's direction, rounded).
const std::array<cv::Point, kOrientationBins> kAcross{
    {{1, 0}, {1, 1}, {1, 1}, {0, 1}, {0, 1}, {-1, 1}, {-1, 1}, {1, 0}}};

int binOf(std::uint8_t bits) {
  for (int b = 0; b < kOrientationBins; ++b)
    if (bits & (1u << b)) return b;
  return -1;
}

/// LINE-MOD's selectScatteredFeatures: strongest first, kept when at least `distance` from every
/// feature kept so far; when a pass over the candidates did not give enough, the distance shrinks
/// and the pass goes on (keeping what it has). Spread-out features make the score drop fast away
/// from the true position and not depend on one stretch of edge.
std::vector<Candidate> scattered(const std::vector<Candidate>& sorted, std::size_t wanted) {
  if (sorted.size() <= wanted) return sorted;
  std::vector<Candidate> kept;
  std::vector<bool> taken(sorted.size(), false);
  float distance = static_cast<float>(sorted.size()) / static_cast<float>(wanted) + 1.0f;
  while (kept.size() < wanted) {
    const float d2 = distance * distance;
    for (std::size_t i = 0; i < sorted.size() && kept.size() < wanted; ++i) {
      if (taken[i]) continue;
      const bool far = std::all_of(kept.begin(), kept.end(), [&](const Candidate& k) {
        const float dx = static_cast<float>(k.x - sorted[i].x);
        const float dy = static_cast<float>(k.y - sorted[i].y);
        return dx * dx + dy * dy >= d2;
      });
      if (!far) continue;
      kept.push_back(sorted[i]);
      taken[i] = true;
    }
    // At a distance of 1 every remaining candidate passes, so this ends.
    distance = std::max(1.0f, distance - 1.0f);
  }
  return kept;
}

}  // namespace

void TemplateOptions::validate() const {
  if (max_features < 1 || max_features > 4096)
    throw Error::inOptions(kOptions, "max_features",
                           fmt::format("must be in [1, 4096], got {}", max_features));
  if (min_features < 1 || min_features > max_features)
    throw Error::inOptions(
        kOptions, "min_features",
        fmt::format("must be in [1, max_features = {}], got {}", max_features, min_features));
  if (max_edge_pixels < 1 || max_edge_pixels > 65536)
    throw Error::inOptions(kOptions, "max_edge_pixels",
                           fmt::format("must be in [1, 65536], got {}", max_edge_pixels));
  if (!(std::isfinite(strong_threshold) && strong_threshold > 0.0f))
    throw Error::inOptions(kOptions, "strong_threshold",
                           fmt::format("must be finite and > 0, got {}", strong_threshold));
}

std::string_view toString(TemplateStatus status) {
  switch (status) {
    case TemplateStatus::kOk:
      return "ok";
    case TemplateStatus::kEmptyPatch:
      return "empty patch";
    case TemplateStatus::kTooFewFeatures:
      return "too few features";
  }
  return "unknown";
}

namespace {

void checkAnchor(cv::Point2d anchor_px) {
  if (!(std::isfinite(anchor_px.x) && std::isfinite(anchor_px.y)))
    throw Error(fmt::format("extractTemplate: the anchor must be finite, got ({}, {})", anchor_px.x,
                            anchor_px.y));
  if (std::abs(anchor_px.x) > 1e6 || std::abs(anchor_px.y) > 1e6)
    throw Error(fmt::format("extractTemplate: the anchor ({}, {}) is far outside any image",
                            anchor_px.x, anchor_px.y));
}

/// The patch grown by one pixel (the thinning's neighbours), clipped to the render.
cv::Rect aroundPatch(cv::Rect inside, cv::Size render_size) {
  return cv::Rect(inside.x - 1, inside.y - 1, inside.width + 2, inside.height + 2) &
         cv::Rect(cv::Point(0, 0), render_size);
}

/// The template from the gradient pass over `around` (the render's pixels of the patch, inside,
/// grown by one and clipped).
TemplateExtraction cut(const cv::Mat& quantized, const cv::Mat& magnitude, const cv::Mat& sobel,
                       cv::Rect around, cv::Rect inside, cv::Point2d anchor_px,
                       const TemplateOptions& options);

}  // namespace

TemplateExtraction extractTemplate(const cv::Mat& render, cv::Rect patch, cv::Point2d anchor_px,
                                   const GradientOptions& gradient,
                                   const TemplateOptions& options) {
  options.validate();
  checkAnchor(anchor_px);
  const cv::Rect inside = patch & cv::Rect(0, 0, render.cols, render.rows);
  if (render.empty() || inside.empty()) {
    (void)quantizeOrientations(render, patch, gradient);  // the type check
    return {};
  }
  const cv::Rect around = aroundPatch(inside, render.size());
  cv::Mat magnitude;
  cv::Mat sobel;
  const cv::Mat quantized = quantizeOrientations(render, around, gradient, &magnitude, &sobel);
  return cut(quantized, magnitude, sobel, around, inside, anchor_px, options);
}

RenderGradients renderGradients(const cv::Mat& render, cv::Rect roi,
                                const GradientOptions& gradient) {
  RenderGradients g;
  g.render_size = render.size();
  const cv::Rect inside = roi & cv::Rect(0, 0, render.cols, render.rows);
  const cv::Rect around = inside.empty() ? roi : aroundPatch(inside, render.size());
  g.quantized = quantizeOrientations(render, around, gradient, &g.magnitude, &g.sobel);
  if (!g.quantized.empty()) g.roi = around;
  return g;
}

TemplateExtraction extractTemplate(const RenderGradients& gradients, cv::Rect patch,
                                   cv::Point2d anchor_px, const TemplateOptions& options) {
  options.validate();
  checkAnchor(anchor_px);
  const cv::Rect inside = patch & cv::Rect(cv::Point(0, 0), gradients.render_size);
  if (inside.empty()) return {};
  const cv::Rect around = aroundPatch(inside, gradients.render_size);
  if ((around & gradients.roi) != around)
    throw Error(fmt::format(
        "extractTemplate: the patch needs the gradients of ({}, {}) {}x{}, which the pass over "
        "({}, {}) {}x{} does not hold",
        around.x, around.y, around.width, around.height, gradients.roi.x, gradients.roi.y,
        gradients.roi.width, gradients.roi.height));
  const cv::Rect in_roi = around - gradients.roi.tl();
  return cut(gradients.quantized(in_roi), gradients.magnitude(in_roi), gradients.sobel(in_roi),
             around, inside, anchor_px, options);
}

namespace {

TemplateExtraction cut(const cv::Mat& quantized, const cv::Mat& magnitude, const cv::Mat& sobel,
                       cv::Rect around, cv::Rect inside, cv::Point2d anchor_px,
                       const TemplateOptions& options) {
  TemplateExtraction out;
  std::vector<TemplateEdgePixel> edges;  // offsets from the render's origin for now

  // Candidates: strong pixels on the centre of their edge (a maximum of the magnitude along the
  // gradient, as Canny thins), so that the features sit where the image's edges peak.
  std::vector<Candidate> candidates;
  for (int y = inside.y - around.y; y < inside.y - around.y + inside.height; ++y) {
    const auto* q = quantized.ptr<std::uint8_t>(y);
    const auto* m = magnitude.ptr<float>(y);
    for (int x = inside.x - around.x; x < inside.x - around.x + inside.width; ++x) {
      if (q[x] == 0 || m[x] < options.strong_threshold) continue;
      const auto g = sobel.at<cv::Vec2s>(y, x);
      edges.push_back({around.x + x, around.y + y, g[0], g[1]});
      const int bin = binOf(q[x]);
      const cv::Point step = kAcross[bin];
      const cv::Point a(x + step.x, y + step.y);
      const cv::Point b(x - step.x, y - step.y);
      const cv::Rect all(0, 0, magnitude.cols, magnitude.rows);
      // Strict on one side only, so a two-pixel-wide top keeps one of its pixels.
      if (all.contains(a) && magnitude.at<float>(a) > m[x]) continue;
      if (all.contains(b) && magnitude.at<float>(b) >= m[x]) continue;
      candidates.push_back({around.x + x, around.y + y, bin, m[x]});
    }
  }
  out.candidates = static_cast<int>(candidates.size());
  if (out.candidates < options.min_features) {
    out.status = TemplateStatus::kTooFewFeatures;
    return out;
  }
  // Strongest first; ties in raster order, so the selection does not depend on the sort.
  std::stable_sort(
      candidates.begin(), candidates.end(),
      [](const Candidate& a, const Candidate& b) { return a.magnitude > b.magnitude; });
  const std::vector<Candidate> kept =
      scattered(candidates, static_cast<std::size_t>(options.max_features));

  GradientTemplate& t = out.templ;
  const int rx = static_cast<int>(std::lround(anchor_px.x));
  const int ry = static_cast<int>(std::lround(anchor_px.y));
  t.anchor_offset = {anchor_px.x - rx, anchor_px.y - ry};
  int x0 = kept.front().x;
  int x1 = x0;
  int y0 = kept.front().y;
  int y1 = y0;
  for (const Candidate& c : kept) {
    t.features.push_back({c.x - rx, c.y - ry, c.bin});
    x0 = std::min(x0, c.x);
    x1 = std::max(x1, c.x);
    y0 = std::min(y0, c.y);
    y1 = std::max(y1, c.y);
  }
  // Evenly thinned to at most max_edge_pixels (raster order: every k-th keeps them spread).
  const auto cap = static_cast<std::size_t>(options.max_edge_pixels);
  const std::size_t every = (edges.size() + cap - 1) / cap;
  for (std::size_t i = 0; i < edges.size(); i += std::max<std::size_t>(every, 1)) {
    const TemplateEdgePixel& e = edges[i];
    t.edges.push_back({e.dx - rx, e.dy - ry, e.gx, e.gy});
    x0 = std::min(x0, e.dx);
    x1 = std::max(x1, e.dx);
    y0 = std::min(y0, e.dy);
    y1 = std::max(y1, e.dy);
  }
  t.extent = cv::Rect(x0 - rx, y0 - ry, x1 - x0 + 1, y1 - y0 + 1);
  out.status = TemplateStatus::kOk;
  return out;
}

}  // namespace

}  // namespace sarpd::tracking
