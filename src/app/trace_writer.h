#pragma once
/// @file
/// Writes one evaluation's trace (core/trace.h) as a folder a researcher opens in one
/// line (docs/traces.md): `trace.json` (the world, the run, the tags, the columns and
/// their units), `robots.csv.gz` (one row per robot per sample), `events.csv.gz` and
/// `tags.csv`. Each file is written atomically and trace.json last (an older one is
/// removed first): where trace.json is, every file it lists is complete and its own.

#include <string>

#include <nlohmann/json.hpp>

#include "core/trace.h"

namespace formica::app {

/// The trace format's version, written in trace.json.
inline constexpr int kTraceFormatVersion = 1;

/// Writes `trace` into the folder `dir` (made if absent); `run` (the world and parameter
/// files, seeds, replicate, result) is merged into trace.json.
void WriteTrace(const TraceLog& trace, const std::string& dir, const nlohmann::json& run);

/// gzip (RFC 1952) of `data`.
std::string Gzip(const std::string& data);

}  // namespace formica::app
