// Linked into the ThreadSanitizer build's programs only (cmake/Sanitizers.cmake,
// sarpd_tsan_serial_opencv). Debian's OpenCV runs cv::parallel_for_ on TBB, which is not
// instrumented: TSan cannot see TBB hand a parallel body to a worker or join it, so every body
// looks like it races with its caller, in both directions (docs/hardening.md).
// OPENCV_FOR_THREADS_NUM=1 does not keep TBB's workers out; cv::setNumThreads(0) runs every
// parallel body in the calling thread. It runs before main(), before any thread of ours exists.
// TSan then checks sarpd's own threads; the parallel bodies write disjoint rows, which ASan checks
// for bounds.

#include <opencv2/core/utility.hpp>

namespace {

const bool kOpenCvSerial = [] {
  cv::setNumThreads(0);
  return true;
}();

}  // namespace
