#pragma once

// The head-up display: a few lines of text (delay, fps, per-tool tracking status and opacity)
// drawn on the CPU with OpenCV's Hershey fonts into a small BGRA image, which the renderer blends
// into a corner of each eye. No font files are needed. Alerts (a stale video, a rejected input, an
// uncertain overlay: issue 10) are drawn in red below the status lines, so a surgeon never takes
// an overlay for live when it is not.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/render/render_options.hpp>

namespace sarpd::render {

struct HudToolLine {
  std::string name;  ///< e.g. "PSM1"
  std::string tracking = "ok";
  float alpha = 0.0F;
  /// Non-empty: the overlay cannot be trusted now, and why ("video stale", "lost", ...); the
  /// line becomes an alert.
  std::string uncertain{};
};

struct HudInfo {
  double delay_s = 0.0;
  double fps = 0.0;
  std::vector<HudToolLine> tools;
  /// A moving endoscope: which camera the tools are drawn from, e.g. "camera: predicted,
  /// dynamic 21 ms, 3/4 joints" (empty with a fixed camera: no line).
  std::string camera{};
  std::vector<std::string> alerts{};  ///< drawn in red after the tools, e.g. "VIDEO STALE 1.2 s"
};

struct HudLine {
  std::string text;
  bool alert = false;  ///< red instead of white
};

struct HudOptions {
  double font_scale = 0.5;
  int thickness = 1;
  int padding_px = 6;
  double background_alpha = 0.6;  ///< opacity of the dark box behind the text
  void validate() const;
};

/// "delay 250 ms", "fps 60.0", "PSM1: ok, alpha 0.50", ..., the camera's line, then the alerts;
/// "PSM1: UNCERTAIN (lost), lost 20%, alpha 0.50" for an uncertain tool (an alert).
[[nodiscard]] std::vector<HudLine> hudLines(const HudInfo& info);

/// The lines as a CV_8UC4 image, PREMULTIPLIED BGRA (white text, alerts red, on a dark
/// translucent box), rows top-down. No lines give an empty image.
[[nodiscard]] cv::Mat renderHud(const std::vector<HudLine>& lines, const HudOptions& options = {});

/// The HUD's text sized to the display it is drawn on: HudOptions' defaults at 576 rows, scaled
/// in proportion to `display.height` (font, thickness and padding).
[[nodiscard]] HudOptions hudOptionsFor(cv::Size display);

/// renderHud with hudOptionsFor(display), shrunk where needed so that the HUD covers at most
/// `max_share` of the display's area and fits its width. Throws sarpd::Error unless the display
/// is non-empty and 0 < max_share <= 1.
[[nodiscard]] cv::Mat renderHudWithin(const std::vector<HudLine>& lines, cv::Size display,
                                      double max_share = 0.10);

}  // namespace sarpd::render
