#pragma once
/// @file
/// `--out` of every command, checked before any work (docs/errors.md).

#include <cstddef>
#include <ostream>
#include <string>

namespace formica::app {

/// Where formica writes its results on stdout (what --format json prints, the summaries):
/// the real stdout. After KeepStdoutForFormica, std::cout, C's stdout and file descriptor
/// 1 (whatever a plug-in or a library writes there) go to stderr instead.
std::ostream& Out();

/// Makes stdout formica's alone (called once plug-ins may run, after the command line is
/// parsed): Out() keeps the real stdout; std::cout and descriptor 1 go to stderr.
void KeepStdoutForFormica();

/// What a command's --out names.
enum class OutKind {
  kFolder,  ///< a folder of results (evaluate, evolve, experiment, compare); made if absent
  kFile,    ///< one file in an existing folder (calibrate's world, render's video or still)
};

/// Checks `out` before any work and prepares for writing it: a folder must be a
/// folder (or not exist yet) whose nearest existing ancestor is a folder that a
/// probe file can be created in and removed from, and must hold no other
/// command's run (its manifest.json's subcommand, or the files that mark a run:
/// evaluations.csv, checkpoint or generations.csv, experiment.id, summary.csv);
/// a file must not be a folder or a special file, and its folder must exist and
/// take a probe file. Throws ConfigError("--out", ...) (exit code 2) naming the
/// path and the reason; nothing is created. Then installs the signal cleanup
/// (core/io.h) and removes stale temporary files of formica's naming in the
/// folder (of `out`'s name only, for a file). A folder is then made if absent and locked
/// (flock) for the process's life: a second formica run naming it while this one runs is
/// refused (exit 2); a folder made here and still empty at exit is removed.
void PrepareOut(const std::string& out, OutKind kind, const std::string& subcommand);

/// How many folders PrepareOut holds locked now.
std::size_t LockedOutFolders();

/// Unlocks the folders PrepareOut locked after the first `keep` (and removes those it made
/// that are still empty), as the process's exit would: for a process that runs several
/// commands in turn (the Python module), after each, keeping those of a command still
/// running around it.
void ReleaseOutFolders(std::size_t keep = 0);

}  // namespace formica::app
