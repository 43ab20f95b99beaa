// Coarse-to-fine search of a gradient template in response maps (template_match.hpp).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/tracking/template_match.hpp>

namespace sarpd::tracking {

namespace {

constexpr const char* kOptions = "MatchOptions";
/// A window larger than any endoscope image is a caller's bug, not a search.
constexpr int kMaxRadius = 4096;

/// Sum of the responses of the features with the reference pixel at (x, y) (image pixels);
/// features outside the maps give nothing.
class Scorer {
 public:
  Scorer(const std::array<cv::Mat, kOrientationBins>& maps, cv::Rect roi, const GradientTemplate& t)
      : maps_(maps), roi_(roi), t_(t) {}

  [[nodiscard]] double operator()(int x, int y) const {
    const int lx = x - roi_.x;
    const int ly = y - roi_.y;
    // The usual case, every feature inside: no bounds checks.
    const bool inside = lx + t_.extent.x >= 0 && ly + t_.extent.y >= 0 &&
                        lx + t_.extent.x + t_.extent.width <= roi_.width &&
                        ly + t_.extent.y + t_.extent.height <= roi_.height;
    int sum = 0;
    for (const TemplateFeature& f : t_.features) {
      const int u = lx + f.dx;
      const int v = ly + f.dy;
      if (!inside && (u < 0 || v < 0 || u >= roi_.width || v >= roi_.height)) continue;
      sum += maps_[f.bin].ptr<std::uint8_t>(v)[u];
    }
    return sum;
  }

  /// The scores at every position of `block` (image pixels), row-major: operator() at each,
  /// computed a row of positions at a time so that the inner loop reads a map's row in order.
  void scores(cv::Rect block, std::vector<double>& out) const {
    out.assign(static_cast<std::size_t>(block.area()), 0.0);
    std::vector<int> sum(static_cast<std::size_t>(block.width));
    for (int r = 0; r < block.height; ++r) {
      std::fill(sum.begin(), sum.end(), 0);
      const int ly = block.y + r - roi_.y;
      for (const TemplateFeature& f : t_.features) {
        const int v = ly + f.dy;
        if (v < 0 || v >= roi_.height) continue;
        // The positions of the row whose feature pixel u = u0 + k is inside the maps.
        const int u0 = block.x - roi_.x + f.dx;
        const int first = std::max(0, -u0);
        const int last = std::min(block.width, roi_.width - u0);
        const std::uint8_t* row = maps_[f.bin].ptr<std::uint8_t>(v) + u0;
        for (int k = first; k < last; ++k)
          sum[static_cast<std::size_t>(k)] += row[k];
      }
      std::copy(sum.begin(), sum.end(), out.begin() + static_cast<std::ptrdiff_t>(r) * block.width);
    }
  }

 private:
  const std::array<cv::Mat, kOrientationBins>& maps_;
  cv::Rect roi_;
  const GradientTemplate& t_;
};

/// For the sub-pixel refinement: the normalised correlation of the template's edge gradients
/// with the image's, sum |t . g| / sqrt(sum |t|^2 sum |g|^2) (absolute: an edge's polarity
/// differs between the render on black and the image). By Cauchy-Schwarz it is largest where the
/// image's gradients are the template's up to a scale, and it is smooth, unlike the quantised
/// score, which is flat over the edges' width plus T.
class GradientScorer {
 public:
  GradientScorer(const ResponseMaps& maps, const GradientTemplate& t)
      : gradient_(maps.gradient), norm2_(maps.gradient_norm2), roi_(maps.roi), t_(t) {
    // Maps put together by hand may lack the squared norms.
    if (norm2_.size() != gradient_.size() || norm2_.type() != CV_32SC1)
      norm2_ = gradientNorm2(gradient_);
    // Each orientation weighs the same in all: a tool's patch is mostly long parallel edges (the
    // shaft, the jaws), which make a ridge along them; the few across (a tip, the joint) place
    // the top on it, and counted by pixels they would hardly count.
    std::array<int, kOrientationBins> count{};
    bins_.reserve(t.edges.size());
    for (const TemplateEdgePixel& e : t.edges) {
      const float degrees = cv::fastAtan2(e.gy, e.gx);
      bins_.push_back(static_cast<int>(degrees * (16.0f / 360.0f)) & 7);
      ++count[bins_.back()];
    }
    for (int b = 0; b < kOrientationBins; ++b)
      weight_[b] = count[b] > 0 ? 1.0 / count[b] : 0.0;
  }

