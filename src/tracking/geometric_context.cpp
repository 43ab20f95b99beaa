// The geometric context of one tool's template matches (geometric_context.hpp).

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/tracking/geometric_context.hpp>

namespace sarpd::tracking {

using geometry::Vec2;

namespace {

constexpr const char* kOptions = "GeometricContextOptions";

void requirePositive(double v, const char* field) {
  if (!(std::isfinite(v) && v > 0.0))
    throw Error::inOptions(kOptions, field, fmt::format("must be finite and > 0, got {}", v));
}

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

Vec2 rotate(const Vec2& p, double c, double s) {
  return {c * p.x() - s * p.y(), s * p.x() + c * p.y()};
}

/// A common similarity hypothesis; the default is the pure translation.
struct Hypothesis {
  double scale = 1.0;
  double rotation = 0.0;
};

/// Does the pair with predicted vector p_ab and detected vector d_ab agree with the hypothesis?
bool agrees(const Vec2& p_ab, const Vec2& d_ab, const Hypothesis& h,
            const GeometricContextOptions& o) {
  const Vec2 e = h.scale * rotate(p_ab, std::cos(h.rotation), std::sin(h.rotation));
  if ((d_ab - e).norm() <= o.pixel_tolerance_px) return true;
  const double ne = e.norm();
  const double nd = d_ab.norm();
  if (!(ne > 1e-9 && nd > 1e-9)) return false;
  if (std::abs(nd / ne - 1.0) > o.max_scale_deviation) return false;
  return std::abs(std::atan2(cross(e, d_ab), e.dot(d_ab))) <= o.max_angle_difference_rad;
}

/// Maximum clique with the largest score sum (Bron-Kerbosch with pivoting on bit masks).
class CliqueSearch {
 public:
  CliqueSearch(const std::array<std::uint64_t, kMaxContextDetections>& adjacency,
               const std::vector<double>& scores)
      : adj_(adjacency), scores_(scores) {}

  void run(std::uint64_t candidates) { expand(0, candidates, 0); }
  [[nodiscard]] std::uint64_t best() const { return best_; }
  [[nodiscard]] int bestSize() const { return best_size_; }
  [[nodiscard]] double bestScore() const { return best_score_; }

 private:
  void expand(std::uint64_t R, std::uint64_t P, std::uint64_t X) {
    if (std::popcount(R | P) < best_size_) return;  // cannot beat the best, not even tie it
    if (P == 0) {
      if (X == 0) consider(R);
      return;
    }
    // Pivot: the vertex of P | X with the most neighbours in P.
    int pivot = -1;
    int most = -1;
    for (std::uint64_t m = P | X; m != 0; m &= m - 1) {
      const int u = std::countr_zero(m);
      const int c = std::popcount(P & adj_[static_cast<std::size_t>(u)]);
      if (c > most) {
        most = c;
        pivot = u;
      }
    }
    for (std::uint64_t m = P & ~adj_[static_cast<std::size_t>(pivot)]; m != 0; m &= m - 1) {
      const int v = std::countr_zero(m);
      const std::uint64_t bit = std::uint64_t{1} << v;
      const std::uint64_t nv = adj_[static_cast<std::size_t>(v)];
      expand(R | bit, P & nv, X & nv);
      P &= ~bit;
      X |= bit;
    }
  }

  void consider(std::uint64_t R) {
    const int size = std::popcount(R);
    double score = 0.0;
    for (std::uint64_t m = R; m != 0; m &= m - 1)
      score += scores_[static_cast<std::size_t>(std::countr_zero(m))];
    if (size > best_size_ || (size == best_size_ && score > best_score_)) {
      best_ = R;
      best_size_ = size;
      best_score_ = score;
    }
  }

