#pragma once
// The rule for every file an index names (a dataset's index.json, a capture set's
// captures.json): a path relative to the index's folder that stays inside it, also after
// following symbolic links. A recorded folder is outside input (docs/hardening.md): without this
// rule an index could make sarpd read, or overwrite on conversion, any file the user can.
#include <filesystem>
#include <string_view>

namespace sarpd {

/// `name` checked as a path inside `dir`: not empty, no NUL, not absolute, no ".." part, and
/// inside `dir` once links are followed (where the file or its folders exist). Returns the path
/// relative to `dir`, lexically normal. Throws sarpd::Error::inFile(file, field, ...) naming
/// `name` otherwise. Does not ask that the file exist.
[[nodiscard]] std::filesystem::path relativePathInside(const std::filesystem::path& dir,
                                                       std::string_view name, std::string_view file,
                                                       std::string_view field);

}  // namespace sarpd