  /// The scores at every position of `block` (image pixels), row-major; the edges that fall
  /// outside the maps give nothing. A row of positions at a time: their sums are independent
  /// and go side by side. The products are exact in int (Sobel values of 8 bits are at most
  /// 1020), each position's sums are taken edge by edge in the template's order.
  void scores(cv::Rect block, std::vector<double>& out) const {
    out.assign(static_cast<std::size_t>(block.area()), 0.0);
    const auto width = static_cast<std::size_t>(block.width);
    std::vector<double> dot(width);
    std::vector<double> g2(width);
    std::vector<double> t2(width);
    for (int r = 0; r < block.height; ++r) {
      std::fill(dot.begin(), dot.end(), 0.0);
      std::fill(g2.begin(), g2.end(), 0.0);
      std::fill(t2.begin(), t2.end(), 0.0);
      const int ly = block.y + r - roi_.y;
      for (std::size_t i = 0; i < t_.edges.size(); ++i) {
        const TemplateEdgePixel& e = t_.edges[i];
        const int v = ly + e.dy;
        if (v < 0 || v >= roi_.height) continue;
        // The positions of the row whose edge pixel u = u0 + k is inside the maps.
        const int u0 = block.x - roi_.x + e.dx;
        const int first = std::max(0, -u0);
        const int last = std::min(block.width, roi_.width - u0);
        const std::int16_t* g =
            gradient_.ptr<std::int16_t>(v) + 2 * static_cast<std::ptrdiff_t>(u0);
        const std::int32_t* n2 = norm2_.ptr<std::int32_t>(v) + u0;
        const int tx = e.gx;
        const int ty = e.gy;
        const double w = weight_[bins_[i]];
        const double te = w * static_cast<double>(tx * tx + ty * ty);
        for (int k = first; k < last; ++k) {
          const auto j = static_cast<std::size_t>(k);
          dot[j] += w * static_cast<double>(std::abs(tx * g[2 * k] + ty * g[2 * k + 1]));
          g2[j] += w * static_cast<double>(n2[k]);
          t2[j] += te;
        }
      }
      double* o = out.data() + static_cast<std::ptrdiff_t>(r) * block.width;
      for (std::size_t j = 0; j < width; ++j)
        o[j] = g2[j] > 0.0 && t2[j] > 0.0 ? dot[j] / std::sqrt(t2[j] * g2[j]) : 0.0;
    }
  }

