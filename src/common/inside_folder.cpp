#include <algorithm>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/common/inside_folder.hpp>

namespace sarpd {

namespace fs = std::filesystem;

fs::path relativePathInside(const fs::path& dir, std::string_view name, std::string_view file,
                            std::string_view field) {
  // The name as printed in a message: a NUL would cut the message short.
  std::string shown(name);
  std::replace(shown.begin(), shown.end(), '\0', '?');
  if (name.empty())
    throw Error::inFile(file, field, "empty: expected a path relative to the folder");
  if (name.find('\0') != std::string_view::npos)
    throw Error::inFile(file, field, fmt::format("'{}' contains a NUL character", shown));
  const fs::path relative = fs::path(std::string(name)).lexically_normal();
  if (relative.is_absolute() || relative.has_root_name() || relative.has_root_directory())
    throw Error::inFile(file, field,
                        fmt::format("'{}' must be a path relative to the folder", shown));
  for (const fs::path& part : fs::path(std::string(name)))
    if (part == "..")
      throw Error::inFile(file, field, fmt::format("'{}' names a file outside the folder", shown));
  if (relative.empty() || relative == ".")
    throw Error::inFile(file, field, fmt::format("'{}' names the folder, not a file", shown));
  // A link inside the folder may still lead outside it.
  std::error_code ec_file, ec_dir;
  const fs::path real = fs::weakly_canonical(dir / relative, ec_file);
  const fs::path real_dir = fs::weakly_canonical(dir, ec_dir);
  const auto [d, f] = std::mismatch(real_dir.begin(), real_dir.end(), real.begin(), real.end());
  if (ec_file || ec_dir || d != real_dir.end())
    throw Error::inFile(file, field,
                        fmt::format("'{}' leads outside the folder (through a link)", shown));
  return relative;
}

}  // namespace sarpd
