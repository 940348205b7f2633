#pragma once
/// @file
/// The entry point of a plug-in library: what `formica --plugin PATH` (or a world
/// file's `plugins:`) finds in it. Loading: core/plugin_loader.h.
#include "core/registry.h"
namespace formica {
/// Bumped whenever a header a plug-in includes changes incompatibly.
inline constexpr int kPluginApiVersion = 4;  // 2: Trip::give_up, TeamController::TravelGaveUp and PrivateSearch; 3: TraceState, TraceMarks; 4: EvaluationResult::metrics is a ResultMetrics
/// What a plug-in library exports: the API version it was built against and its registration.
struct PluginEntry {
  int api_version;                       // kPluginApiVersion at the plug-in's build
  const char* name;                      // human name for messages, e.g. "ddsa"
  void (*register_plugin)(Registry&);    // registers its controllers / layouts / engines
};
}  // namespace formica
/// Put once in one .cc of a plug-in:  FORMICA_PLUGIN("ddsa", RegisterDdsa)
#define FORMICA_PLUGIN(NAME, REGISTER_FN) \
  extern "C" __attribute__((visibility("default"))) const ::formica::PluginEntry* formica_plugin_entry() { \
    static const ::formica::PluginEntry entry{::formica::kPluginApiVersion, NAME, &REGISTER_FN}; \
    return &entry; }
