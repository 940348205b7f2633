#pragma once
/// @file
/// Running another program without a shell: its arguments are passed as they are, so no
/// character in a path (a quote, a semicolon, a space) is ever interpreted.

#include <string>
#include <vector>

namespace formica {

/// What a finished program said: its exit code (or 128 + the signal that ended it), and
/// where it could not be started, why (`started` false).
struct ProgramResult {
  bool started = false;
  int code = -1;
  std::string error;  ///< why it could not be started
  bool ok() const { return started && code == 0; }
  /// "exit code N", "killed by signal N" or "could not be started: ...".
  std::string Describe() const;
};

/// Runs argv[0] (searched on PATH unless it holds a '/') with argv, inheriting the
/// standard streams and environment, and waits for it. Never throws for the program's
/// failure; an empty argv is a precondition failure.
ProgramResult RunProgram(const std::vector<std::string>& argv);

/// The Python interpreter for formica's scripts: Debian's /usr/bin/python3 where it
/// exists (with the python3-* packages setup installs), else python3 on PATH.
std::string PythonInterpreter();

}  // namespace formica
