// --seed, as every command that takes one spells and checks it (commands.hpp).

#include <algorithm>

#include <fmt/format.h>

#include "commands.hpp"

namespace sarpd::apps {

CLI::Option* addSeedOption(CLI::App& command, std::uint64_t& seed, const std::string& help) {
  const CLI::Validator whole_number(
      [](const std::string& text) -> std::string {
        const bool digits =
            !text.empty() && text.size() <= 20 &&
            std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
        return digits ? "" : fmt::format("must be a whole number >= 0, got '{}'", text);
      },
      "");
  return command.add_option("--seed", seed, help)->check(whole_number)->capture_default_str();
}

}  // namespace sarpd::apps
