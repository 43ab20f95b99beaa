#pragma once

// The calibration target: a planar checkerboard, described by its inner corners (OpenCV's
// convention: a board of 9 x 6 squares has 8 x 5 inner corners) and the side of a square.
// Its frame ("board"): origin at the first inner corner, x along a row of corners (cols of
// them), y down the columns (rows of them), z into the board, so corner (c, r) sits at
// (c s, r s, 0), the order cv::findChessboardCornersSB returns them in.

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/geometry/types.hpp>

namespace sarpd::calibration {

struct CheckerboardSpec {
  int cols = 0;  ///< inner corners along a row
  int rows = 0;  ///< inner corners along a column
  double square_m = 0.0;

  [[nodiscard]] int cornerCount() const { return cols * rows; }
  /// Throws sarpd::Error::inOptions("CheckerboardSpec", field, ...) unless 3 <= cols, rows <= 64,
  /// cols != rows (a square board's corners could be ordered from any of four sides; a
  /// rectangular one's from two, which the calibration tells apart) and 0 < square_m <= 0.1.
  void validate() const;
};

/// "COLSxROWS" (inner corners, e.g. "8x5") -> cols, rows; sarpd::Error naming `option` otherwise.
[[nodiscard]] std::pair<int, int> parseBoardSize(const std::string& text,
                                                 const std::string& option);

/// The corners in the board frame, row by row, at square size `square_m` (the spec's when
/// omitted): corner (c, r) at index r * cols + c.
[[nodiscard]] std::vector<geometry::Vec3> boardCorners(const CheckerboardSpec& board);
[[nodiscard]] std::vector<geometry::Vec3> boardCorners(const CheckerboardSpec& board,
                                                       double square_m);

/// The inner corners found by cv::findChessboardCornersSB (exhaustive, sub-pixel accuracy
/// flags) in a BGR or grey 8-bit image, in the board's order; nullopt when the whole board is
/// not found. The board's first corner may be either end (a rectangular board looks the same
/// turned half a turn): reversedCorners gives the other reading.
[[nodiscard]] std::optional<std::vector<geometry::Vec2>> detectCheckerboard(
    const cv::Mat& image, const CheckerboardSpec& board);

/// The same corners read from the other end (the board turned half a turn about its centre).
[[nodiscard]] std::vector<geometry::Vec2> reversedCorners(
    const std::vector<geometry::Vec2>& corners);

}  // namespace sarpd::calibration
