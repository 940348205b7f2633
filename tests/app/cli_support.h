#pragma once
// Helpers of the command-line tests: files as strings, a scratch folder per test.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace formica::testing {

/// A file's contents ("" if absent).
inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A fresh folder build/test-out/<group>/<test name> for the current test.
inline std::filesystem::path Scratch(const std::string& group) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path dir = std::filesystem::path(FORMICA_BINARY_DIR) / "test-out" / group / info->name();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace formica::testing
