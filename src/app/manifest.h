#pragma once
/// @file
/// The manifest written next to every run's results: command, seed, version,
/// and the hashes of the inputs.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/registry.h"

namespace formica {

/// One input file of a run.
struct ManifestInput {
  std::string role;  ///< "world", "params", ...
  std::string path;
};

/// Builds the manifest object; `extra` fields are merged in.
nlohmann::json MakeManifest(const std::vector<std::string>& argv, std::uint64_t seed,
                            const std::vector<ManifestInput>& inputs,
                            const nlohmann::json& extra = nlohmann::json::object());

/// The plug-in libraries that every manifest made from now on records (path,
/// name, hash) under "plugins"; main sets them once they are loaded. None: no key.
void RecordPluginsInManifests(const std::vector<LoadedPlugin>& plugins);

/// The formica version: `git describe --always --dirty --tags` of the commit built
/// (found at every build; "unknown" outside a git checkout).
std::string FormicaVersion();

}  // namespace formica
