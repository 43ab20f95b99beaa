#pragma once

// One PLplot page drawn into memory (PLplot's memcairo device) and returned as an image: the one
// way sarpd draws plots (the demo's report, the study's box plots). PLplot's streams are
// process-wide state, so every page takes the same lock: two plots drawn at once from two
// threads or two modules cannot interleave their calls.

#include <array>
#include <cstdint>
#include <functional>
#include <span>

#include <opencv2/core.hpp>

namespace sarpd {

/// Draws a width x height page on a white background with `palette` as PLplot's colour map 0
/// (RGB; entry 0 the background), calling `draw` between plinit()/pladv(0) and plend1() on a
/// stream of its own; returns it as CV_8UC3 BGR. Throws sarpd::Error for a non-positive size or
/// an empty palette; what `draw` throws goes through, the stream closed.
[[nodiscard]] cv::Mat drawPlplotPage(int width, int height,
                                     std::span<const std::array<std::uint8_t, 3>> palette,
                                     const std::function<void()>& draw);

}  // namespace sarpd
