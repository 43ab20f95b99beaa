#include <fmt/format.h>
#include <opencv2/core.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/silhouette.hpp>

namespace sarpd::sim {
namespace {

void checkMask(const cv::Mat& m, const char* name) {
  if (m.empty()) throw Error(fmt::format("maskIoU: mask {} is empty (no pixels)", name));
  if (m.type() != CV_8UC1)
    throw Error(fmt::format("maskIoU: mask {} must be CV_8UC1, got {} channel(s) of depth {}", name,
                            m.channels(), m.depth()));
}

}  // namespace

MaskOverlap maskOverlap(const cv::Mat& a, const cv::Mat& b) {
  checkMask(a, "a");
  checkMask(b, "b");
  if (a.size() != b.size())
    throw Error(fmt::format("maskIoU: masks differ in size: a is {}x{}, b is {}x{}", a.cols, a.rows,
                            b.cols, b.rows));
  // min/max, not bitwise and/or: masks are "non-zero = inside", and 1 & 2 == 0.
  cv::Mat both;
  cv::Mat either;
  cv::min(a, b, both);
  cv::max(a, b, either);
  MaskOverlap o;
  o.intersection = static_cast<std::size_t>(cv::countNonZero(both));
  o.union_ = static_cast<std::size_t>(cv::countNonZero(either));
  return o;
}

std::optional<double> maskIoU(const cv::Mat& a, const cv::Mat& b) {
  const MaskOverlap o = maskOverlap(a, b);
  if (o.union_ == 0) return std::nullopt;
  return static_cast<double>(o.intersection) / static_cast<double>(o.union_);
}

}  // namespace sarpd::sim
