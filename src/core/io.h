#pragma once
/// @file
/// Output files: written to a temporary name, flushed, then renamed, so a run
/// killed at any moment never leaves half a file; and on SIGINT or SIGTERM the
/// temporary files being written are removed before the process ends.

#include <string>

namespace formica {

/// Writes `contents` to `path` atomically (temporary file `path.tmp.PID` in the
/// same folder, fsync, rename). On any failure the temporary file is removed and
/// its descriptor closed; throws std::runtime_error naming the path.
void WriteFileAtomic(const std::string& path, const std::string& contents);

/// Reads a whole file; throws std::runtime_error naming the path on failure.
std::string ReadFile(const std::string& path);

/// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove every temporary
/// file registered below (WriteFileAtomic's and the video writer's), then end the
/// process by the same signal (exit status 128 + its number: 130 for SIGINT).
/// Idempotent; async-signal-safe (the handler only unlinks and re-raises).
void InstallSignalCleanup();

/// Registers a temporary file that the signal handler removes (a fixed table of
/// 64 paths; a path longer than 4095 bytes or a full table is not registered).
/// Returns a slot for UnregisterTempFile, or -1.
int RegisterTempFile(const std::string& path);

/// Forgets slot `slot` (from RegisterTempFile; -1 is ignored).
void UnregisterTempFile(int slot);

/// Sets the process's C and C++ locales to "C" (numbers as formica writes and reads them:
/// no digit grouping, '.' for the decimal point), undoing whatever a plug-in set. It calls
/// setlocale, which is not safe beside threads that format text: call it where none do, or
/// only to undo a change a plug-in made.
void PinCLocale();

/// Removes, in folder `dir` (not below it), the temporary files of a formica
/// process that no longer runs: `NAME.tmp.PID` (WriteFileAtomic) and
/// `NAME.tmp-PID.mp4` (the video writer), only those whose NAME starts with
/// `prefix` when one is given. Returns how many it removed.
int RemoveStaleTempFiles(const std::string& dir, const std::string& prefix = "");

}  // namespace formica
