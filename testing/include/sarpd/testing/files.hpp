#pragma once

// Helpers for the tests of file readers (test-only): temporary files, text edits that
// must apply, and the check that a reader's error names the file and the field on one line.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>

namespace sarpd::testing {

/// A fresh directory for the running test.
inline std::filesystem::path testDirectory() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "sarpd_tests" /
                                    (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

inline std::filesystem::path writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

/// `text` with the first `from` replaced by `to`; fails the test when `from` is not there.
inline std::string replaced(std::string text, std::string_view from, std::string_view to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) {
    ADD_FAILURE() << "edit target not found: " << from;
    return text;
  }
  return text.replace(at, from.size(), to);
}

/// Runs `read`, which must throw sarpd::Error "<file>: <field>: ..." (or "<file>: ..." when
/// field is empty) on one line, containing `problem`.
template <class Read>
void expectFileError(const Read& read, const std::filesystem::path& file, const std::string& field,
                     const std::string& problem) {
  try {
    read();
    ADD_FAILURE() << "no error for " << file << " (field " << field << ")";
  } catch (const Error& e) {
    const std::string message = e.what();
    const std::string prefix = file.string() + ": " + (field.empty() ? "" : field + ": ");
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << "expected prefix '" << prefix << "': " << message;
    EXPECT_NE(message.find(problem), std::string::npos)
        << "expected '" << problem << "': " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
  }
}

}  // namespace sarpd::testing
