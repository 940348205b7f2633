#include "app/batch_progress.h"

#include <unistd.h>

#include <cstdio>
#include <sstream>

namespace formica::app {

TerminalBatchProgress::TerminalBatchProgress(std::string what, double duration_s)
    : what_(std::move(what)), duration_s_(duration_s), on_(::isatty(STDERR_FILENO) != 0) {}

TerminalBatchProgress::~TerminalBatchProgress() { Done(); }

void TerminalBatchProgress::Done() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (drawn_) std::fputs("\n", stderr);
  drawn_ = false;
}

void TerminalBatchProgress::Started(std::size_t tasks) {
  std::lock_guard<std::mutex> lock(mutex_);
  at_s_.assign(tasks, 0.0);
  done_ = 0;
}

void TerminalBatchProgress::Advanced(std::size_t task, double simulated_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (task < at_s_.size() && at_s_[task] >= 0) at_s_[task] = simulated_s;
  Draw(false);
}

void TerminalBatchProgress::Finished(std::size_t task) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (task < at_s_.size() && at_s_[task] >= 0) {
    at_s_[task] = -1;
    ++done_;
  }
  Draw(done_ == at_s_.size());
}

void TerminalBatchProgress::Draw(bool force) {
  if (!on_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && drawn_ && now - last_draw_ < std::chrono::milliseconds(500)) return;
  last_draw_ = now;
  drawn_ = true;
  // The evaluations done, then each running one's share of its simulated length.
  std::ostringstream line;
  line << "\r" << what_ << ": " << done_ << " of " << at_s_.size() << " evaluations done";
  int shown = 0;
  for (double s : at_s_) {
    if (s <= 0 || shown >= 8) continue;
    line << (shown++ == 0 ? "; running: " : ", ") << static_cast<int>(100 * s / duration_s_) << "%";
  }
  line << "\x1b[K";  // clear the rest of the line
  std::fputs(line.str().c_str(), stderr);
  std::fflush(stderr);
}

}  // namespace formica::app
