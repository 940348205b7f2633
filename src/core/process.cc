// Running a program without a shell (see process.h).
#include "core/process.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/error.h"

extern char** environ;

namespace formica {

std::string ProgramResult::Describe() const {
  if (!started) return "could not be started: " + error;
  if (code >= 128) return "killed by signal " + std::to_string(code - 128);
  return "exit code " + std::to_string(code);
}

ProgramResult RunProgram(const std::vector<std::string>& argv) {
  FORMICA_THROW_UNLESS(!argv.empty(), argv.size());
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  ProgramResult r;
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ);
  if (spawned != 0) {
    r.error = argv[0] + ": " + std::strerror(spawned);
    return r;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      r.error = std::string("waiting for ") + argv[0] + ": " + std::strerror(errno);
      return r;
    }
  }
  r.started = true;
  if (WIFEXITED(status)) {
    r.code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    r.code = 128 + WTERMSIG(status);
  }
  return r;
}

std::string PythonInterpreter() {
  std::error_code ec;
  return std::filesystem::exists("/usr/bin/python3", ec) ? "/usr/bin/python3" : "python3";
}

}  // namespace formica
