#pragma once

// Quantised gradient orientations and their response maps, LINE-2D style (Hinterstoisser et al.,
// "Gradient Response Maps for Real-Time Detection of Texture-Less Objects", PAMI 2012): the image
// half of the tracker's template matching (docs/architecture.md, tracking step 2; the templates are
// in gradient_template.hpp, the search in template_match.hpp).
//
// Per pixel: Sobel 3x3 of a (blurred) BGR or grey image, taking the colour channel of largest
// magnitude; the orientation folded to [0, 180 deg) (the polarity of an edge differs between the
// render on black and the endoscope image, its direction does not) and quantised into 8 bins of
// 22.5 deg; kept where the magnitude reaches a threshold and a 3x3 majority agrees (LINE-MOD's
// hysteresis, which drops isolated noise). A quantised pixel is a byte with one bit set (1 << bin)
// or 0. Spreading ORs those bits over a T x T neighbourhood, so a template still matches a slightly
// deformed or shifted object; the response map of orientation i then holds, per pixel, the best
// similarity of i to any orientation spread there.
//
// Everything is computed only inside a region of interest: the tracker needs it around its search
// windows, not over a 1080p frame.

#include <array>
#include <cstdint>

#include <opencv2/core.hpp>

namespace sarpd::tracking {

/// Number of orientation bins over [0, 180 deg).
inline constexpr int kOrientationBins = 8;
/// Similarity of a template orientation to the same bin; the score of a template is the sum of
/// its features' similarities divided by (kMaxSimilarity * feature count).
inline constexpr int kMaxSimilarity = 4;

struct GradientOptions {
  /// Gaussian blur before the Sobel filter, odd kernel size; 1 = none (LINE-MOD blurs with 7).
  int blur_kernel = 5;
  /// Orientations are kept where the Sobel magnitude (of the strongest channel; an 8-bit step
  /// edge of contrast c gives about 4c) reaches this.
  float magnitude_threshold = 40.0f;
  /// 3x3 majority vote: a pixel keeps its orientation when at least this many of the 9 pixels
  /// around it (itself included) fall into the same bin (LINE-MOD: 5). 1 = no vote.
  int vote_threshold = 5;
  /// Spreading T: OR over the T x T neighbourhood centred on the pixel; odd so it is centred.
  int spread = 5;
  /// Throws sarpd::Error::inOptions("GradientOptions", field, ...).
  void validate() const;
};

/// The quantised orientations (CV_8UC1, 0 or 1 << bin) of the pixels of roi, clipped to the image,
/// computed from the image around it (so they do not depend on where roi lies). When `magnitude`
/// is given it receives the Sobel magnitude there (CV_32FC1, 0 where no orientation is kept);
/// when `gradient` is, the strongest channel's Sobel (dx, dy) (CV_16SC2, everywhere).
/// Throws sarpd::Error when the image is not CV_8UC1 or CV_8UC3; an empty image or a roi outside
/// it gives an empty Mat.
[[nodiscard]] cv::Mat quantizeOrientations(const cv::Mat& image, cv::Rect roi,
                                           const GradientOptions& options,
                                           cv::Mat* magnitude = nullptr,
                                           cv::Mat* gradient = nullptr);

/// OR of the orientation bits over the T x T neighbourhood centred on each pixel (T odd).
[[nodiscard]] cv::Mat spreadOrientations(const cv::Mat& quantized, int spread);

/// LINE-MOD's similarity of a template orientation bin to a set of spread orientation bits: the
/// best over the bits set, kMaxSimilarity for the same bin, 1 for a neighbouring bin (bins are
/// circular: 0 and 7 are 22.5 deg apart), 0 otherwise or when no bit is set.
[[nodiscard]] int orientationSimilarity(int bin, std::uint8_t bits);

/// The response maps of one region of an image.
struct ResponseMaps {
  /// Where the maps lie in the image (pixels); empty when nothing was computed.
  cv::Rect roi;
  /// The spreading T they were computed with.
  int spreading = 1;
  /// From the spread orientations: robust, what the score and the coarse search use.
  std::array<cv::Mat, kOrientationBins> spread;
  /// The strongest channel's Sobel (dx, dy) per pixel (CV_16SC2), unthresholded: the sub-pixel
  /// refinement correlates the template's gradients with it (the quantised score is flat over
  /// the edges' width plus T).
  cv::Mat gradient;
  /// dx^2 + dy^2 of `gradient` per pixel (CV_32SC1, exact: at most 2 * 1020^2 for 8 bits), which
  /// the refinement would otherwise compute once for every template edge over it.
  cv::Mat gradient_norm2;

  [[nodiscard]] bool empty() const { return roi.empty(); }
};

/// dx^2 + dy^2 per pixel (CV_32SC1, exact) of a CV_16SC2 gradient such as ResponseMaps::gradient.
[[nodiscard]] cv::Mat gradientNorm2(const cv::Mat& gradient);

/// The response maps (CV_8UC1, roi-sized, values 0..kMaxSimilarity) of roi clipped to the image;
/// the orientations are computed over roi grown by the spreading so the maps are right up to its
/// border. Throws sarpd::Error for an image that is not CV_8UC1 or CV_8UC3 (and for invalid
/// options); an empty image or a roi outside it gives empty maps.
[[nodiscard]] ResponseMaps computeResponseMaps(const cv::Mat& image, cv::Rect roi,
                                               const GradientOptions& options);

}  // namespace sarpd::tracking
