#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/render/hud.hpp>

namespace sarpd::render {

void HudOptions::validate() const {
  if (!(std::isfinite(font_scale) && font_scale > 0.0)) {
    throw Error::inOptions("HudOptions", "font_scale", "must be finite and positive");
  }
  if (thickness < 1) throw Error::inOptions("HudOptions", "thickness", "must be >= 1");
  if (padding_px < 0) throw Error::inOptions("HudOptions", "padding_px", "must be >= 0");
  if (!(background_alpha >= 0.0 && background_alpha <= 1.0)) {
    throw Error::inOptions("HudOptions", "background_alpha", "must be in [0, 1]");
  }
}

std::vector<HudLine> hudLines(const HudInfo& info) {
  std::vector<HudLine> lines;
  lines.push_back({fmt::format("delay {:.0f} ms", info.delay_s * 1e3)});
  lines.push_back({fmt::format("fps {:.1f}", info.fps)});
  for (const auto& tool : info.tools) {
    if (tool.uncertain.empty()) {
      lines.push_back({fmt::format("{}: {}, alpha {:.2f}", tool.name, tool.tracking, tool.alpha)});
    } else {
      lines.push_back({fmt::format("{}: UNCERTAIN ({}), {}, alpha {:.2f}", tool.name,
                                   tool.uncertain, tool.tracking, tool.alpha),
                       true});
    }
  }
  if (!info.camera.empty()) lines.push_back({info.camera});
  for (const auto& alert : info.alerts)
    lines.push_back({alert, true});
  return lines;
}

cv::Mat renderHud(const std::vector<HudLine>& lines, const HudOptions& options) {
  options.validate();
  if (lines.empty()) return {};
  constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
  int width = 0;
  int line_height = 0;
  for (const auto& line : lines) {
    int baseline = 0;
    const cv::Size size =
        cv::getTextSize(line.text, kFont, options.font_scale, options.thickness, &baseline);
    width = std::max(width, size.width);
    line_height = std::max(line_height, size.height + baseline);
  }
  const int gap = std::max(2, line_height / 3);
  const int pad = options.padding_px;
  const int rows = static_cast<int>(lines.size());
  const cv::Size image_size(width + 2 * pad, rows * line_height + (rows - 1) * gap + 2 * pad);
  // Draw the text on black as coverage, with the line's colour in a second image, then build
  // premultiplied BGRA from them.
  cv::Mat coverage(image_size, CV_8UC1, cv::Scalar(0));
  cv::Mat colour(image_size, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar kAlertBgr(70, 70, 255);
  for (int i = 0; i < rows; ++i) {
    const HudLine& line = lines[static_cast<std::size_t>(i)];
    const int top = pad + i * (line_height + gap);
    const int baseline_y = top + line_height * 3 / 4;
    cv::putText(coverage, line.text, cv::Point(pad, baseline_y), kFont, options.font_scale,
                cv::Scalar(255), options.thickness, cv::LINE_AA);
    if (line.alert) {
      const int band_top = std::max(0, top - gap / 2);
      const int band_bottom = std::min(image_size.height, top + line_height + gap / 2);
      colour.rowRange(band_top, band_bottom).setTo(kAlertBgr);
    }
  }
  const double background = 255.0 * options.background_alpha;
  cv::Mat bgra(image_size, CV_8UC4);
  for (int y = 0; y < image_size.height; ++y) {
    const auto* c = coverage.ptr<std::uint8_t>(y);
    const auto* rgb = colour.ptr<cv::Vec3b>(y);
    auto* out = bgra.ptr<cv::Vec4b>(y);
    for (int x = 0; x < image_size.width; ++x) {
      // Text (its colour, opaque) over the box (black, background_alpha), premultiplied.
      const double t = c[x] / 255.0;
      const double a = t * 255.0 + (1.0 - t) * background;
      cv::Vec4b p;
      for (int k = 0; k < 3; ++k)
        p[k] = static_cast<std::uint8_t>(std::lround(t * rgb[x][k]));
      p[3] = static_cast<std::uint8_t>(std::lround(a));
      out[x] = p;
    }
  }
  return bgra;
}

HudOptions hudOptionsFor(cv::Size display) {
  constexpr double kReferenceRows = 576.0;  // HudOptions' defaults are sized for this display
  const double s = display.height / kReferenceRows;
  HudOptions o;
  o.font_scale = HudOptions{}.font_scale * s;
  o.thickness = std::max(1, static_cast<int>(std::lround(s)));
  o.padding_px = std::max(2, static_cast<int>(std::lround(HudOptions{}.padding_px * s)));
  return o;
}

cv::Mat renderHudWithin(const std::vector<HudLine>& lines, cv::Size display, double max_share) {
  if (display.width <= 0 || display.height <= 0)
    throw Error(fmt::format("renderHudWithin: the display must be non-empty, got {}x{}",
                            display.width, display.height));
  if (!(max_share > 0.0 && max_share <= 1.0))
    throw Error(fmt::format("renderHudWithin: max_share must be in (0, 1], got {}", max_share));
  HudOptions options = hudOptionsFor(display);
  cv::Mat hud = renderHud(lines, options);
  const double budget = max_share * display.area();
  // The text's area goes with the square of its scale: shrink by the root of the excess, a little
  // more each time (the padding and thickness round), until it fits.
  for (int i = 0; i < 8 && !hud.empty(); ++i) {
    const double area_share = budget / static_cast<double>(hud.total());
    const double width_share = static_cast<double>(display.width) / hud.cols;
    const double shrink = std::min(std::sqrt(area_share), width_share);
    if (shrink >= 1.0) break;
    options.font_scale *= 0.97 * shrink;
    options.padding_px = std::max(1, static_cast<int>(options.padding_px * shrink));
    options.thickness = std::max(1, static_cast<int>(std::lround(options.thickness * shrink)));
    hud = renderHud(lines, options);
  }
  return hud;
}

}  // namespace sarpd::render
