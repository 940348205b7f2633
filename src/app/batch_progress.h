#pragma once
/// @file
/// A batch's progress on a terminal: one line on stderr, rewritten in place at most
/// twice a second, with the evaluations done and how far the running ones have got
/// in simulated time. Nothing when stderr is not a terminal.

#include <chrono>
#include <mutex>
#include <string>
#include <vector>

#include "ga/evaluator.h"

namespace formica::app {

class TerminalBatchProgress final : public ga::BatchProgress {
 public:
  /// `what` starts the line ("evaluate"); `duration_s` is one evaluation's simulated length.
  TerminalBatchProgress(std::string what, double duration_s);
  ~TerminalBatchProgress() override;
  /// True where stderr is a terminal (otherwise nothing is shown).
  bool on() const { return on_; }

  void Started(std::size_t tasks) override;
  void Advanced(std::size_t task, double simulated_s) override;
  void Finished(std::size_t task) override;
  /// Ends the line (call once the batch is done, before printing anything else).
  void Done();

 private:
  void Draw(bool force);  // with mutex_ held

  std::string what_;
  double duration_s_;
  bool on_;
  std::mutex mutex_;
  std::vector<double> at_s_;  // per task: simulated seconds covered (-1: done)
  std::size_t done_ = 0;
  std::chrono::steady_clock::time_point last_draw_{};
  bool drawn_ = false;
};

}  // namespace formica::app