  const std::array<std::uint64_t, kMaxContextDetections>& adj_;
  const std::vector<double>& scores_;
  std::uint64_t best_ = 0;
  int best_size_ = 0;
  double best_score_ = -std::numeric_limits<double>::infinity();
};

/// Least-squares fit of the detections in `set` (a similarity, or a translation).
Similarity2 fitSet(std::span<const ContextDetection> dets, const std::vector<std::size_t>& set,
                   double min_spread_px) {
  Similarity2 fit;
  if (set.empty()) return fit;
  Vec2 pc = Vec2::Zero();
  Vec2 dc = Vec2::Zero();
  for (std::size_t i : set) {
    pc += dets[i].predicted_px;
    dc += dets[i].detected_px;
  }
  pc /= static_cast<double>(set.size());
  dc /= static_cast<double>(set.size());
  double a = 0.0;  // sum of P . D
  double b = 0.0;  // sum of P x D
  double pp = 0.0;
  for (std::size_t i : set) {
    const Vec2 P = dets[i].predicted_px - pc;
    const Vec2 D = dets[i].detected_px - dc;
    a += P.dot(D);
    b += cross(P, D);
    pp += P.squaredNorm();
  }
  // Too little extent to fix a scale and a rotation better than the tolerance: a translation.
  const double spread = std::sqrt(pp / static_cast<double>(set.size()));
  if (set.size() < 2 || !(spread >= min_spread_px) || !(std::hypot(a, b) > 1e-12)) {
    fit.translation = dc - pc;
    return fit;
  }
  // 2D Umeyama: the rotation maximises sum P . R^T D, the scale is the projection on it.
  fit.translation_only = false;
  fit.rotation_rad = std::atan2(b, a);
  fit.scale = std::hypot(a, b) / pp;
  fit.translation =
      dc - fit.scale * rotate(pc, std::cos(fit.rotation_rad), std::sin(fit.rotation_rad));
  return fit;
}

}  // namespace

void GeometricContextOptions::validate() const {
  requirePositive(max_angle_difference_rad, "max_angle_difference_rad");
  if (!(max_angle_difference_rad < 3.14159))
    throw Error::inOptions(kOptions, "max_angle_difference_rad",
                           fmt::format("must be below pi, got {}", max_angle_difference_rad));
  requirePositive(max_scale_deviation, "max_scale_deviation");
  if (!(std::isfinite(pixel_tolerance_px) && pixel_tolerance_px >= 0.0))
    throw Error::inOptions(kOptions, "pixel_tolerance_px",
                           fmt::format("must be finite and >= 0, got {}", pixel_tolerance_px));
  if (!(std::isfinite(max_common_rotation_rad) && max_common_rotation_rad >= 0.0))
    throw Error::inOptions(kOptions, "max_common_rotation_rad",
                           fmt::format("must be finite and >= 0, got {}", max_common_rotation_rad));
  if (!(std::isfinite(max_common_scale_change) && max_common_scale_change >= 0.0))
    throw Error::inOptions(kOptions, "max_common_scale_change",
                           fmt::format("must be finite and >= 0, got {}", max_common_scale_change));
  if (min_support < 1) throw Error::inOptions(kOptions, "min_support", "must be at least 1, got 0");
}

std::string_view contextVerdictName(ContextVerdict verdict) {
  switch (verdict) {
    case ContextVerdict::kKept:
      return "kept";
    case ContextVerdict::kInconsistent:
      return "inconsistent";
    case ContextVerdict::kNoConsensus:
      return "no consensus";
    case ContextVerdict::kInvalid:
      return "invalid";
    case ContextVerdict::kNotEvaluated:
      return "not evaluated";
  }
  return "unknown";
}

Vec2 Similarity2::apply(const Vec2& p) const {
  return scale * rotate(p, std::cos(rotation_rad), std::sin(rotation_rad)) + translation;
}

GeometricContextResult checkGeometricContext(std::span<const ContextDetection> detections,
                                             const GeometricContextOptions& options) {
  options.validate();
  GeometricContextResult result;
  result.decisions.resize(detections.size());
  const std::size_t n = std::min(detections.size(), kMaxContextDetections);

  std::uint64_t valid = 0;
  std::vector<double> scores(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const ContextDetection& d = detections[i];
    if (d.predicted_px.allFinite() && d.detected_px.allFinite() && std::isfinite(d.score)) {
      valid |= std::uint64_t{1} << i;
      scores[i] = d.score;
    } else {
      result.decisions[i].verdict = ContextVerdict::kInvalid;
    }
  }

  // The hypotheses: the pure translation first (it wins ties), then one per plausible pair.
  std::vector<Hypothesis> hypotheses{Hypothesis{}};
  const double max_scale = 1.0 + options.max_common_scale_change;
  for (std::size_t i = 0; i < n; ++i) {
    if (!((valid >> i) & 1U)) continue;
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!((valid >> j) & 1U)) continue;
      const Vec2 p = detections[j].predicted_px - detections[i].predicted_px;
      const Vec2 d = detections[j].detected_px - detections[i].detected_px;
      if (!(p.norm() > 1e-9 && d.norm() > 1e-9)) continue;
      Hypothesis h;
      h.scale = d.norm() / p.norm();
      h.rotation = std::atan2(cross(p, d), p.dot(d));
      if (h.scale > max_scale || h.scale * max_scale < 1.0) continue;
      if (std::abs(h.rotation) > options.max_common_rotation_rad) continue;
      hypotheses.push_back(h);
    }
  }

  // The largest pairwise-consistent set over all hypotheses.
  std::uint64_t best = 0;
  int best_size = 0;
  double best_score = -std::numeric_limits<double>::infinity();
  std::size_t best_hypothesis = 0;
  std::array<std::uint64_t, kMaxContextDetections> adjacency{};
  for (std::size_t h = 0; h < hypotheses.size(); ++h) {
    adjacency.fill(0);
    for (std::size_t a = 0; a < n; ++a) {
      if (!((valid >> a) & 1U)) continue;
      for (std::size_t b = a + 1; b < n; ++b) {
        if (!((valid >> b) & 1U)) continue;
        if (agrees(detections[b].predicted_px - detections[a].predicted_px,
                   detections[b].detected_px - detections[a].detected_px, hypotheses[h], options)) {
          adjacency[a] |= std::uint64_t{1} << b;
          adjacency[b] |= std::uint64_t{1} << a;
        }
      }
    }
    CliqueSearch search(adjacency, scores);
    search.run(valid);
    if (search.bestSize() > best_size ||
        (search.bestSize() == best_size && search.bestScore() > best_score)) {
      best = search.best();
      best_size = search.bestSize();
      best_score = search.bestScore();
      best_hypothesis = h;
    }
  }

  std::vector<std::size_t> set;
  for (std::uint64_t m = best; m != 0; m &= m - 1)
    set.push_back(static_cast<std::size_t>(std::countr_zero(m)));
  const Hypothesis& winner = hypotheses[best_hypothesis];
  result.fit = fitSet(detections, set, std::max(options.pixel_tolerance_px, 1e-6));
  result.consensus = !set.empty() && set.size() >= options.min_support;

  double sum_sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!((valid >> i) & 1U)) continue;
    ContextDecision& decision = result.decisions[i];
    decision.residual_px =
        (detections[i].detected_px - result.fit.apply(detections[i].predicted_px)).norm();
    for (std::size_t m : set) {
      if (m == i) continue;
      if (!agrees(detections[m].predicted_px - detections[i].predicted_px,
                  detections[m].detected_px - detections[i].detected_px, winner, options))
        ++decision.disagreements;
    }
    const bool in_set = (best >> i) & 1U;
    if (in_set) sum_sq += decision.residual_px * decision.residual_px;
    if (!result.consensus)
      decision.verdict = ContextVerdict::kNoConsensus;
    else
      decision.verdict = in_set ? ContextVerdict::kKept : ContextVerdict::kInconsistent;
  }
  if (!set.empty())
    result.rms_residual_px = std::sqrt(sum_sq / (2.0 * static_cast<double>(set.size())));
  result.kept = result.consensus ? set.size() : 0;
  return result;
}

}  // namespace sarpd::tracking
