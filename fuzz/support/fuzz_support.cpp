#include "fuzz_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <system_error>
#include <unistd.h>

namespace sarpd::fuzz {

namespace fs = std::filesystem;

namespace {

// The scratch folder's owner: removes it when the process ends normally. A function-local
// static because libFuzzer's entry point is a free function with no state of its own.
class ScratchFolder {
 public:
  ScratchFolder() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern =
        (fs::path(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") / "sarpd-fuzz-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) failBug("cannot make a scratch folder in " + pattern);
    path_ = pattern;
  }
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

bool plainName(std::string_view name) {
  if (name.empty() || name.size() > 64 || name == "." || name == "..") return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

void writeBytes(const fs::path& file, std::string_view bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) failBug("cannot write " + file.string());
}

}  // namespace

void failBug(const std::string& what) {
  std::fprintf(stderr, "sarpd fuzz: BUG: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

const fs::path& scratchDir() {
  static const ScratchFolder folder;
  return folder.path();
}

fs::path writeScratchFile(std::string_view name, std::string_view bytes) {
  const fs::path file = scratchDir() / name;
  writeBytes(file, bytes);
  return file;
}

fs::path freshScratchFolder(std::string_view name) {
  const fs::path dir = scratchDir() / name;
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  return dir;
}

void linkFolderInto(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  for (const auto& entry : fs::recursive_directory_iterator(from)) {
    const fs::path target = to / fs::relative(entry.path(), from);
    if (entry.is_directory()) {
      fs::create_directories(target);
      continue;
    }
    std::error_code ec;
    fs::create_hard_link(entry.path(), target, ec);
    if (ec) fs::copy_file(entry.path(), target, fs::copy_options::overwrite_existing);
  }
}

std::vector<std::pair<std::string, std::string>> splitFiles(std::string_view input) {
  constexpr std::string_view kMarker = "--- ";
  std::vector<std::pair<std::string, std::string>> files;
  std::size_t at = input.starts_with(kMarker) ? 0 : input.find("\n--- ");
  if (at == std::string_view::npos) return files;
  if (at != 0) ++at;  // past the newline
  while (at < input.size()) {
    const std::size_t name_begin = at + kMarker.size();
    const std::size_t name_end = input.find('\n', name_begin);
    if (name_end == std::string_view::npos) break;
    const std::size_t next = input.find("\n--- ", name_end);
    const std::size_t body_end = next == std::string_view::npos ? input.size() : next + 1;
    const std::string_view name = input.substr(name_begin, name_end - name_begin);
    if (plainName(name))
      files.emplace_back(std::string(name),
                         std::string(input.substr(name_end + 1, body_end - name_end - 1)));
    at = body_end;
  }
  return files;
}

void writeFiles(const fs::path& dir, std::string_view input) {
  for (const auto& [name, bytes] : splitFiles(input))
    writeBytes(dir / name, bytes);
}

fs::path dataDir(std::string_view name) {
  return fs::path(SARPD_FUZZ_DATA_DIR) / name;
}

}  // namespace sarpd::fuzz
