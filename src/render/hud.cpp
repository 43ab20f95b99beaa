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

std::vector<std::string> hudLines(const HudInfo& info) {
  std::vector<std::string> lines;
  lines.push_back(fmt::format("delay {:.0f} ms", info.delay_s * 1e3));
  lines.push_back(fmt::format("fps {:.1f}", info.fps));
  for (const auto& tool : info.tools) {
    lines.push_back(fmt::format("{}: {}, alpha {:.2f}", tool.name, tool.tracking, tool.alpha));
  }
  return lines;
}

cv::Mat renderHud(const std::vector<std::string>& lines, const HudOptions& options) {
  options.validate();
  if (lines.empty()) return {};
  constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
  int width = 0;
  int line_height = 0;
  for (const auto& line : lines) {
    int baseline = 0;
    const cv::Size size =
        cv::getTextSize(line, kFont, options.font_scale, options.thickness, &baseline);
    width = std::max(width, size.width);
    line_height = std::max(line_height, size.height + baseline);
  }
  const int gap = std::max(2, line_height / 3);
  const int pad = options.padding_px;
  const int rows = static_cast<int>(lines.size());
  const cv::Size image_size(width + 2 * pad, rows * line_height + (rows - 1) * gap + 2 * pad);
  // Draw white text on black as coverage, then build premultiplied BGRA from it.
  cv::Mat coverage(image_size, CV_8UC1, cv::Scalar(0));
  for (int i = 0; i < rows; ++i) {
    const int baseline_y = pad + i * (line_height + gap) + line_height * 3 / 4;
    cv::putText(coverage, lines[static_cast<std::size_t>(i)], cv::Point(pad, baseline_y), kFont,
                options.font_scale, cv::Scalar(255), options.thickness, cv::LINE_AA);
  }
  const double background = 255.0 * options.background_alpha;
  cv::Mat bgra(image_size, CV_8UC4);
  for (int y = 0; y < image_size.height; ++y) {
    const auto* c = coverage.ptr<std::uint8_t>(y);
    auto* out = bgra.ptr<cv::Vec4b>(y);
    for (int x = 0; x < image_size.width; ++x) {
      // Text (white, opaque) over the box (black, background_alpha), premultiplied.
      const double t = c[x] / 255.0;
      const double a = t * 255.0 + (1.0 - t) * background;
      const auto v = static_cast<std::uint8_t>(std::lround(t * 255.0));
      out[x] = cv::Vec4b(v, v, v, static_cast<std::uint8_t>(std::lround(a)));
    }
  }
  return bgra;
}

}  // namespace sarpd::render
