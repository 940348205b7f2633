#include <algorithm>
#include <iostream>

#include "app/output.h"
#include "app/commands.h"
#include "core/plugin_loader.h"
#include "core/world_spec.h"

namespace formica::app {

namespace {
void PrintKey(const KeyDoc& k) {
  Out() << "    " << k.name << " (" << k.type << (k.unit.empty() ? "" : ", " + k.unit)
            << "; default " << k.fallback << "): " << k.description << "\n";
}

// "  id (from ORIGIN): description"
template <typename T>
void PrintEntry(const Registry& registry, const T* p) {
  Out() << "  " << p->id() << " (" << registry.Origin(p) << "): " << p->description() << "\n";
}
}  // namespace

void AddPluginOption(CLI::App& app, std::vector<std::string>& paths) {
  app.add_option("--plugin", paths,
                 "a plug-in library to load (repeatable; a world file's plugins: key loads more)")
      ->type_name("PATH")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

void LoadCommandPlugins(const std::vector<std::string>& plugin_paths, const std::vector<std::string>& files,
                        Registry& registry, PluginProblems* problems) {
  for (const std::string& p : plugin_paths) LoadPlugin(p, registry);
  for (const std::string& f : files) {
    try {
      for (const PluginReference& r : PluginReferencesOfFile(f)) {
        try {
          LoadPlugin(r.path, registry);
        } catch (const ConfigError& e) {
          const ConfigError located(r.location, "plugins", "plug-in " + r.path + ": " + e.message());
          if (!problems) throw located;
          (*problems)[f].problems.push_back(located);
        }
      }
    } catch (const ConfigError& e) {  // a plugins: key that is not a list of paths
      if (!problems) throw;
      (*problems)[f].problems.push_back(e);
    }
  }
}

PluginProblems CheckCommandPlugins(const std::vector<std::string>& files) {
  PluginProblems out;
  for (const std::string& f : files) {
    try {
      for (const PluginReference& r : PluginReferencesOfFile(f)) {
        try {
          CheckPluginFile(r.path);
          out[f].unloaded.push_back(r.path);
        } catch (const ConfigError& e) {
          out[f].problems.push_back(ConfigError(r.location, "plugins", "plug-in " + r.path + ": " + e.message()));
        }
      }
    } catch (const ConfigError& e) {
      out[f].problems.push_back(e);
    }
  }
  return out;
}

void AddPluginsOptions(CLI::App& app, PluginsFilter& filter) {
  app.add_option("--kind", filter.kinds, "list only these sections (repeatable)")
      ->check(CLI::IsMember({"engines", "controllers", "layouts", "libraries", "keys"}))
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--match", filter.match,
                 "list only the entries, parameters and keys whose names contain TEXT (an entry whose id does, whole)");
}

int RunPlugins(const Registry& registry, const PluginsFilter& filter) {
  const auto shown = [&](const char* kind) {
    return filter.kinds.empty() || std::find(filter.kinds.begin(), filter.kinds.end(), kind) != filter.kinds.end();
  };
  const auto has = [&](const std::string& name) { return filter.match.empty() || name.find(filter.match) != std::string::npos; };
  // An entry and the names under it: all of it where its id matches, else the names that do.
  const auto any = [&](const std::string& id, const std::vector<std::string>& names) {
    return has(id) || std::any_of(names.begin(), names.end(), has);
  };
  const auto key_names = [](const std::vector<KeyDoc>& keys) {
    std::vector<std::string> out;
    for (const KeyDoc& k : keys) out.push_back(k.name);
    return out;
  };
  bool first = true;
  const auto heading = [&](const char* text) {
    Out() << (first ? "" : "\n") << text << "\n";
    first = false;
  };
  // Engines and layouts: an entry and its keys.
  const auto keyed = [&](const char* kind, const char* title, const auto& entries) {
    if (!shown(kind)) return;
    heading(title);
    for (const auto& e : entries) {
      const std::vector<KeyDoc> keys = e->keys();
      if (!any(e->id(), key_names(keys))) continue;
      PrintEntry(registry, e.get());
      for (const KeyDoc& k : keys) {
        if (has(e->id()) || has(k.name)) PrintKey(k);
      }
    }
  };
  keyed("engines", "engines:", registry.engines());
  if (shown("controllers")) {
    heading("controllers (evolvable parameters: name [symbol], unit, initial distribution):");
    for (const auto& c : registry.controllers()) {
      const std::vector<SettingSpec> settings = c->settings();
      std::vector<std::string> names;
      for (const ParameterSpec& p : c->parameters()) names.push_back(p.name);
      for (const SettingSpec& s : settings) names.push_back(s.name);
      if (!any(c->id(), names)) continue;
      const bool whole = has(c->id());
      PrintEntry(registry, c.get());
      for (const ParameterSpec& p : c->parameters()) {
        if (!whole && !has(p.name)) continue;
        Out() << "    " << p.name << " [" << p.symbol << "], " << p.unit << ", " << p.initial.ToString() << ": "
                  << p.description << "\n";
      }
      bool said = false;
      for (const SettingSpec& s : settings) {
        if (!whole && !has(s.name)) continue;
        if (!said) Out() << "    fixed settings (under robots.settings:):\n";
        said = true;
        Out() << "      " << DescribeSetting(s) << "\n";
      }
    }
  }
  keyed("layouts", "layouts (keys under layout:):", registry.layouts());
  if (shown("libraries")) {
    heading("plug-in libraries loaded (--plugin, plugins:):");
    bool none = true;
    for (const LoadedPlugin& p : registry.plugins()) {
      if (!has(p.name) && !has(p.path)) continue;
      none = false;
      Out() << "  " << p.name << ": " << p.path << " (fnv1a " << p.hash << ")\n";
    }
    if (none) Out() << "  none\n";
  }
  if (shown("keys")) {
    heading("world file keys:");
    for (const KeyDoc& k : WorldKeys(&registry)) {
      if (has(k.name)) PrintKey(k);
    }
  }
  return 0;
}

}  // namespace formica::app
