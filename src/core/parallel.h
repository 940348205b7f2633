#pragma once
/// @file
/// Running independent tasks on a fixed number of threads. Tasks are taken from
/// a shared counter (whichever thread is free takes the next), and each task
/// writes its result to its own slot, so the order of completion never matters.

#include <cstddef>
#include <functional>

namespace formica {

/// Number of hardware threads (at least 1).
int HardwareThreads();

/// Calls `task(i, worker)` for every i in [0, n) on `threads` threads
/// (0 = all hardware threads); `worker` in [0, threads) names the calling thread,
/// for per-worker scratch state. Rethrows the first exception a task threw after
/// all threads have stopped.
void ParallelFor(std::size_t n, int threads, const std::function<void(std::size_t, int)>& task);

}  // namespace formica
