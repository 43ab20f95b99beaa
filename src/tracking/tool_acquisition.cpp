#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <utility>

#include <fmt/format.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/cylinder_silhouette.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/tracking/tool_acquisition.hpp>

namespace sarpd::tracking {

namespace {

constexpr const char* kBinOptions = "ColourBinOptions";
constexpr const char* kOptions = "ToolAcquisitionOptions";

void requirePositive(const char* type, const char* field, double v) {
  if (!(std::isfinite(v) && v > 0.0))
    throw Error::inOptions(type, field, fmt::format("must be finite and > 0, got {}", v));
}

void requireRange(const char* type, const char* field, int v, int lo, int hi) {
  if (v < lo || v > hi)
    throw Error::inOptions(type, field, fmt::format("must be in [{}, {}], got {}", lo, hi, v));
}

void requireRange(const char* field, int v, int lo, int hi) {
  requireRange(kOptions, field, v, lo, hi);
}

/// n log n, 0 at 0.
double nLogN(int n) {
  return n > 0 ? n * std::log(static_cast<double>(n)) : 0.0;
}

/// Checks a bin image against the camera.
void checkBins(const camera::CameraModel& camera, const cv::Mat& bins) {
  if (bins.type() != CV_16UC1 || bins.cols != camera.width || bins.rows != camera.height) {
    throw Error(fmt::format("ToolAcquirer: the bin image must be CV_16UC1 of {}x{}", camera.width,
                            camera.height));
  }
}

/// The number of bins of a bin image: one more than its largest bin not ignored.
int binCountOf(const cv::Mat& bins) {
  int count = 0;
  for (int y = 0; y < bins.rows; ++y) {
    const auto* row = bins.ptr<std::uint16_t>(y);
    for (int x = 0; x < bins.cols; ++x)
      if (row[x] != kIgnoredBin) count = std::max(count, row[x] + 1);
  }
  return count;
}

std::vector<render::ToolPartMesh> partsWhere(std::span<const render::ToolPartMesh> parts,
                                             bool cylinder) {
  std::vector<render::ToolPartMesh> out;
  for (const render::ToolPartMesh& p : parts)
    if (p.cylinder.has_value() == cylinder) out.push_back(p);
  if (!cylinder && out.empty())
    throw Error("ToolAcquirer: the tool has no parts besides its shaft (a wrist to draw)");
  return out;
}

/// A point of the unit ball in `dims` dimensions, uniformly.
template <int N>
Eigen::Matrix<double, N, 1> uniformInBall(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Eigen::Matrix<double, N, 1> d;
  for (int i = 0; i < N; ++i)
    d[i] = normal(rng);
  const double n = d.norm();
  if (n < 1e-12) return Eigen::Matrix<double, N, 1>::Zero();
  return d / n * std::pow(uniform(rng), 1.0 / N);
}

}  // namespace

void ColourBinOptions::validate() const {
  requireRange(kBinOptions, "levels", levels, 2, 32);
  requireRange(kBinOptions, "grey_levels", grey_levels, 2, 256);
}

int colourBinCount(int channels, const ColourBinOptions& options) {
  return channels == 1 ? options.grey_levels : options.levels * options.levels * options.levels;
}

cv::Mat colourBins(const cv::Mat& image, const ColourBinOptions& options) {
  options.validate();
  if (image.empty() || (image.type() != CV_8UC3 && image.type() != CV_8UC1))
    throw Error("colourBins: the image must be 8-bit BGR or grey and not empty");
  cv::Mat out(image.size(), CV_16UC1);
  const int n = image.channels() == 1 ? options.grey_levels : options.levels;
  // Level of a channel's value: floor(v * n / 256).
  std::array<std::uint16_t, 256> level{};
  for (int v = 0; v < 256; ++v)
    level[static_cast<std::size_t>(v)] = static_cast<std::uint16_t>(v * n / 256);
  for (int y = 0; y < image.rows; ++y) {
    auto* o = out.ptr<std::uint16_t>(y);
    if (image.channels() == 1) {
      const auto* in = image.ptr<std::uint8_t>(y);
      for (int x = 0; x < image.cols; ++x)
        o[x] = level[in[x]];
    } else {
      const auto* in = image.ptr<cv::Vec3b>(y);
      for (int x = 0; x < image.cols; ++x)
        o[x] = static_cast<std::uint16_t>((level[in[x][0]] * n + level[in[x][1]]) * n +
                                          level[in[x][2]]);
    }
  }
  return out;
}

void ToolAcquisitionOptions::validate() const {
  requireRange("width", width, 32, 4000);
  requirePositive(kOptions, "max_translation_m", max_translation_m);
  requirePositive(kOptions, "max_rotation_rad", max_rotation_rad);
  if (max_rotation_rad > 1.0)
    throw Error::inOptions(kOptions, "max_rotation_rad",
                           fmt::format("must be at most 1 rad, got {}", max_rotation_rad));
  requireRange("samples", samples, 1, 1'000'000);
  if (!(anchored_share >= 0.0 && anchored_share <= 1.0))
    throw Error::inOptions(kOptions, "anchored_share",
                           fmt::format("must be in [0, 1], got {}", anchored_share));
  requireRange("iterations", iterations, 0, 1000);
  requireRange("refine_iterations", refine_iterations, 0, 1000);
  requireRange("band_px", band_px, 1, 100);
  requireRange("population", population, 2, 100'000);
  requireRange("elites", elites, 1, population);
  if (!(std::isfinite(prior_weight) && prior_weight >= 0.0))
    throw Error::inOptions(kOptions, "prior_weight",
                           fmt::format("must be finite and >= 0, got {}", prior_weight));
  requirePositive(kOptions, "search_scale", search_scale);
  requirePositive(kOptions, "near_m", near_m);
  requirePositive(kOptions, "shaft_step_m", shaft_step_m);
}

camera::CameraModel scoringCamera(const camera::CameraModel& camera,
                                  const ToolAcquisitionOptions& options) {
  const int width = std::min(options.width, camera.width);
  const int height = std::max(
      1, static_cast<int>(std::lround(static_cast<double>(camera.height) * width / camera.width)));
  return camera::resampled(camera, width, height);
}

ToolAcquirer::ToolAcquirer(std::span<const render::ToolPartMesh> parts,
                           ToolAcquisitionOptions options)
    : wrist_(partsWhere(parts, false), ToolRasterOptions{.near_m = options.near_m}),
      shafts_(partsWhere(parts, true)),
      options_(options) {
  options_.validate();
  for (const render::ToolPartMesh& shaft : shafts_) {
    const double z_top = shaft.cylinder->z_rings.back();
    for (double z = shaft.cylinder->z_rings.front(); z <= z_top + 1e-12; z += options_.shaft_step_m)
      shaft_points_.push_back({shaft.link, geometry::Vec3(0.0, 0.0, z)});
  }
  for (const render::ToolPartMesh& part : wrist_.parts()) {
    if (part.mesh_link.positions.empty()) continue;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3f& v : part.mesh_link.positions)
      sum += v.cast<double>();
    wrist_points_.push_back(
        {part.link, sum / static_cast<double>(part.mesh_link.positions.size())});
  }
}

std::optional<geometry::Vec6> ToolAcquirer::anchoredHypothesis(
    const camera::CameraModel& camera, const geometry::Pose& T_cam_base_prior,
    const kinematics::PsmFk& fk, const geometry::Vec3& rotation, const ToolPoint& point,
    const cv::Point& pixel) const {
  // T = T_prior * [R, t] with R = Exp(rotation) about the base frame's origin; t moves the point
  // sideways, at its depth, onto the pixel's ray: R_prior * t = p_on_ray - p_cam.
  geometry::Vec6 x_rotation;
  x_rotation << geometry::Vec3::Zero(), rotation;
  geometry::Pose T_base_correction = geometry::se3Exp(x_rotation);
  const geometry::Vec3 p_cam =
      T_cam_base_prior * (T_base_correction * (fk.link(point.link) * point.p_link));
  if (p_cam.z() < options_.near_m) return std::nullopt;
  const auto xy =
      camera::undistortToNormalized(camera, geometry::Vec2(pixel.x + 0.5, pixel.y + 0.5));
  if (!xy) return std::nullopt;
  const geometry::Vec3 p_on_ray = geometry::Vec3(xy->x(), xy->y(), 1.0) * p_cam.z();
  T_base_correction.translation() = T_cam_base_prior.linear().transpose() * (p_on_ray - p_cam);
  const geometry::Vec6 x = geometry::se3Log(T_base_correction);
  if (!x.allFinite() || x.head<3>().norm() > options_.max_translation_m) return std::nullopt;
  return x;
}

cv::Mat ToolAcquirer::silhouette(const camera::CameraModel& camera,
                                 const geometry::Pose& T_cam_base,
                                 const kinematics::PsmFk& fk) const {
  cv::Rect bounds;
  return silhouetteWithin(camera, monotoneRadius(camera.D), T_cam_base, fk, bounds);
}

cv::Mat ToolAcquirer::silhouetteWithin(const camera::CameraModel& camera, double monotone_radius,
                                       const geometry::Pose& T_cam_base,
                                       const kinematics::PsmFk& fk, cv::Rect& bounds) const {
  const cv::Rect image(0, 0, camera.width, camera.height);
  bounds = cv::Rect();
  cv::Mat mask(camera.height, camera.width, CV_8UC1, cv::Scalar(0));
  const ToolRaster wrist = wrist_.draw(camera, monotone_radius, T_cam_base, fk, 0);
  if (!wrist.roi.empty()) {
    cv::Mat roi = mask(wrist.roi);
    roi.setTo(255, wrist.part > 0);
    bounds = wrist.roi;
  }
  // The shaft section by section: the two tangent points of its circle seen from the camera
  // (its silhouette lines) at each height, joined into quadrilaterals. A section nearer than
  // near_m or beyond where the lens model folds over ends the drawing there.
  const double r_max = monotone_radius;
  for (const render::ToolPartMesh& shaft : shafts_) {
    const geometry::Pose T_cam_link = T_cam_base * fk.link(shaft.link);
    const double radius = shaft.cylinder->radius;
    const auto tangents =
        geometry::cylinderTangents(T_cam_link.inverse().translation(), radius, 1.01);
    if (!tangents) continue;  // looking along the shaft: no silhouette lines
    const double z_top = shaft.cylinder->z_rings.back();
    const double z_bottom = shaft.cylinder->z_rings.front();
    std::optional<std::array<cv::Point, 2>> previous;
    for (double z = z_top; z >= z_bottom - 1e-12; z -= options_.shaft_step_m) {
      std::array<cv::Point, 2> section;
      bool ok = true;
      for (int side = 0; side < 2 && ok; ++side) {
        const geometry::Vec3 p =
            T_cam_link * geometry::cylinderTangentPoint(*tangents, radius, z, side == 0 ? -1 : 1);
        if (p.z() < options_.near_m || p.head<2>().norm() / p.z() > r_max) {
          ok = false;
          break;
        }
        const auto uv = camera::project(camera, p);
        if (!uv || !uv->allFinite() || uv->cwiseAbs().maxCoeff() > 1e5) {
          ok = false;
          break;
        }
        section[static_cast<std::size_t>(side)] = cv::Point(static_cast<int>(std::lround(uv->x())),
                                                            static_cast<int>(std::lround(uv->y())));
      }
      if (!ok) {
        previous.reset();
        continue;
      }
      if (previous) {
        const std::array<cv::Point, 4> quad{(*previous)[0], (*previous)[1], section[1], section[0]};
        cv::fillConvexPoly(mask, quad.data(), 4, cv::Scalar(255));
        const cv::Rect drawn =
            cv::boundingRect(std::vector<cv::Point>(quad.begin(), quad.end())) & image;
        if (!drawn.empty()) bounds = bounds.empty() ? drawn : (bounds | drawn);
      }
      previous = section;
    }
  }
  return mask;
}

SilhouetteScore ToolAcquirer::score(const camera::CameraModel& camera, const cv::Mat& bins,
                                    const geometry::Pose& T_cam_base,
                                    const kinematics::PsmFk& fk) const {
  checkBins(camera, bins);
  return scoreAgainst(camera, monotoneRadius(camera.D), bins, binCountOf(bins), {}, T_cam_base, fk);
}

SilhouetteScore ToolAcquirer::scoreAgainst(const camera::CameraModel& camera,
                                           double monotone_radius, const cv::Mat& bins,
                                           int bin_count, const ImageHistogram& image,
                                           const geometry::Pose& T_cam_base,
                                           const kinematics::PsmFk& fk) const {
  // Counted within the silhouette's bounding rectangle (and its band) only: the search scores
  // hundreds of hypotheses, each covering a small part of the image.
  cv::Rect bounds;
  const cv::Mat mask = silhouetteWithin(camera, monotone_radius, T_cam_base, fk, bounds);
  SilhouetteScore s;
  if (bounds.empty() || bin_count <= 0) return s;
  const bool whole_image = !image.counts.empty();
  const int r = whole_image ? 0 : options_.band_px;
  const cv::Rect region =
      cv::Rect(bounds.x - r, bounds.y - r, bounds.width + 2 * r, bounds.height + 2 * r) &
      cv::Rect(0, 0, camera.width, camera.height);
  cv::Mat near;
  if (!whole_image) {
    cv::dilate(mask(region), near,
               cv::getStructuringElement(cv::MORPH_RECT, {2 * r + 1, 2 * r + 1}));
  }
  // Per-thread counts, cleared bin by bin after use (the search scores hundreds of silhouettes
  // on each thread).
  thread_local std::vector<int> inside;
  thread_local std::vector<int> band;
  thread_local std::vector<std::uint16_t> occupied;
  if (std::cmp_less(inside.size(), bin_count)) {
    inside.assign(static_cast<std::size_t>(bin_count), 0);
    band.assign(static_cast<std::size_t>(bin_count), 0);
  }
  occupied.clear();
  for (int y = 0; y < region.height; ++y) {
    const auto* in_silhouette = mask.ptr<std::uint8_t>(region.y + y) + region.x;
    const auto* in_near = whole_image ? in_silhouette : near.ptr<std::uint8_t>(y);
    const auto* bin = bins.ptr<std::uint16_t>(region.y + y) + region.x;
    for (int x = 0; x < region.width; ++x) {
      if (in_near[x] == 0) continue;
      if (bin[x] >= bin_count) {  // kIgnoredBin too
        if (in_silhouette[x] != 0) ++s.ignored_px;
        continue;
      }
      const auto b = static_cast<std::size_t>(bin[x]);
      if (inside[b] == 0 && band[b] == 0) occupied.push_back(bin[x]);
      ++(in_silhouette[x] != 0 ? inside : band)[b];
    }
  }
  // The rest of the image is the band, where it is the whole image: only the bins the
  // silhouette has count (the others are split the same either way).
  if (whole_image) {
    for (const std::uint16_t bin : occupied)
      band[bin] = image.counts[bin] - inside[bin];
  }
  int n_inside = 0;
  int n_band = 0;
  double split = 0.0;  // sum over bins of n log n of each region, less that of both together
  for (const std::uint16_t bin : occupied) {
    const auto b = static_cast<std::size_t>(bin);
    n_inside += inside[b];
    n_band += band[b];
    split += nLogN(inside[b]) + nLogN(band[b]) - nLogN(inside[b] + band[b]);
  }
  if (whole_image) n_band = image.pixels - n_inside;
  for (const std::uint16_t bin : occupied) {
    inside[bin] = 0;
    band[bin] = 0;
  }
  s.silhouette_px = n_inside;
  if (n_inside == 0) return s;
  // The labelling's entropy times the pixels: what the split gains when the colours explain it
  // entirely.
  const double label_entropy = nLogN(n_inside + n_band) - nLogN(n_inside) - nLogN(n_band);
  s.score = split + label_entropy - 0.5 * static_cast<double>(occupied.size() - 1);
  if (label_entropy > 0.0) s.normalised = std::max(0.0, s.score) / label_entropy;
  return s;
}

ToolAcquisitionResult ToolAcquirer::acquire(const camera::CameraModel& camera, const cv::Mat& bins,
                                            const geometry::Pose& T_cam_base_prior,
                                            const kinematics::PsmFk& fk) const {
  using Vec6 = geometry::Vec6;
  checkBins(camera, bins);
  const int bin_count = binCountOf(bins);
  const double monotone_radius = monotoneRadius(camera.D);
  ToolAcquisitionResult result;
  const auto clamp = [&](Vec6 x) {
    const double t = x.head<3>().norm();
    const double r = x.tail<3>().norm();
    if (t > options_.max_translation_m) x.head<3>() *= options_.max_translation_m / t;
    if (r > options_.max_rotation_rad) x.tail<3>() *= options_.max_rotation_rad / r;
    return x;
  };
  struct Scored {
    Vec6 x;
    double score;
  };
  // What a hypothesis is judged by: against the whole image while searching, in nats or as the
  // share of the labelling explained (search_scale times the normalised score), and against its
  // band while refining, in nats (the result is the best of these).
  enum class Objective { kImageNats, kImageShare, kBand };
  // The objective less the prior's log-density (up to a constant), so that of the hypotheses
  // the picture cannot tell apart (a tool partly in view fixes only some of the six degrees of
  // freedom) the one nearest the calibration wins.
  const double st = 0.5 * options_.max_translation_m;
  const double sr = 0.5 * options_.max_rotation_rad;
  const auto objective = [&](const Vec6& x, const SilhouetteScore& s, Objective kind) {
    const double score =
        kind == Objective::kImageShare ? options_.search_scale * s.normalised : s.score;
    return score -
           options_.prior_weight * 0.5 *
               (x.head<3>().squaredNorm() / (st * st) + x.tail<3>().squaredNorm() / (sr * sr));
  };
  // A batch of hypotheses is drawn first and scored in parallel (the silhouettes are most of the
  // cost), then taken in the order drawn: the result does not depend on the threads.
  std::vector<int> image_counts;
  ImageHistogram image;
  std::vector<SilhouetteScore> scores;
  const auto evaluate = [&](const std::vector<Vec6>& batch, bool against_band) {
    scores.assign(batch.size(), SilhouetteScore{});
    const ImageHistogram against = against_band ? ImageHistogram{} : image;
    cv::parallel_for_(cv::Range(0, static_cast<int>(batch.size())), [&](const cv::Range& r) {
      for (int i = r.start; i < r.end; ++i) {
        const auto k = static_cast<std::size_t>(i);
        scores[k] = scoreAgainst(camera, monotone_radius, bins, bin_count, against,
                                 T_cam_base_prior * geometry::se3Exp(batch[k]), fk);
      }
    });
    result.hypotheses += static_cast<int>(batch.size());
  };
  // The batch's scores (the last evaluated) judged by one objective, into one chain's candidates.
  const auto record = [&](const std::vector<Vec6>& batch, Objective kind,
                          std::vector<Scored>& into) {
    for (std::size_t k = 0; k < batch.size(); ++k) {
      const double o = objective(batch[k], scores[k], kind);
      into.push_back({batch[k], o});
      if (kind == Objective::kBand && o > result.candidates.back().objective) {
        result.candidates.back() = {.T_cam_base = T_cam_base_prior * geometry::se3Exp(batch[k]),
                                    .score = scores[k],
                                    .objective = o};
      }
    }
  };
  std::vector<Vec6> batch{Vec6::Zero()};  // the prior itself first
  std::mt19937_64 rng(options_.seed);
  // The anchors: the image's pixels (the ignored ones left out), half drawn uniformly (a tool
  // near the lens covers much of the image) and half by colour bin: a bin drawn uniformly from
  // those the image has, then a pixel of it, so that a rare colour's few pixels (a tool's
  // sliver) are drawn as often as the many of a common one (the board's).
  std::vector<std::vector<cv::Point>> anchors_by_bin(static_cast<std::size_t>(bin_count));
  std::vector<cv::Point> anchors;
  for (int y = 0; y < bins.rows; ++y) {
    const auto* row = bins.ptr<std::uint16_t>(y);
    for (int u = 0; u < bins.cols; ++u) {
      if (row[u] >= bin_count) continue;
      anchors_by_bin[row[u]].emplace_back(u, y);
      anchors.emplace_back(u, y);
    }
  }
  image_counts.resize(anchors_by_bin.size());
  for (std::size_t b = 0; b < anchors_by_bin.size(); ++b)
    image_counts[b] = static_cast<int>(anchors_by_bin[b].size());
  image = {.counts = image_counts, .pixels = static_cast<int>(anchors.size())};
  std::erase_if(anchors_by_bin, [](const std::vector<cv::Point>& a) { return a.empty(); });
  const int anchored =
      anchors_by_bin.empty()
          ? 0
          : static_cast<int>(std::lround(options_.anchored_share * options_.samples));
  const auto pick = [&rng](std::size_t count) {
    return std::uniform_int_distribution<std::size_t>(0, count - 1)(rng);
  };
  for (int i = 0; i < options_.samples; ++i) {
    Vec6 x;
    if (i < anchored) {
      const geometry::Vec3 rotation = uniformInBall<3>(rng) * options_.max_rotation_rad;
      // Half on the shaft, half on the wrist: a sliver at the border may be either.
      const bool on_shaft = shaft_points_.empty()   ? false
                            : wrist_points_.empty() ? true
                                                    : (pick(2) == 0);
      const std::vector<ToolPoint>& points = on_shaft ? shaft_points_ : wrist_points_;
      const ToolPoint& point = points[pick(points.size())];
      const std::vector<cv::Point>& pixels =
          pick(2) == 0 ? anchors : anchors_by_bin[pick(anchors_by_bin.size())];
      const auto a = anchoredHypothesis(camera, T_cam_base_prior, fk, rotation, point,
                                        pixels[pick(pixels.size())]);
      if (a) {
        x = *a;
      } else {  // the rotation kept, the translation drawn
        x << uniformInBall<3>(rng) * options_.max_translation_m, rotation;
      }
    } else {
      x.head<3>() = uniformInBall<3>(rng) * options_.max_translation_m;
      x.tail<3>() = uniformInBall<3>(rng) * options_.max_rotation_rad;
    }
    batch.push_back(x);
  }
  // Two chains search from the same first hypotheses, one by each image objective: the nats
  // climb to a tool that is large in view, the share to one of which a small part is in view
  // (a large silhouette half on a big dark region earns more nats than it). Each chain's elites
  // are then refined against their bands (below).
  std::vector<Scored> by_nats;
  std::vector<Scored> by_share;
  evaluate(batch, false);
  record(batch, Objective::kImageNats, by_nats);
  record(batch, Objective::kImageShare, by_share);
  // Not when no hypothesis's colours stand out from the image's: nothing to refine (the tool
  // is out of view or hidden). The score against the whole image rises as a silhouette comes
  // to overlap the tool, so the iterations find it from afar; the band's score peaks where the
  // silhouette's outline lies on the tool's, so it refines and judges. (Above a micro-nat: on
  // one colour the score is 0 but for rounding.)
  const bool anything = std::any_of(scores.begin(), scores.end(),
                                    [](const SilhouetteScore& s) { return s.score > 1e-6; });
  // The cross-entropy method: a chain's elites' mean and spread, sampled again with the
  // chain's own generator.
  struct Sampler {
    std::mt19937_64 rng;
    std::normal_distribution<double> normal{0.0, 1.0};
  };
  const auto sortElites = [&](std::vector<Scored>& scored) {
    const std::size_t n_elite = std::min(scored.size(), static_cast<std::size_t>(options_.elites));
    std::partial_sort(scored.begin(), scored.begin() + static_cast<std::ptrdiff_t>(n_elite),
                      scored.end(),
                      [](const Scored& a, const Scored& b) { return a.score > b.score; });
    return n_elite;
  };
  const auto step = [&](std::vector<Scored>& scored, Sampler& sampler) {
    const std::size_t n_elite = sortElites(scored);
    Vec6 mean = Vec6::Zero();
    for (std::size_t e = 0; e < n_elite; ++e)
      mean += scored[e].x;
    mean /= static_cast<double>(n_elite);
    Vec6 var = Vec6::Zero();
    for (std::size_t e = 0; e < n_elite; ++e)
      var += (scored[e].x - mean).cwiseAbs2();
    var /= static_cast<double>(n_elite);
    // A floor on the spread: the elites of one iteration may coincide.
    Vec6 sigma = var.cwiseSqrt();
    for (int k = 0; k < 3; ++k) {
      sigma[k] = std::max(sigma[k], 0.02 * options_.max_translation_m);
      sigma[k + 3] = std::max(sigma[k + 3], 0.02 * options_.max_rotation_rad);
    }
    scored.resize(n_elite);  // the elites stay candidates for the next iteration
    std::vector<Vec6> next;
    for (int p = 0; p < options_.population; ++p) {
      Vec6 x;
      for (int k = 0; k < 6; ++k)
        x[k] = mean[k] + sigma[k] * sampler.normal(sampler.rng);
      next.push_back(clamp(x));
    }
    return next;
  };
  const int iterations = anything ? options_.iterations : 0;
  const int refinements = anything ? options_.refine_iterations : 0;
  // One chain: its search's iterations by its image objective, then its refinement, from the
  // prior and its elites scored against their bands, into one candidate.
  const auto runChain = [&](Objective kind, std::vector<Scored>& chain, Sampler& sampler) {
    for (int it = 0; it < iterations; ++it) {
      const std::vector<Vec6> next = step(chain, sampler);
      evaluate(next, false);
      record(next, kind, chain);
    }
    batch.assign(1, Vec6::Zero());
    if (anything) {
      const std::size_t n_elite = sortElites(chain);
      for (std::size_t e = 0; e < n_elite; ++e)
        batch.push_back(chain[e].x);
    }
    std::vector<Scored> refined;
    result.candidates.emplace_back();
    evaluate(batch, true);
    record(batch, Objective::kBand, refined);
    if (result.candidates.size() == 1) result.prior = scores.front();
    for (int it = 0; it < refinements; ++it) {
      const std::vector<Vec6> next = step(refined, sampler);
      evaluate(next, true);
      record(next, Objective::kBand, refined);
    }
  };
  // The nats chain goes on with the generator that drew the first hypotheses, the share chain
  // has one of its own: the nats chain's candidate does not depend on the share chain's.
  Sampler share_sampler{.rng = std::mt19937_64(options_.seed ^ 0x9e3779b97f4a7c15ULL)};
  Sampler nats_sampler{.rng = std::move(rng)};
  runChain(Objective::kImageNats, by_nats, nats_sampler);
  if (anything) runChain(Objective::kImageShare, by_share, share_sampler);
  const auto best =
      std::max_element(result.candidates.begin(), result.candidates.end(),
                       [](const auto& a, const auto& b) { return a.objective < b.objective; });
  result.T_cam_base = best->T_cam_base;
  result.best = best->score;
  return result;
}

}  // namespace sarpd::tracking
