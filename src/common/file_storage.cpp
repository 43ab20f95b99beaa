#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <system_error>

#include <fmt/format.h>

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

cv::FileStorage openFileStorageForReading(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw Error::inFile(file, "", "cannot open file (no such file)");
  }
  if (std::filesystem::file_size(path, ec) == 0 && !ec) throw Error::inFile(file, "", "empty file");
  // OpenCV 4.6's XML parser dereferences a null pointer on some malformed files (found by
  // fuzz/tooltrack_files), so those are refused before it sees them:
  //   - XML and YAML are text: a NUL byte means the file is something else;
  //   - an XML declaration that never ends ("<?xml s=" and nothing after it).
  {
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
      throw Error::inFile(file, "", fmt::format("not a text file (a NUL byte at offset {})", nul));
    const std::size_t start = text.find_first_not_of(" \t\r\n");
    if (start != std::string::npos && text.compare(start, 5, "<?xml") == 0 &&
        text.find("?>", start) == std::string::npos)
      throw Error::inFile(file, "", "malformed XML: the declaration '<?xml' has no '?>'");
  }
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

}  // namespace sarpd
