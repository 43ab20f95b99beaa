#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace sarpd {

/// The one exception type of sarpd: bad configuration, bad input files, invalid options.
/// The message is meant for a user and names what is wrong and where (file, field, value,
/// what was expected). The command line turns it into one line on stderr and exit code 2.
/// Per-frame problems (a NaN joint, a lost track) are never thrown: they are status values.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}

  /// "<file>: <field>: <problem>"; field may be empty when the whole file is at fault.
  static Error inFile(std::string_view file, std::string_view field, std::string_view problem);

  /// "<OptionsType>.<field>: <problem>", for validate() of an options struct.
  static Error inOptions(std::string_view options_type, std::string_view field,
                         std::string_view problem);
};

}  // namespace sarpd
