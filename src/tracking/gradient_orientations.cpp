// Quantised gradient orientations and response maps (gradient_orientations.hpp).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/tracking/gradient_orientations.hpp>

namespace sarpd::tracking {

namespace {

constexpr const char* kOptions = "GradientOptions";
/// Raw label of a pixel without any gradient: it votes for no bin.
constexpr std::uint8_t kNoLabel = 0xFF;

cv::Rect grown(cv::Rect r, int by) {
  return {r.x - by, r.y - by, r.width + 2 * by, r.height + 2 * by};
}

cv::Rect imageRect(const cv::Mat& image) {
  return {0, 0, image.cols, image.rows};
}

void requireImageType(const cv::Mat& image, const char* where) {
  if (!image.empty() && image.type() != CV_8UC1 && image.type() != CV_8UC3)
    throw Error(fmt::format("{}: the image must be 8-bit grey or BGR (CV_8UC1 or CV_8UC3), got {}",
                            where, cv::typeToString(image.type())));
}

/// The 256-entry tables of orientationSimilarity, one per template bin, for cv::LUT.
const std::array<cv::Mat, kOrientationBins>& similarityTables() {
  static const std::array<cv::Mat, kOrientationBins> tables = [] {
    std::array<cv::Mat, kOrientationBins> t;
    for (int bin = 0; bin < kOrientationBins; ++bin) {
      t[bin] = cv::Mat(1, 256, CV_8UC1);
      for (int bits = 0; bits < 256; ++bits)
        t[bin].at<std::uint8_t>(bits) =
            static_cast<std::uint8_t>(orientationSimilarity(bin, static_cast<std::uint8_t>(bits)));
    }
    return t;
  }();
  return tables;
}

/// What the gradient pass gives for a region: the quantised orientations, the magnitude where
/// one is kept, and the strongest channel's Sobel (dx, dy) everywhere.
struct Field {
  cv::Mat quantized;  ///< CV_8UC1
  cv::Mat magnitude;  ///< CV_32FC1, only when asked for
  cv::Mat gradient;   ///< CV_16SC2, only when asked for
};

/// The field of the pixels of `inner` (inside the image), from the image around it.
Field fieldIn(const cv::Mat& image, cv::Rect inner, const GradientOptions& o, bool magnitude,
              bool gradient) {
  // Everything that reaches out of a pixel: the blur, the Sobel kernel and the 3x3 vote. The
  // region is copied out with that margin (replicated where the image ends): OpenCV's blur of a
  // sub-matrix takes another code path than that of a whole Mat and differs by one grey level
  // here and there, and the result must not depend on where the region lies.
  const int reach = o.blur_kernel / 2 + 2;
  const cv::Rect want = grown(inner, reach);
  const cv::Rect have = want & imageRect(image);
  cv::Mat padded;
  cv::copyMakeBorder(image(have), padded, have.y - want.y, want.br().y - have.br().y,
                     have.x - want.x, want.br().x - have.br().x, cv::BORDER_REPLICATE);
  cv::Mat blurred;
  if (o.blur_kernel > 1)
    cv::GaussianBlur(padded, blurred, cv::Size(o.blur_kernel, o.blur_kernel), 0.0, 0.0,
                     cv::BORDER_REPLICATE);
  else
    blurred = padded;
  cv::Mat dx;
  cv::Mat dy;
  cv::Sobel(blurred, dx, CV_16S, 1, 0, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
  cv::Sobel(blurred, dy, CV_16S, 0, 1, 3, 1.0, 0.0, cv::BORDER_REPLICATE);

  // Per pixel of `want`: the label (bin) of the strongest channel's gradient and its squared
  // magnitude. Labels exist for weak gradients too: the vote counts them, as LINE-MOD does.
  const int channels = image.channels();
  const cv::Size size = want.size();
  cv::Mat labels(size, CV_8UC1);
  cv::Mat mag2(size, CV_32SC1);
  cv::Mat strongest(size, CV_16SC2);
  for (int y = 0; y < size.height; ++y) {
    const auto* gx = dx.ptr<std::int16_t>(y);
    const auto* gy = dy.ptr<std::int16_t>(y);
    auto* label = labels.ptr<std::uint8_t>(y);
    auto* m2 = mag2.ptr<std::int32_t>(y);
    auto* g = strongest.ptr<std::int16_t>(y);
    for (int x = 0; x < size.width; ++x) {
      int best = -1;
      std::int16_t bx = 0;
      std::int16_t by = 0;
      for (int c = 0; c < channels; ++c) {
        const std::int16_t u = gx[x * channels + c];
        const std::int16_t v = gy[x * channels + c];
        const int m = u * u + v * v;
        if (m > best) {
          best = m;
          bx = u;
          by = v;
        }
      }
      m2[x] = best;
      g[2 * x] = bx;
      g[2 * x + 1] = by;
      if (best == 0) {
        label[x] = kNoLabel;
        continue;
      }
      // 16 bins of 22.5 deg over [0, 360), folded: an orientation and its opposite share a bin.
      const float degrees = cv::fastAtan2(static_cast<float>(by), static_cast<float>(bx));
      label[x] = static_cast<std::uint8_t>(static_cast<int>(degrees * (16.0f / 360.0f)) & 7);
    }
  }

  Field field;
  const int ox = reach;
  const int oy = reach;
  const cv::Rect in_want(reach, reach, inner.width, inner.height);
  if (gradient) field.gradient = strongest(in_want).clone();
  const int rows = size.height;
  const int cols = size.width;
  cv::Mat& quantized = field.quantized;
  quantized = cv::Mat(inner.size(), CV_8UC1, cv::Scalar(0));
  if (magnitude) field.magnitude = cv::Mat(inner.size(), CV_32FC1, cv::Scalar(0.0f));
  const float threshold2 = o.magnitude_threshold * o.magnitude_threshold;
  for (int y = 0; y < inner.height; ++y) {
    const int yo = y + oy;
    auto* q = quantized.ptr<std::uint8_t>(y);
    const auto* m2 = mag2.ptr<std::int32_t>(yo);
    for (int x = 0; x < inner.width; ++x) {
      const int xo = x + ox;
      if (static_cast<float>(m2[xo]) < threshold2) continue;
      // The 3x3 majority vote (the margin is there, replicated at the image's border).
      std::array<int, kOrientationBins> votes{};
      for (int v = std::max(yo - 1, 0); v <= std::min(yo + 1, rows - 1); ++v) {
        const auto* row = labels.ptr<std::uint8_t>(v);
        for (int u = std::max(xo - 1, 0); u <= std::min(xo + 1, cols - 1); ++u)
          if (row[u] != kNoLabel) ++votes[row[u]];
      }
      const auto winner = std::max_element(votes.begin(), votes.end());
      if (*winner < o.vote_threshold) continue;
      q[x] = static_cast<std::uint8_t>(1u << (winner - votes.begin()));
      if (magnitude) field.magnitude.at<float>(y, x) = std::sqrt(static_cast<float>(m2[xo]));
    }
  }
  return field;
}

}  // namespace

void GradientOptions::validate() const {
  if (blur_kernel < 1 || blur_kernel > 31 || blur_kernel % 2 == 0)
    throw Error::inOptions(
        kOptions, "blur_kernel",
        fmt::format("must be odd, in [1, 31] (1 = no blur), got {}", blur_kernel));
  if (!(std::isfinite(magnitude_threshold) && magnitude_threshold > 0.0f))
    throw Error::inOptions(kOptions, "magnitude_threshold",
                           fmt::format("must be finite and > 0, got {}", magnitude_threshold));
  if (vote_threshold < 1 || vote_threshold > 9)
    throw Error::inOptions(
        kOptions, "vote_threshold",
        fmt::format("must be in [1, 9] (of the 3x3 pixels), got {}", vote_threshold));
  if (spread < 1 || spread > 15 || spread % 2 == 0)
    throw Error::inOptions(
        kOptions, "spread",
        fmt::format("must be odd, in [1, 15] (1 = no spreading), got {}", spread));
}

cv::Mat quantizeOrientations(const cv::Mat& image, cv::Rect roi, const GradientOptions& options,
                             cv::Mat* magnitude, cv::Mat* gradient) {
  options.validate();
  requireImageType(image, "quantizeOrientations");
  const cv::Rect inner = roi & imageRect(image);
  if (magnitude != nullptr) magnitude->release();
  if (gradient != nullptr) gradient->release();
  if (image.empty() || inner.empty()) return {};
  Field field = fieldIn(image, inner, options, magnitude != nullptr, gradient != nullptr);
  if (magnitude != nullptr) *magnitude = field.magnitude;
  if (gradient != nullptr) *gradient = field.gradient;
  return field.quantized;
}

cv::Mat spreadOrientations(const cv::Mat& quantized, int spread) {
  if (quantized.empty()) return {};
  if (quantized.type() != CV_8UC1)
    throw Error("spreadOrientations: the quantised orientations must be CV_8UC1");
  if (spread < 1 || spread % 2 == 0)
    throw Error(
        fmt::format("spreadOrientations: the spreading must be odd and >= 1, got {}", spread));
  // OR is separable: along the rows, then along the columns, clipped at the border.
  const int h = spread / 2;
  const int w = quantized.cols;
  const int rows = quantized.rows;
  cv::Mat across(quantized.size(), CV_8UC1);
  for (int y = 0; y < rows; ++y) {
    const auto* src = quantized.ptr<std::uint8_t>(y);
    auto* dst = across.ptr<std::uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      std::uint8_t bits = 0;
      for (int u = std::max(x - h, 0); u <= std::min(x + h, w - 1); ++u)
        bits |= src[u];
      dst[x] = bits;
    }
  }
  cv::Mat out(quantized.size(), CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < rows; ++y) {
    auto* dst = out.ptr<std::uint8_t>(y);
    for (int v = std::max(y - h, 0); v <= std::min(y + h, rows - 1); ++v) {
      const auto* src = across.ptr<std::uint8_t>(v);
      for (int x = 0; x < w; ++x)
        dst[x] |= src[x];
    }
  }
  return out;
}

int orientationSimilarity(int bin, std::uint8_t bits) {
  int best = 0;
  for (int other = 0; other < kOrientationBins; ++other) {
    if ((bits & (1u << other)) == 0) continue;
    const int d = std::abs(bin - other);
    const int circular = std::min(d, kOrientationBins - d);
    if (circular == 0) return kMaxSimilarity;
    if (circular == 1) best = 1;
  }
  return best;
}

cv::Mat gradientNorm2(const cv::Mat& gradient) {
  if (gradient.empty()) return {};
  if (gradient.type() != CV_16SC2) throw Error("gradientNorm2: the gradient must be CV_16SC2");
  cv::Mat norm2(gradient.size(), CV_32SC1);
  for (int y = 0; y < gradient.rows; ++y) {
    const auto* g = gradient.ptr<std::int16_t>(y);
    auto* n2 = norm2.ptr<std::int32_t>(y);
    for (int x = 0; x < gradient.cols; ++x)
      n2[x] = g[2 * x] * g[2 * x] + g[2 * x + 1] * g[2 * x + 1];
  }
  return norm2;
}

ResponseMaps computeResponseMaps(const cv::Mat& image, cv::Rect roi,
                                 const GradientOptions& options) {
  options.validate();
  requireImageType(image, "computeResponseMaps");
  ResponseMaps maps;
  const cv::Rect inner = roi & imageRect(image);
  if (image.empty() || inner.empty()) return maps;
  // Orientations over roi grown by the spreading, so that the spread bits at roi's border see
  // their whole neighbourhood.
  const cv::Rect around = grown(inner, options.spread / 2) & imageRect(image);
  const Field field = fieldIn(image, around, options, false, true);
  const cv::Rect in_around(inner.x - around.x, inner.y - around.y, inner.width, inner.height);
  const cv::Mat spread = spreadOrientations(field.quantized, options.spread)(in_around);
  const auto& tables = similarityTables();
  for (int bin = 0; bin < kOrientationBins; ++bin)
    cv::LUT(spread, tables[bin], maps.spread[bin]);
  maps.gradient = field.gradient(in_around).clone();
  maps.gradient_norm2 = gradientNorm2(maps.gradient);
  maps.roi = inner;
  maps.spreading = options.spread;
  return maps;
}

}  // namespace sarpd::tracking