 private:
  const cv::Mat& gradient_;
  cv::Mat norm2_;
  cv::Rect roi_;
  const GradientTemplate& t_;
  std::vector<int> bins_;
  std::array<double, kOrientationBins> weight_{};
};

struct Peak {
  int x = 0;
  int y = 0;
  double score = -1.0;
};

int chebyshev(const Peak& a, const Peak& b) {
  return std::max(std::abs(a.x - b.x), std::abs(a.y - b.y));
}

/// The best position at step 1 in the square of half-size `reach` around `p`, inside `window`
/// and, when `away_from` is given, at least `radius` from it. Ties go to the first in raster
/// order.
template <typename Score>
Peak refine(const Score& score, const Peak& p, int reach, cv::Rect window,
            const Peak* away_from = nullptr, int radius = 0) {
  const cv::Rect block = cv::Rect(p.x - reach, p.y - reach, 2 * reach + 1, 2 * reach + 1) & window;
  std::vector<double> s;
  score.scores(block, s);
  Peak best;
  for (int y = block.y, i = 0; y < block.br().y; ++y)
    for (int x = block.x; x < block.br().x; ++x, ++i) {
      const Peak q{x, y, 0};
      if (away_from != nullptr && chebyshev(q, *away_from) < radius) continue;
      if (s[static_cast<std::size_t>(i)] > best.score)
        best = {x, y, s[static_cast<std::size_t>(i)]};
    }
  return best;
}

/// The sub-pixel top of `score` near the integer maximum `top`: the quadratic surface fitted
/// (least squares) to the 3x3 scores around it, and along each of its principal directions that
/// curves down the Newton step to the top. Not two parabolas along x and y: a template mostly on
/// parallel edges (a shaft) gives a ridge across the axes, whose top those miss by up to a
/// pixel; and not the vertex itself, which a flat direction throws far. When the top is more
/// than half a pixel away the fit moves to the pixel nearest to it (twice at most).
template <typename Score>
cv::Point2d subPixelTop(const Score& score, cv::Point top) {
  cv::Point c = top;
  Eigen::Vector2d step = Eigen::Vector2d::Zero();
  for (int move = 0; move < 3; ++move) {
    // f = k0 + k1 x + k2 y + k3 x^2 + k4 xy + k5 y^2 on x, y in {-1, 0, 1}.
    Eigen::Matrix<double, 9, 6> A;
    Eigen::Matrix<double, 9, 1> f;
    std::vector<double> s;
    score.scores(cv::Rect(c.x - 1, c.y - 1, 3, 3), s);
    int i = 0;
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x, ++i) {
        A.row(i) << 1.0, x, y, x * x, x * y, y * y;
        f(i) = s[static_cast<std::size_t>(i)];
      }
    const Eigen::Matrix<double, 6, 1> k = (A.transpose() * A).ldlt().solve(A.transpose() * f);
    Eigen::Matrix2d H;
    H << 2.0 * k(3), k(4), k(4), 2.0 * k(5);
    const Eigen::Vector2d g(k(1), k(2));
    // Along each principal direction of the surface, the Newton step to its top where it curves
    // down (none along a direction where it does not), at most a pixel.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(H);
    step.setZero();
    for (int d = 0; d < 2; ++d) {
      const double lambda = eig.eigenvalues()(d);
      const Eigen::Vector2d e = eig.eigenvectors().col(d);
      if (lambda < 0.0) step += std::clamp(-g.dot(e) / lambda, -1.0, 1.0) * e;
    }
    // A top more than half a pixel away: fit again around the pixel nearest to it.
    const cv::Point next(static_cast<int>(std::lround(step.x())),
                         static_cast<int>(std::lround(step.y())));
    if (next == cv::Point(0, 0) || move == 2) break;
    c += next;
  }
  return {c.x + std::clamp(step.x(), -0.5, 0.5), c.y + std::clamp(step.y(), -0.5, 0.5)};
}

}  // namespace

void MatchOptions::validate() const {
  if (!(std::isfinite(threshold) && threshold >= 0.0 && threshold <= 1.0))
    throw Error::inOptions(kOptions, "threshold",
                           fmt::format("must be in [0, 1], got {}", threshold));
  if (coarse_step < 0 || coarse_step > 64)
    throw Error::inOptions(
        kOptions, "coarse_step",
        fmt::format("must be in [0, 64] (0 = the spreading), got {}", coarse_step));
  if (refined_candidates < 1 || refined_candidates > 64)
    throw Error::inOptions(kOptions, "refined_candidates",
                           fmt::format("must be in [1, 64], got {}", refined_candidates));
  if (ambiguity_radius_px < 1 || ambiguity_radius_px > kMaxRadius)
    throw Error::inOptions(
        kOptions, "ambiguity_radius_px",
        fmt::format("must be in [1, {}], got {}", kMaxRadius, ambiguity_radius_px));
}

std::string_view toString(MatchStatus status) {
  switch (status) {
    case MatchStatus::kFound:
      return "found";
    case MatchStatus::kBelowThreshold:
      return "below threshold";
    case MatchStatus::kOutsideMaps:
      return "search window outside the response maps";
    case MatchStatus::kEmptyTemplate:
      return "empty template";
  }
  return "unknown";
}

cv::Rect searchRegion(const GradientTemplate& templ, cv::Point2d predicted_anchor_px,
                      int search_radius_px) {
  if (!(std::isfinite(predicted_anchor_px.x) && std::isfinite(predicted_anchor_px.y)) ||
      search_radius_px < 0 || search_radius_px > kMaxRadius)
    return {};
  const int cx = static_cast<int>(std::lround(predicted_anchor_px.x - templ.anchor_offset.x));
  const int cy = static_cast<int>(std::lround(predicted_anchor_px.y - templ.anchor_offset.y));
  const cv::Rect window(cx - search_radius_px, cy - search_radius_px, 2 * search_radius_px + 1,
                        2 * search_radius_px + 1);
  if (templ.empty()) return window;
  // Two more pixels each side for the sub-pixel fit's neighbours (it may move by one).
  return {window.x + templ.extent.x - 2, window.y + templ.extent.y - 2,
          window.width + templ.extent.width + 3, window.height + templ.extent.height + 3};
}

