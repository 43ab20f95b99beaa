#pragma once

// The head-up display: a few lines of text (delay, fps, per-tool tracking status and opacity)
// drawn on the CPU with OpenCV's Hershey fonts into a small BGRA image, which the renderer blends
// into a corner of each eye. No font files are needed.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/render/render_options.hpp>

namespace sarpd::render {

struct HudToolLine {
  std::string name;  ///< e.g. "PSM1"
  std::string tracking = "ok";
  float alpha = 0.0F;
};

struct HudInfo {
  double delay_s = 0.0;
  double fps = 0.0;
  std::vector<HudToolLine> tools;
};

struct HudOptions {
  double font_scale = 0.5;
  int thickness = 1;
  int padding_px = 6;
  double background_alpha = 0.6;  ///< opacity of the dark box behind the text
  void validate() const;
};

/// "delay 250 ms", "fps 60.0", "PSM1: ok, alpha 0.50", ...
[[nodiscard]] std::vector<std::string> hudLines(const HudInfo& info);

/// The lines as a CV_8UC4 image, PREMULTIPLIED BGRA (white text on a dark translucent box),
/// rows top-down. Empty lines give an empty image.
[[nodiscard]] cv::Mat renderHud(const std::vector<std::string>& lines,
                                const HudOptions& options = {});

}  // namespace sarpd::render
