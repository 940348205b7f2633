#pragma once
/// @file
/// Output files: written to a temporary name, flushed, then renamed, so a run
/// killed at any moment never leaves half a file.

#include <string>

namespace formica {

/// Writes `contents` to `path` atomically (temporary file in the same folder,
/// fsync, rename). Throws std::runtime_error naming the path on failure.
void WriteFileAtomic(const std::string& path, const std::string& contents);

/// Reads a whole file; throws std::runtime_error naming the path on failure.
std::string ReadFile(const std::string& path);

}  // namespace formica
