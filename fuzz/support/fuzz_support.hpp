#pragma once
// What every fuzz target of fuzz/ shares (docs/hardening.md):
//  - a scratch folder of the process, for the readers that take a path (most of sarpd's);
//  - the multi-file input: one fuzz input holding several files of a folder (a dataset's JSON
//    files, a capture set), "--- <name>\n" before each file;
//  - the rule every parser must keep: bad input ends in sarpd::Error, nothing else. Any other
//    exception is reported and aborts, which libFuzzer (and the corpus replay) count as a crash.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <sarpd/common/error.hpp>

namespace sarpd::fuzz {

/// The fuzz input as text (parsers see bytes; NUL and invalid UTF-8 included).
[[nodiscard]] inline std::string_view asText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// A folder of this process under $TMPDIR (or /tmp), made on first use and removed when the
/// process ends normally. Fuzz targets run one input at a time, so one folder is enough.
[[nodiscard]] const std::filesystem::path& scratchDir();

/// Writes `bytes` to scratchDir()/name (name is a plain file name) and returns the path.
std::filesystem::path writeScratchFile(std::string_view name, std::string_view bytes);

/// An empty folder scratchDir()/name, made afresh (what was there is removed).
std::filesystem::path freshScratchFolder(std::string_view name);

/// The files of `from` (a folder of fuzz/data), and its folders, put into `to` as hard links
/// (copies where `to` is on another file system): cheap enough for every input, and inside `to`
/// as a reader sees it (a symbolic link would lead out of it).
void linkFolderInto(const std::filesystem::path& from, const std::filesystem::path& to);

/// The files of a multi-file input: "--- <name>\n<bytes>" repeated. Text before the first
/// marker is ignored; names other than [A-Za-z0-9_.-]{1,64} (no "." or "..") are skipped, so
/// a file can never be written outside its folder.
[[nodiscard]] std::vector<std::pair<std::string, std::string>> splitFiles(std::string_view input);

/// Writes splitFiles(input) into `dir`.
void writeFiles(const std::filesystem::path& dir, std::string_view input);

/// The folder of a fuzz target's fixed data (fuzz/data/<name>), from the build.
[[nodiscard]] std::filesystem::path dataDir(std::string_view name);

/// Prints `what` to stderr and aborts (a crash to libFuzzer).
[[noreturn]] void failBug(const std::string& what);

/// failBug(what) unless `condition`: the invariants a parsed value must keep.
inline void check(bool condition, const char* what) {
  if (!condition) failBug(std::string("invariant broken: ") + what);
}

/// Runs `parse`; a sarpd::Error is the expected outcome of bad input (its message must name
/// the problem: not empty). Anything else thrown is a bug: printed, then abort().
template <typename Parse>
void expectOnlySarpdErrors(Parse&& parse) {
  try {
    std::forward<Parse>(parse)();
  } catch (const sarpd::Error& e) {
    if (std::string_view(e.what()).empty()) failBug("sarpd::Error with an empty message");
  } catch (const std::exception& e) {
    failBug(std::string("an exception other than sarpd::Error escaped the parser: ") + e.what());
  } catch (...) {
    failBug("a non-std exception escaped the parser");
  }
}

}  // namespace sarpd::fuzz
