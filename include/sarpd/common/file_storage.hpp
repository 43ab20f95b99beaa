#pragma once

// Opening OpenCV FileStorage files (XML/YAML) for reading, with every failure turned into one
// sarpd::Error that names the file. Shared by the readers of calibration, tool keypoint and
// recorded-motion files. Target: sarpd::file_storage (OpenCV core).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <opencv2/core.hpp>

namespace sarpd {

/// The file open for reading. Throws sarpd::Error "<file>: cannot open file (no such file)",
/// "<file>: empty file", "<file>: <crashesOpenCvParser's reason>" or "<file>: malformed OpenCV
/// FileStorage file: line N: <parser message>". OpenCV parses the file once in a child process
/// first (callInChildProcess), so a parser crash or endless loop not yet named by
/// crashesOpenCvParser is also an error ("... OpenCV's parser crashed on it (killed by signal
/// 11 (SIGSEGV))", "... did not finish on it (ran past 1.00107 s) ...").
[[nodiscard]] cv::FileStorage openFileStorageForReading(const std::filesystem::path& path);

/// How long the child process's parse of a file of `file_bytes` may take: 1 s plus 4 s per MB.
[[nodiscard]] double fileStorageParseTimeLimit(std::uintmax_t file_bytes);

/// Why OpenCV 4.6's parser would crash on `text` (a file's whole content), or nothing: a NUL
/// byte, or the end of the file inside an XML tag just after an attribute's '='. The fuzz targets
/// found both; openFileStorageForReading refuses such files with this reason.
[[nodiscard]] std::optional<std::string> crashesOpenCvParser(std::string_view text);

/// A cv::Exception's description on one line, without OpenCV's source paths: "line 19:
/// Mismatched closing tag" for a parse error in `file`.
[[nodiscard]] std::string describeCvError(const cv::Exception& e, const std::string& file);

/// `s` with newlines turned into spaces and trailing spaces removed.
[[nodiscard]] std::string oneLine(std::string s);

}  // namespace sarpd
