#include <opencv2/imgproc.hpp>

#include <sarpd/sim/demo_video.hpp>

namespace sarpd::sim {

cv::Mat composeDemoFrame(const cv::Mat& ar_side_by_side, const cv::Mat& left,
                         const cv::Mat& right) {
  const int w = ar_side_by_side.cols;
  const int h = ar_side_by_side.rows;
  cv::Mat out(h + h / 2, w, CV_8UC3, cv::Scalar(0, 0, 0));
  ar_side_by_side.copyTo(out(cv::Rect(0, 0, w, h)));
  cv::Mat plain;
  cv::hconcat(left, right, plain);
  if (plain.channels() == 1) cv::cvtColor(plain, plain, cv::COLOR_GRAY2BGR);  // a grey camera's
  cv::Mat half;
  cv::resize(plain, half, cv::Size(w / 2, h / 2), 0.0, 0.0, cv::INTER_AREA);
  half.copyTo(out(cv::Rect(0, h, half.cols, half.rows)));
  const cv::Scalar white(255, 255, 255);
  cv::putText(out, "predictive display (stereo, left | right)", cv::Point(10, h - 12),
              cv::FONT_HERSHEY_SIMPLEX, 0.6, white, 1, cv::LINE_AA);
  cv::putText(out, "same moment without prediction", cv::Point(w / 2 + 20, h + 30),
              cv::FONT_HERSHEY_SIMPLEX, 0.7, white, 1, cv::LINE_AA);
  cv::putText(out, "(delayed images only)", cv::Point(w / 2 + 20, h + 60), cv::FONT_HERSHEY_SIMPLEX,
              0.6, white, 1, cv::LINE_AA);
  return out;
}

}  // namespace sarpd::sim
