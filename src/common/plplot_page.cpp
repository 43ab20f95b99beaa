#include <mutex>
#include <plplot.h>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/common/plplot_page.hpp>

namespace sarpd {

namespace {

// PLplot's process-wide state is guarded by one lock for the process: a library's global needs
// a global guard (the one piece of global state in sarpd, for a library that has it).
std::mutex& plplotMutex() {
  static std::mutex m;
  return m;
}

/// Ends the page's stream and goes back to the one current before, also when drawing throws.
class StreamGuard {
 public:
  StreamGuard() {
    plgstrm(&previous_);
    PLINT stream = 0;
    plmkstrm(&stream);  // a fresh stream: no settings leak in from (or out to) other PLplot users
  }
  ~StreamGuard() {
    plend1();
    plsstrm(previous_);
  }
  StreamGuard(const StreamGuard&) = delete;
  StreamGuard& operator=(const StreamGuard&) = delete;

 private:
  PLINT previous_ = 0;
};

}  // namespace

cv::Mat drawPlplotPage(int width, int height, std::span<const std::array<std::uint8_t, 3>> palette,
                       const std::function<void()>& draw) {
  if (width <= 0 || height <= 0)
    throw Error(fmt::format("PLplot page: size must be positive, got {} x {}", width, height));
  if (palette.empty()) throw Error("PLplot page: an empty palette");
  const std::lock_guard lock(plplotMutex());
  // memcairo draws over the buffer's content: start from a white page.
  cv::Mat rgb(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  {
    const StreamGuard stream;
    plsdev("memcairo");
    plsmem(width, height, rgb.data);
    for (std::size_t i = 0; i < palette.size(); ++i)
      plscol0(static_cast<PLINT>(i), palette[i][0], palette[i][1], palette[i][2]);
    plinit();
    pladv(0);
    draw();
  }
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

}  // namespace sarpd
