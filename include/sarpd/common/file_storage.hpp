#pragma once

// Opening OpenCV FileStorage files (XML/YAML) for reading, with every failure turned into one
// sarpd::Error that names the file. Shared by the readers of calibration, tool keypoint and
// recorded-motion files. Target: sarpd::file_storage (OpenCV core).

#include <filesystem>
#include <string>

#include <opencv2/core.hpp>

namespace sarpd {

/// The file open for reading. Throws sarpd::Error "<file>: cannot open file (no such file)",
/// "<file>: empty file" or "<file>: malformed OpenCV FileStorage file: line N: <parser message>".
[[nodiscard]] cv::FileStorage openFileStorageForReading(const std::filesystem::path& path);

/// A cv::Exception's description on one line, without OpenCV's source paths: "line 19:
/// Mismatched closing tag" for a parse error in `file`.
[[nodiscard]] std::string describeCvError(const cv::Exception& e, const std::string& file);

/// `s` with newlines turned into spaces and trailing spaces removed.
[[nodiscard]] std::string oneLine(std::string s);

}  // namespace sarpd
