#pragma once
// Helpers of the command-line tests: files as strings, a scratch folder per test.

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace formica::testing {

/// A file's contents ("" if absent).
inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The lines of `text`, without their newlines.
inline std::vector<std::string> LinesOf(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

/// `text` (a line or a whole world file of worlds/) with its first relative robot model
/// path ("../models/...") made absolute, so a copy of the world may live in a scratch folder.
inline std::string WithAbsoluteModel(std::string text) {
  const auto at = text.find("../models/");
  if (at != std::string::npos) text.replace(at, 3, std::string(FORMICA_SOURCE_DIR) + "/");
  return text;
}

/// Writes `text` to dir/name (making its folders) and returns the path.
inline std::filesystem::path Write(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  const std::filesystem::path p = dir / name;
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p;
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

/// A world file of worlds/ as lines, its robot model made absolute, for tests that put
/// keys right under one of its sections (lines starting with `skip` are left out).
struct WorldLines {
  std::vector<std::string> lines;
  std::size_t section = 0;  ///< index of the section's header line

  /// The file with `keys` inserted after the section's header line.
  std::string With(const std::string& keys) const {
    std::string text;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      text += lines[k] + "\n";
      if (k == section) text += keys;
    }
    return text;
  }
  /// The file's line number (1-based) of the k-th inserted line (k = 1: the first).
  int LineOf(int k) const { return static_cast<int>(section) + 1 + k; }
};

inline WorldLines ReadWorldLines(const std::string& world, const std::string& header, const std::string& skip = "") {
  WorldLines w;
  std::istringstream in(Slurp(std::string(FORMICA_SOURCE_DIR) + "/worlds/" + world));
  for (std::string l; std::getline(in, l);) {
    if (!skip.empty() && l.rfind(skip, 0) == 0) continue;
    w.lines.push_back(WithAbsoluteModel(l));
  }
  while (w.section < w.lines.size() && w.lines[w.section] != header) ++w.section;
  EXPECT_LT(w.section, w.lines.size()) << "no '" << header << "' in worlds/" << world;
  return w;
}

/// Expects `formica validate file` (run in `dir`) to exit 2 naming file:line and each of `words`.
inline void ExpectValidateRefuses(const std::filesystem::path& dir, const std::string& file, int line,
                                  std::initializer_list<std::string> words) {
  const Outcome o = RunFormica("validate " + file, dir);
  EXPECT_EQ(o.code, 2) << o.out << o.err;
  const std::string at = file + ":" + std::to_string(line) + ":";
  EXPECT_NE(o.err.find(at), std::string::npos) << "expected " << at << " in: " << o.err;
  for (const std::string& w : words) EXPECT_NE(o.err.find(w), std::string::npos) << o.err;
}

/// Starts `command` (argv[0] a path; no shell) with stdout and stderr into
/// `log_dir`/stdout.txt and stderr.txt (discarded if `log_dir` is empty); returns its pid.
inline pid_t Spawn(const std::vector<std::string>& command, const std::filesystem::path& log_dir = {}) {
  const std::string out = log_dir.empty() ? "/dev/null" : (log_dir / "stdout.txt").string();
  const std::string err = log_dir.empty() ? "/dev/null" : (log_dir / "stderr.txt").string();
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), 1);
    dup2(open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), 2);
    std::vector<char*> argv;
    for (const std::string& a : command) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

/// Waits for `pid`; its exit code, or 128 + the signal that ended it.
inline int ExitCode(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Lines in a file (0 if absent).
inline int Lines(const std::filesystem::path& p) {
  const std::string s = Slurp(p);
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

}  // namespace formica::testing
