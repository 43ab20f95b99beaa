#pragma once
// Values drawn from a fuzz input, front to back; past its end every value is zero (or empty).
// For the targets that build messages or call sequences instead of parsing text. Our own (not
// LLVM's FuzzedDataProvider) so that the corpus replay also builds with GCC.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>

namespace sarpd::fuzz {

class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  [[nodiscard]] bool empty() const { return at_ >= size_; }

  template <typename T>
  [[nodiscard]] T take() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value{};
    const std::size_t n = std::min(sizeof(T), size_ - std::min(at_, size_));
    std::memcpy(&value, data_ + at_, n);  // the rest stays zero
    at_ += sizeof(T);
    return value;
  }

  /// A number in [0, bound) (0 for bound 0).
  [[nodiscard]] std::uint32_t below(std::uint32_t bound) {
    return bound == 0 ? 0 : take<std::uint32_t>() % bound;
  }

  /// Up to max_size bytes as a string (its length drawn first).
  [[nodiscard]] std::string string(std::size_t max_size) {
    const std::size_t n = std::min<std::size_t>(below(static_cast<std::uint32_t>(max_size + 1)),
                                                size_ - std::min(at_, size_));
    std::string s(reinterpret_cast<const char*>(data_ + std::min(at_, size_)), n);
    at_ += n;
    return s;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

}  // namespace sarpd::fuzz
