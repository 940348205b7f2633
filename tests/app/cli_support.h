#pragma once
// Helpers of the command-line tests: files as strings, a scratch folder per test.

#include <sys/wait.h>

#include <cstdlib>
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

/// What a command printed and its exit code.
struct Outcome {
  int code = -1;
  std::string out, err;
};

/// Runs the formica binary with `args`, capturing stdout and stderr into `dir`.
inline Outcome RunFormica(const std::string& args, const std::filesystem::path& dir) {
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string(FORMICA_BIN) + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  Outcome o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = Slurp(out);
  o.err = Slurp(err);
  return o;
}

}  // namespace formica::testing