MatchResult matchTemplate(const ResponseMaps& maps, const GradientTemplate& templ,
                          cv::Point2d predicted_anchor_px, int search_radius_px,
                          const MatchOptions& options) {
  options.validate();
  if (!(std::isfinite(predicted_anchor_px.x) && std::isfinite(predicted_anchor_px.y)) ||
      std::abs(predicted_anchor_px.x) > 1e6 || std::abs(predicted_anchor_px.y) > 1e6)
    throw Error(fmt::format("matchTemplate: the predicted anchor must be finite, got ({}, {})",
                            predicted_anchor_px.x, predicted_anchor_px.y));
  if (search_radius_px < 0 || search_radius_px > kMaxRadius)
    throw Error(fmt::format("matchTemplate: the search radius must be in [0, {}], got {}",
                            kMaxRadius, search_radius_px));
  MatchResult result;
  if (templ.empty()) {
    result.status = MatchStatus::kEmptyTemplate;
    return result;
  }
  // The search is over the reference pixel (the anchor rounded when the template was cut).
  const int cx = static_cast<int>(std::lround(predicted_anchor_px.x - templ.anchor_offset.x));
  const int cy = static_cast<int>(std::lround(predicted_anchor_px.y - templ.anchor_offset.y));
  const cv::Rect window = cv::Rect(cx - search_radius_px, cy - search_radius_px,
                                   2 * search_radius_px + 1, 2 * search_radius_px + 1) &
                          maps.roi;
  if (maps.empty() || window.empty()) return result;

  const Scorer spread(maps.spread, maps.roi, templ);
  const GradientScorer fine(maps, templ);
  const int step = options.coarse_step > 0 ? options.coarse_step : std::max(1, maps.spreading);

  // Coarse grid, its last row and column on the window's border so that nothing is left out.
  std::vector<Peak> grid;
  auto axis = [step](int from, int size) {
    std::vector<int> a;
    for (int v = from; v < from + size; v += step)
      a.push_back(v);
    if (a.back() != from + size - 1) a.push_back(from + size - 1);
    return a;
  };
  for (int y : axis(window.y, window.height))
    for (int x : axis(window.x, window.width))
      grid.push_back({x, y, spread(x, y)});
  std::stable_sort(grid.begin(), grid.end(),
                   [](const Peak& a, const Peak& b) { return a.score > b.score; });

  // The best few grid maxima, a step apart, refined at step 1 within a step around them.
  Peak best;
  std::vector<Peak> seeds;
  for (const Peak& g : grid) {
    if (static_cast<int>(seeds.size()) == options.refined_candidates) break;
    if (std::any_of(seeds.begin(), seeds.end(),
                    [&](const Peak& s) { return chebyshev(s, g) <= step; }))
      continue;
    seeds.push_back(g);
    const Peak r = refine(spread, g, step, window);
    if (r.score > best.score) best = r;
  }

  // The second peak: the best grid point far enough from the best, refined the same way.
  const int radius = options.ambiguity_radius_px;
  const auto second_seed = std::find_if(
      grid.begin(), grid.end(), [&](const Peak& g) { return chebyshev(g, best) >= radius; });
  if (second_seed != grid.end()) {
    const Peak second = refine(spread, *second_seed, step, window, &best, radius);
    result.second_score = std::max(0.0, second.score);
  }

  // Fine: the quantised score is flat over the edges' width plus T; the projected gradient peaks
  // on the edges' centres. Look for its top around the spread maximum, then its sub-pixel top.
  // The spread maximum may be any pixel of a plateau about (edge width + T) wide, the first in
  // raster order: look a step and a bit around it.
  const Peak top = refine(fine, best, step + 2, window);
  const cv::Point2d sub = subPixelTop(fine, {top.x, top.y});
  const double x =
      std::clamp(sub.x, static_cast<double>(window.x), static_cast<double>(window.br().x - 1));
  const double y =
      std::clamp(sub.y, static_cast<double>(window.y), static_cast<double>(window.br().y - 1));

  const double full =
      static_cast<double>(kMaxSimilarity) * static_cast<double>(templ.features.size());
  result.anchor_px = {x + templ.anchor_offset.x, y + templ.anchor_offset.y};
  result.score = spread(top.x, top.y) / full;
  result.second_score /= full;
  result.status =
      result.score >= options.threshold ? MatchStatus::kFound : MatchStatus::kBelowThreshold;
  return result;
}

}  // namespace sarpd::tracking
