#pragma once

// The camera effects the simulator puts on a rendered endoscope image, after the lens
// distortion: optical blur, vignetting, sensor noise. Each works in place on a CV_8UC3 image and
// is deterministic (the noise by its seed), so the simulator's frames are reproducible.

#include <cstdint>

#include <opencv2/core.hpp>

namespace sarpd::sim {

/// Gaussian blur of sigma_px (isotropic, kernel 2 * ceil(3 sigma) + 1); sigma_px = 0 leaves the
/// image as it is. Throws sarpd::Error for a negative or non-finite sigma.
void applyBlur(cv::Mat& image, double sigma_px);

/// Multiplies each pixel by 1 - strength * (r / r_corner)^2, where r is the distance from the
/// image centre and r_corner that of a corner: the centre keeps its value, the corners get
/// 1 - strength. Throws sarpd::Error unless 0 <= strength <= 1.
void applyVignetting(cv::Mat& image, double strength);

/// The factor applyVignetting multiplies pixel (x, y) of a width x height image by.
[[nodiscard]] double vignettingFactor(int x, int y, int width, int height, double strength);

/// Adds zero-mean Gaussian noise of sigma_grey grey levels to every channel, independently, from
/// a generator seeded with `seed`, and saturates to 0..255. sigma_grey = 0 adds nothing. Throws
/// sarpd::Error for a negative or non-finite sigma.
void addGaussianNoise(cv::Mat& image, double sigma_grey, std::uint64_t seed);

/// A well-mixed 64-bit seed from a base seed and up to two indices (frame, eye): splitmix64
/// steps, so neighbouring frames get unrelated noise.
[[nodiscard]] std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0);

}  // namespace sarpd::sim
