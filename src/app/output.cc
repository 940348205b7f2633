#include "app/output.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <ext/stdio_filebuf.h>
#include <iostream>
#include <cstring>
#include <filesystem>
#include <memory>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/io.h"

namespace formica::app {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void Refuse(const std::string& out, const std::string& why) {
  throw ConfigError("--out", "", "'" + out + "': " + why);
}

// Creates and removes a probe file in folder `dir`; the reason it cannot, or "".
std::string ProbeWritable(const fs::path& dir) {
  const fs::path probe = dir / (".formica-probe-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) return std::strerror(errno);
  ::close(fd);
  if (::unlink(probe.c_str()) != 0) return std::string("cannot remove a probe file: ") + std::strerror(errno);
  return "";
}

// The nearest ancestor of `p` (itself included) that exists.
fs::path NearestExisting(fs::path p) {
  std::error_code ec;
  if (p.empty()) p = ".";
  p = fs::absolute(p, ec).lexically_normal();
  while (!fs::exists(fs::symlink_status(p, ec)) && p.has_relative_path()) p = p.parent_path();
  return p;
}

// The command whose run folder `dir` holds ("" if none).
std::string RunIn(const fs::path& dir) {
  std::error_code ec;
  const fs::path manifest = dir / "manifest.json";
  if (fs::exists(manifest, ec)) {
    try {
      const nlohmann::json m = nlohmann::json::parse(ReadFile(manifest.string()));
      if (m.contains("subcommand") && m["subcommand"].is_string()) return m["subcommand"].get<std::string>();
    } catch (const std::exception&) {
      return "unknown";  // a manifest formica cannot read is no folder to write into
    }
  }
  static const std::vector<std::pair<const char*, const char*>> kMarks = {
      {"checkpoint", "evolve"},       {"generations.csv", "evolve"}, {"experiment.id", "experiment"},
      {"evaluations.csv", "evaluate"}, {"summary.csv", "compare"},    {"paired.csv", "compare"}};
  for (const auto& [file, command] : kMarks) {
    if (fs::exists(dir / file, ec)) return command;
  }
  return "";
}

}  // namespace

namespace {

// The folders this process writes in, each locked (flock on the folder itself) for the
// process's life, so that a second run naming one is refused rather than mixed with this
// one. A folder made here that is still empty at the end (the command refused its input
// after --out was checked) is removed again.
class FolderLock {
 public:
  FolderLock(int fd, fs::path dir, bool made) : fd_(fd), dir_(std::move(dir)), made_(made) {}
  ~FolderLock() {
    std::error_code ec;
    if (made_ && fs::is_empty(dir_, ec)) fs::remove(dir_, ec);
    ::close(fd_);
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  const fs::path& dir() const { return dir_; }

 private:
  int fd_;
  fs::path dir_;
  bool made_;
};

std::vector<std::unique_ptr<FolderLock>>& Locks() {
  static std::vector<std::unique_ptr<FolderLock>> locks;
  return locks;
}

void LockFolder(const fs::path& path, const std::string& out) {
  std::error_code ec;
  const bool made = !fs::exists(path, ec);
  if (made && !fs::create_directories(path, ec) && ec) Refuse(out, "cannot be made: " + ec.message());
  const fs::path dir = fs::canonical(path, ec);
  if (ec) Refuse(out, "cannot be resolved: " + ec.message());
  for (const auto& l : Locks()) {
    if (l->dir() == dir) return;  // already this process's
  }
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) Refuse(out, std::string("cannot be opened: ") + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    if (err == EWOULDBLOCK) {
      Refuse(out, "another formica run is writing in this folder now; wait for it to end, or choose another --out");
    }
    Refuse(out, std::string("cannot be locked: ") + std::strerror(err));
  }
  Locks().push_back(std::make_unique<FolderLock>(fd, dir, made));
}

}  // namespace

std::size_t LockedOutFolders() { return Locks().size(); }

void ReleaseOutFolders(std::size_t keep) {
  while (Locks().size() > keep) Locks().pop_back();
}

void PrepareOut(const std::string& out, OutKind kind, const std::string& subcommand) {
  if (out.empty()) Refuse(out, "an empty path");
  std::error_code ec;
  const fs::path path(out);
  const fs::file_status st = fs::status(path, ec);
  fs::path folder;  // where the files go
  if (kind == OutKind::kFolder) {
    if (fs::exists(st) && !fs::is_directory(st)) Refuse(out, "exists and is not a folder");
    folder = path;
  } else {
    if (fs::is_directory(st)) Refuse(out, "is a folder; a file is wanted");
    if (fs::exists(st) && !fs::is_regular_file(st)) Refuse(out, "exists and is not a regular file");
    folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    if (!fs::is_directory(folder, ec)) {
      Refuse(out, "'" + folder.string() + "' " + (fs::exists(folder, ec) ? "is not a folder" : "does not exist"));
    }
  }
  // The folder, or its nearest existing ancestor, must be a folder we can write in.
  const fs::path base = NearestExisting(folder);
  if (!fs::is_directory(base, ec)) Refuse(out, "'" + base.string() + "' is not a folder");
  if (const std::string why = ProbeWritable(base); !why.empty()) {
    Refuse(out, "cannot write in '" + base.string() + "': " + why);
  }
  if (kind == OutKind::kFolder && fs::is_directory(st)) {
    const std::string other = RunIn(path);
    if (!other.empty() && other != subcommand) {
      Refuse(out, "this folder holds a formica " + other + " run; " + subcommand +
                      " will not write into it: choose another --out");
    }
  }
  InstallSignalCleanup();
  if (kind == OutKind::kFolder) {
    LockFolder(path, out);
    RemoveStaleTempFiles(folder.string());
  } else {
    RemoveStaleTempFiles(folder.string(), path.filename().string());
  }
}

std::ostream& Out() {
  static std::ostream out(std::cout.rdbuf());
  return out;
}

void KeepStdoutForFormica() {
  static bool done = false;
  if (done) return;
  done = true;
  const int real = ::fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 3);
  if (real < 0) return;  // no stdout: nothing to keep
  std::cout.flush();
  std::fflush(stdout);
  if (::dup2(STDERR_FILENO, STDOUT_FILENO) < 0) {
    ::close(real);
    return;
  }
  // The real stdout's buffer lives as long as the process; flushed after every write.
  static auto* buf = new __gnu_cxx::stdio_filebuf<char>(real, std::ios::out);
  Out().rdbuf(buf);
  Out().setf(std::ios::unitbuf);
  std::cout.rdbuf(std::cerr.rdbuf());
}

}  // namespace formica::app
