// The checkerboard target and its detection (checkerboard.hpp).

#include <algorithm>
#include <cmath>
#include <regex>

#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <sarpd/calibration/checkerboard.hpp>
#include <sarpd/common/error.hpp>

namespace sarpd::calibration {

void CheckerboardSpec::validate() const {
  constexpr const char* kOptions = "CheckerboardSpec";
  if (cols < 3 || cols > 64)
    throw Error::inOptions(kOptions, "cols", fmt::format("must be in [3, 64], got {}", cols));
  if (rows < 3 || rows > 64)
    throw Error::inOptions(kOptions, "rows", fmt::format("must be in [3, 64], got {}", rows));
  if (cols == rows)
    throw Error::inOptions(kOptions, "rows",
                           fmt::format("must differ from cols ({}): a square board's corners "
                                       "cannot be told apart from its turned copies",
                                       cols));
  if (!(std::isfinite(square_m) && square_m > 0.0 && square_m <= 0.1))
    throw Error::inOptions(kOptions, "square_m",
                           fmt::format("must be in (0, 0.1] m, got {}", square_m));
}

std::pair<int, int> parseBoardSize(const std::string& text, const std::string& option) {
  static const std::regex kPattern(R"(^\s*(\d{1,3})\s*[xX]\s*(\d{1,3})\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, kPattern))
    throw Error(
        fmt::format("{}: expected COLSxROWS inner corners (e.g. 8x5), got '{}'", option, text));
  return {std::stoi(m[1].str()), std::stoi(m[2].str())};
}

std::vector<geometry::Vec3> boardCorners(const CheckerboardSpec& board, double square_m) {
  std::vector<geometry::Vec3> corners;
  corners.reserve(static_cast<std::size_t>(std::max(0, board.cornerCount())));
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.cols; ++c)
      corners.emplace_back(c * square_m, r * square_m, 0.0);
  return corners;
}

std::vector<geometry::Vec3> boardCorners(const CheckerboardSpec& board) {
  return boardCorners(board, board.square_m);
}

std::optional<std::vector<geometry::Vec2>> detectCheckerboard(const cv::Mat& image,
                                                              const CheckerboardSpec& board) {
  if (image.empty() || image.depth() != CV_8U) return std::nullopt;
  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 1)
    grey = image;
  else
    return std::nullopt;
  std::vector<cv::Point2f> found;
  const bool ok = cv::findChessboardCornersSB(grey, cv::Size(board.cols, board.rows), found,
                                              cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY);
  if (!ok || static_cast<int>(found.size()) != board.cornerCount()) return std::nullopt;
  std::vector<geometry::Vec2> corners;
  corners.reserve(found.size());
  for (const cv::Point2f& p : found)
    corners.emplace_back(p.x, p.y);
  return corners;
}

std::vector<geometry::Vec2> reversedCorners(const std::vector<geometry::Vec2>& corners) {
  return {corners.rbegin(), corners.rend()};
}

}  // namespace sarpd::calibration
