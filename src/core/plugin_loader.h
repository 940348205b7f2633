#pragma once
/// @file
/// Loading plug-in libraries at run time (`formica --plugin PATH`, a world file's
/// `plugins:`). A plug-in is a shared library built against the installed
/// formica (formica_add_plugin) that exports FORMICA_PLUGIN(...) (core/plugin_api.h).

#include <string>
#include <vector>

#include "core/registry.h"

namespace formica {

/// Loads the plug-in library at `path` into `registry`: dlopen(RTLD_NOW |
/// RTLD_LOCAL) (never closed), its entry point formica_plugin_entry, the API
/// version check, then its registration, all or nothing (its entries carry the
/// library's canonical path as origin). A library already loaded (same
/// canonical path) is not loaded again. Returns the canonical path.
/// Throws ConfigError located at `path` for a missing or unreadable file, a file
/// that is not a shared library (with dlerror's text), no entry point, another API
/// version (both numbers), an id that is already registered (which, and where the
/// first came from), a registration that throws (its message) or invalid
/// parameter declarations (which controller, which parameter, why).
std::string LoadPlugin(const std::string& path, Registry& registry);

/// The checks LoadPlugin makes before it opens a library, without opening it (no code of it
/// runs): the file exists, is a regular file of at most 1 GiB, can be read and starts with the
/// ELF magic. Throws ConfigError located at `path` otherwise.
void CheckPluginFile(const std::string& path);

/// What a world file's `plugins:` must be.
inline constexpr const char* kPluginsListExpected =
    "expected a list of plug-in library paths (relative to the world file)";

/// A plug-in library a world file names under `plugins:`.
struct PluginReference {
  std::string path;      ///< resolved against the world file's folder (lexically normal)
  std::string location;  ///< "file:line" of the entry
};

/// The plug-in libraries a world file (a mapping with an `engine` key) names under
/// `plugins:`; no other file's `plugins:` is read. An experiment file's `world:` is
/// followed (relative to the experiment file). Reads only those
/// two keys: a file that cannot be read or parsed yields none (reading it later
/// says why); a `plugins:` that is not a list of strings is a ConfigError (file:line).
std::vector<PluginReference> PluginReferencesOfFile(const std::string& file);

/// `entry` (a `plugins:` element) resolved against the folder of `world_file`.
std::string ResolvePluginEntry(const std::string& entry, const std::string& world_file);

/// The canonical form of a plug-in path (as LoadPlugin records it); the
/// lexically normal absolute path when the file does not exist.
std::string CanonicalPluginPath(const std::string& path);

/// Makes a crash (SIGSEGV, SIGBUS, SIGFPE, SIGILL) write a line to stderr before the
/// default action (core dump, the signal's exit status) that blames the plug-in whose own
/// machine code holds the faulting instruction ("formica: crashed (signal N) in the code
/// of the plug-in PATH"), or says that it is outside every plug-in's code, naming those
/// loaded; a signal sent by kill or raise (no faulting instruction) names them only. Does
/// nothing when `registry` has no plug-in loaded; call again after loading more.
/// Process-wide: for programs, not for libraries.
void InstallPluginCrashReport(const Registry& registry);

}  // namespace formica
