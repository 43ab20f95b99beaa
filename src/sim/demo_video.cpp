#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/render/hud.hpp>
#include <sarpd/sim/demo_video.hpp>

namespace sarpd::sim {
namespace {

// The labels' text is the HUD's, sized to the display as the HUD is, and a fifth larger.
constexpr double kLabelOverHud = 1.2;

cv::Mat asBgr(const cv::Mat& image) {
  if (image.channels() == 3) return image;
  cv::Mat bgr;
  cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);  // a grey camera's
  return bgr;
}

// Both eyes side by side at half size, into `target` (W x H/2 for W x H eyes).
void drawEyesAtHalfSize(const cv::Mat& left, const cv::Mat& right, cv::Mat target) {
  cv::Mat both;
  cv::hconcat(asBgr(left), asBgr(right), both);
  cv::resize(both, target, target.size(), 0.0, 0.0, cv::INTER_AREA);
}

// A label on a dark box, at `origin` (its top left), sized for a display `display_rows` high.
void drawLabel(cv::Mat& frame, const std::string& text, cv::Point origin, int display_rows) {
  const render::HudOptions hud = render::hudOptionsFor(cv::Size(1, display_rows));
  const double scale = kLabelOverHud * hud.font_scale;
  const int thickness = hud.thickness;
  int baseline = 0;
  const cv::Size size =
      cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
  const int pad = std::max(2, size.height / 3);
  const cv::Rect box =
      cv::Rect(origin, cv::Size(size.width + 2 * pad, size.height + baseline + 2 * pad)) &
      cv::Rect(0, 0, frame.cols, frame.rows);
  cv::Mat roi = frame(box);
  roi *= 0.35;  // darkened, so the text reads over any image
  cv::putText(frame, text, origin + cv::Point(pad, pad + size.height), cv::FONT_HERSHEY_SIMPLEX,
              scale, cv::Scalar(255, 255, 255), thickness, cv::LINE_AA);
}

}  // namespace

cv::Mat composeDemoFrame(const cv::Mat& ar_side_by_side, const cv::Mat& left,
                         const cv::Mat& right) {
  const int w = ar_side_by_side.cols;
  const int h = ar_side_by_side.rows;
  cv::Mat out(h + h / 2, w, CV_8UC3, cv::Scalar(0, 0, 0));
  ar_side_by_side.copyTo(out(cv::Rect(0, 0, w, h)));
  drawEyesAtHalfSize(left, right, out(cv::Rect(0, h, w / 2, h / 2)));
  const int margin = std::max(4, h / 64);
  drawLabel(out, "predictive display (stereo, left | right)", cv::Point(margin, h - h / 12), h);
  drawLabel(out, "delayed view, no prediction", cv::Point(margin, h + margin), h);
  return out;
}

void drawFutureView(cv::Mat& frame, const cv::Mat& left, const cv::Mat& right) {
  const int w = frame.cols;
  const int h = frame.rows * 2 / 3;  // the display's rows
  cv::Mat quarter = frame(cv::Rect(w / 2, h, w - w / 2, frame.rows - h));
  const int margin = std::max(4, h / 64);
  if (left.empty()) {
    quarter.setTo(cv::Scalar(96, 96, 96));
    drawLabel(frame, "true future view: not taken (the run ended first)",
              cv::Point(w / 2 + margin, h + margin), h);
    return;
  }
  drawEyesAtHalfSize(left, right, quarter);
  drawLabel(frame, "true future view (t + d/2): what the prediction is scored against",
            cv::Point(w / 2 + margin, h + margin), h);
}

DemoVideo::DemoVideo(TimeNs half_delay, TimeNs end, FrameSink sink)
    : half_delay_(half_delay), end_(end), sink_(std::move(sink)) {
  if (half_delay_ < 0) throw Error("DemoVideo: the half delay must be >= 0");
}

void DemoVideo::displayed(TimeNs t, const cv::Mat& ar_side_by_side, const cv::Mat& left,
                          const cv::Mat& right) {
  if (!sink_) return;
  held_.push_back({t, composeDemoFrame(ar_side_by_side, left, right)});
}

void DemoVideo::taken(TimeNs stamp, const cv::Mat& left, const cv::Mat& right) {
  // The 1 us slack absorbs the rounding of frame times to whole nanoseconds (as RunScorer's).
  constexpr TimeNs kSlackNs = 1000;
  while (!held_.empty() && held_.front().t + half_delay_ <= stamp + kSlackNs) {
    drawFutureView(held_.front().frame, left, right);
    send(held_.front());
    held_.pop_front();
  }
}

void DemoVideo::finish() {
  for (Held& held : held_) {
    drawFutureView(held.frame, {}, {});
    send(held);
  }
  held_.clear();
}

void DemoVideo::send(Held& held) {
  const double progress =
      end_ > 0 ? std::min(1.0, static_cast<double>(held.t) / static_cast<double>(end_)) : 1.0;
  sink_(held.frame, progress);
}

}  // namespace sarpd::sim
