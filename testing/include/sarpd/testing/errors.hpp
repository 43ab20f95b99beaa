#pragma once

// The message of the sarpd::Error a callable throws, for tests that check what an error names.

#include <string>

#include <sarpd/common/error.hpp>

namespace sarpd::testing {

/// What `f()` throws as sarpd::Error, or "" when it throws nothing.
template <typename F>
std::string errorOf(const F& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace sarpd::testing
