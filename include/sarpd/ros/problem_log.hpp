#pragma once

// Per-message problems (a malformed image, a JointState of the wrong length, a NaN) are logged once
// per kind and topic, then only counted (docs/architecture.md: never a crash, never silent, never a
// flood at 30 Hz). The node asks first(); a true answer means "log it now". ROS-free.

#include <cstdint>
#include <map>
#include <string>

namespace sarpd::ros1 {

class ProblemLog {
 public:
  /// Counts one occurrence of `key` (e.g. "/PSM1/measured_js: wrong length"); true the first time.
  bool first(const std::string& key) { return ++counts_[key] == 1; }
  [[nodiscard]] std::uint64_t count(const std::string& key) const {
    const auto it = counts_.find(key);
    return it == counts_.end() ? 0 : it->second;
  }
  [[nodiscard]] std::uint64_t total() const {
    std::uint64_t n = 0;
    for (const auto& [key, c] : counts_)
      n += c;
    return n;
  }
  [[nodiscard]] const std::map<std::string, std::uint64_t>& counts() const { return counts_; }

 private:
  std::map<std::string, std::uint64_t> counts_;
};

}  // namespace sarpd::ros1
