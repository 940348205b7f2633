#include "core/io.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <clocale>
#include <locale>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace formica {

namespace {

// The temporary files the signal handler removes: a fixed table, so the handler
// touches no heap. A slot is 0 free, 1 being filled, 2 ready.
constexpr std::size_t kTempSlots = 64;
constexpr std::size_t kTempPathMax = 4096;
std::array<std::atomic<int>, kTempSlots> g_temp_state{};
std::array<std::array<char, kTempPathMax>, kTempSlots> g_temp_path{};

extern "C" void OnTerminatingSignal(int sig) {
  for (std::size_t i = 0; i < kTempSlots; ++i) {
    if (g_temp_state[i].load() == 2) ::unlink(g_temp_path[i].data());
  }
  // End by the same signal, so the parent sees how the process ended.
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

// A descriptor closed on every path.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  /// Closes now; returns close's result (errno set on failure).
  int Close() {
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc;
  }

 private:
  int fd_;
};

// A temporary file: registered for the signal handler, removed unless kept.
class TempFile {
 public:
  explicit TempFile(std::string path) : path_(std::move(path)), slot_(RegisterTempFile(path_)) {}
  ~TempFile() {
    if (!kept_) ::unlink(path_.c_str());
    UnregisterTempFile(slot_);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }
  void Keep() { kept_ = true; }

 private:
  std::string path_;
  int slot_;
  bool kept_ = false;
};

}  // namespace

int RegisterTempFile(const std::string& path) {
  if (path.size() + 1 > kTempPathMax) return -1;
  for (std::size_t i = 0; i < kTempSlots; ++i) {
    int expected = 0;
    if (g_temp_state[i].compare_exchange_strong(expected, 1)) {
      std::memcpy(g_temp_path[i].data(), path.c_str(), path.size() + 1);
      g_temp_state[i].store(2);
      return static_cast<int>(i);
    }
  }
  return -1;
}

void UnregisterTempFile(int slot) {
  if (slot >= 0 && static_cast<std::size_t>(slot) < kTempSlots) g_temp_state[static_cast<std::size_t>(slot)].store(0);
}

void InstallSignalCleanup() {
  static std::atomic<bool> installed{false};
  if (installed.exchange(true)) return;
  struct sigaction sa {};
  sa.sa_handler = OnTerminatingSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    // A signal the caller ignores (nohup, a background job's SIGINT) stays ignored.
    struct sigaction old {};
    ::sigaction(sig, nullptr, &old);
    if (old.sa_handler != SIG_IGN) ::sigaction(sig, &sa, nullptr);
  }
}

int RemoveStaleTempFiles(const std::string& dir, const std::string& prefix) {
  namespace fs = std::filesystem;
  static const std::regex kTemp(R"(.+\.tmp(\.|-)([0-9]+)(\.mp4)?)");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  int removed = 0;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::smatch m;
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0 || !it->is_regular_file(ec) || !std::regex_match(name, m, kTemp)) continue;
    // Only "NAME.tmp.PID" and "NAME.tmp-PID.mp4"; a process still running keeps its own.
    if ((m[1] == "." && m[3].matched) || (m[1] == "-" && !m[3].matched)) continue;
    const long pid = std::strtol(m[2].str().c_str(), nullptr, 10);
    if (pid != ::getpid() && pid > 0 && ::kill(static_cast<pid_t>(pid), 0) == 0) continue;
    if (fs::remove(it->path(), ec)) ++removed;
  }
  return removed;
}

void WriteFileAtomic(const std::string& path, const std::string& contents) {
  TempFile tmp(path + ".tmp." + std::to_string(::getpid()));
  Fd fd(::open(tmp.path().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
  if (fd.get() < 0) throw std::runtime_error(tmp.path() + ": cannot create: " + std::strerror(errno));
  std::size_t done = 0;
  while (done < contents.size()) {
    const ssize_t w = ::write(fd.get(), contents.data() + done, contents.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(tmp.path() + ": write failed: " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(fd.get()) != 0) throw std::runtime_error(tmp.path() + ": cannot flush: " + std::strerror(errno));
  if (fd.Close() != 0) throw std::runtime_error(tmp.path() + ": cannot close: " + std::strerror(errno));
  if (std::rename(tmp.path().c_str(), path.c_str()) != 0) {
    throw std::runtime_error(path + ": cannot rename into place: " + std::strerror(errno));
  }
  tmp.Keep();
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void PinCLocale() {
  std::setlocale(LC_ALL, "C");
  if (std::locale() != std::locale::classic()) std::locale::global(std::locale::classic());
}

}  // namespace formica
