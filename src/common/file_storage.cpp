#include <algorithm>
#include <cstddef>
#include <fstream>
#include <iterator>
#include <optional>
#include <string_view>
#include <system_error>

#include <fmt/format.h>

#include <sarpd/common/child_process_call.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/common/file_storage.hpp>

namespace sarpd {

std::string oneLine(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && s.back() == ' ')
    s.pop_back();
  return s;
}

std::string describeCvError(const cv::Exception& e, const std::string& file) {
  // OpenCV 4.6 puts a parse error's description ("<file>(<line>): <message>") in `func` and the
  // parser function's name in `err`, or the reverse: take whichever names the file.
  std::string text = e.err;
  if (e.func.rfind(file, 0) == 0) text = e.func;
  if (text.rfind(file + "(", 0) == 0) {
    const std::size_t close = text.find("): ", file.size());
    if (close != std::string::npos) {
      text = "line " + text.substr(file.size() + 1, close - file.size() - 1) + ": " +
             text.substr(close + 3);
    }
  }
  if (text.empty()) text = e.msg;
  return oneLine(text);
}

std::optional<std::string> crashesOpenCvParser(std::string_view text) {
  // XML and YAML are text: a NUL byte means the file is something else.
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos)
    return fmt::format("not a text file (a NUL byte at offset {})", nul);
  // The file ends inside a tag, just after an attribute's '=' ('<?xml version=', '<K type_id=  ',
  // whatever comes before): the XML parser reads past the end. Every prefix of a valid file was
  // tried (file_storage_test); these were the only ones that crashed.
  const std::size_t last = text.find_last_not_of(" \t\r\n");
  if (last != std::string_view::npos && text[last] == '=') {
    const std::size_t open = text.rfind('<', last);
    const std::size_t close = text.rfind('>', last);
    if (open != std::string_view::npos && (close == std::string_view::npos || close < open))
      return "malformed XML: the file ends inside a tag, after an attribute's '='";
  }
  // A carriage return that ends no line ('\r' without '\n') right after an '=' (spaces and tabs
  // between): the XML parser takes it for the end of the line and, on the file's last line, reads
  // a next line that is not there (fuzz/opencv_calibration, in CI's 20 s: "<?xml v=\r\"op0e").
  // Lone carriage returns elsewhere, and CRLF line ends, parse or fail cleanly.
  // The same after line breaks: "<?xml v=\r\n\r\r..." crashed it too (CI's 20 s, 2026-12-24), so
  // every space, tab and line break after an '=' is looked at.
  for (std::size_t eq = text.find('='); eq != std::string_view::npos; eq = text.find('=', eq + 1)) {
    for (std::size_t at = eq + 1;
         at < text.size() && std::string_view(" \t\r\n").find(text[at]) != std::string_view::npos;
         ++at) {
      if (text[at] == '\r' && (at + 1 == text.size() || text[at + 1] != '\n'))
        return fmt::format(
            "malformed XML: a carriage return without a line feed after the '=' at offset {}", eq);
    }
  }
  // A tag on a line of its own at the top level ('!m' in column 0): OpenCV writes tags only after
  // a key ("K: !!opencv-matrix"), and on some files that follow one ("!m\n a: d\nD: -x") its YAML
  // parser loops for ever (fuzz/opencv_calibration, in CI's 20 s).
  for (std::size_t at = 0; at < text.size();) {
    if (text[at] == '!') {
      const std::size_t line =
          static_cast<std::size_t>(
              std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n')) +
          1;
      return fmt::format("malformed YAML: a tag ('!') at the start of line {}, outside any key",
                         line);
    }
    const std::size_t eol = text.find('\n', at);
    if (eol == std::string_view::npos) break;
    at = eol + 1;
  }
  return std::nullopt;
}

namespace {

// OpenCV's parse of the file, with its exceptions turned into the file's sarpd::Error.
cv::FileStorage parseFileStorage(const std::string& file) {
  cv::FileStorage fs;
  try {
    if (!fs.open(file, cv::FileStorage::READ)) {
      throw Error::inFile(file, "", "cannot open or parse as an OpenCV FileStorage file");
    }
  } catch (const cv::Exception& e) {
    throw Error::inFile(
        file, "", fmt::format("malformed OpenCV FileStorage file: {}", describeCvError(e, file)));
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    // OpenCV's parsers also throw the standard library's exceptions (std::length_error on a
    // huge string length: fuzz/opencv_calibration).
    throw Error::inFile(file, "", fmt::format("malformed OpenCV FileStorage file: {}", e.what()));
  }
  return fs;
}

// OpenCV 4.6's parsers crash or loop for ever on some malformed files, and the fuzz targets find
// new shapes of both faster than rules can name them. So the file is parsed once in a child
// process first: a crash or an endless loop there becomes the file's sarpd::Error here.
void trialParseInChildProcess(const std::string& file, double time_limit_s) {
  const ChildCallResult trial =
      callInChildProcess([&] { (void)parseFileStorage(file); }, time_limit_s);
  switch (trial.status) {
    case ChildCallStatus::kReturned:
      return;
    case ChildCallStatus::kThrew:
      throw Error(trial.message);  // parseFileStorage's own "<file>: ..." message
    case ChildCallStatus::kCrashed:
      throw Error::inFile(
          file, "",
          fmt::format("malformed OpenCV FileStorage file: OpenCV's parser crashed on it ({})",
                      trial.message));
    case ChildCallStatus::kTimedOut:
      throw Error::inFile(file, "",
                          fmt::format("malformed OpenCV FileStorage file: OpenCV's parser did not "
                                      "finish on it ({}); it loops for ever on some malformed "
                                      "files",
                                      trial.message));
  }
}

}  // namespace

double fileStorageParseTimeLimit(std::uintmax_t file_bytes) {
  // docs/hardening.md: the largest file sarpd ships (a recording's 490 kB of kinematics, 3 s
  // here) parses in under 0.1 s in the fuzz build, and a calibration in about a millisecond;
  // libFuzzer's inputs (at most 64 kB, 1.3 s) stay well inside its 10 s timeout.
  return 1.0 + 4.0 * static_cast<double>(file_bytes) / 1e6;
}

cv::FileStorage openFileStorageForReading(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw Error::inFile(file, "", "cannot open file (no such file)");
  }
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (bytes == 0 && !ec) throw Error::inFile(file, "", "empty file");
  // The shapes known to crash or hang OpenCV 4.6's parsers are refused with their reason; the
  // trial parse in a child process catches the shapes nobody has named yet.
  {
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (const std::optional<std::string> why = crashesOpenCvParser(text))
      throw Error::inFile(file, "", *why);
  }
  trialParseInChildProcess(file, fileStorageParseTimeLimit(ec ? 0 : bytes));
  return parseFileStorage(file);
}

}  // namespace sarpd
