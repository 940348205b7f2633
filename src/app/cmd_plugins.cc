#include <iostream>

#include "app/commands.h"
#include "core/plugin_loader.h"
#include "core/world_spec.h"

namespace formica::app {

namespace {
void PrintKey(const KeyDoc& k) {
  std::cout << "    " << k.name << " (" << k.type << (k.unit.empty() ? "" : ", " + k.unit)
            << "; default " << k.fallback << "): " << k.description << "\n";
}

// "  id (from ORIGIN): description"
template <typename T>
void PrintEntry(const Registry& registry, const T* p) {
  std::cout << "  " << p->id() << " (" << registry.Origin(p) << "): " << p->description() << "\n";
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
                        Registry& registry) {
  for (const std::string& p : plugin_paths) LoadPlugin(p, registry);
  for (const std::string& f : files) {
    for (const PluginReference& r : PluginReferencesOfFile(f)) {
      try {
        LoadPlugin(r.path, registry);
      } catch (const ConfigError& e) {
        throw ConfigError(r.location, "plugins", "plug-in " + r.path + ": " + e.message());
      }
    }
  }
}

int RunPlugins(const Registry& registry) {
  std::cout << "engines:\n";
  for (const auto& e : registry.engines()) {
    PrintEntry(registry, e.get());
    for (const KeyDoc& k : e->keys()) PrintKey(k);
  }
  std::cout << "\ncontrollers (evolvable parameters: name [symbol], unit, initial distribution):\n";
  for (const auto& c : registry.controllers()) {
    PrintEntry(registry, c.get());
    for (const ParameterSpec& p : c->parameters()) {
      std::cout << "    " << p.name << " [" << p.symbol << "], " << p.unit << ", "
                << p.initial.ToString() << ": " << p.description << "\n";
    }
    const std::vector<SettingSpec> settings = c->settings();
    if (!settings.empty()) std::cout << "    fixed settings (under robots.settings:):\n";
    for (const SettingSpec& s : settings) std::cout << "      " << DescribeSetting(s) << "\n";
  }
  std::cout << "\nlayouts (keys under layout:):\n";
  for (const auto& l : registry.layouts()) {
    PrintEntry(registry, l.get());
    for (const KeyDoc& k : l->keys()) PrintKey(k);
  }
  std::cout << "\nplug-in libraries loaded (--plugin, plugins:):\n";
  if (registry.plugins().empty()) std::cout << "  none\n";
  for (const LoadedPlugin& p : registry.plugins()) {
    std::cout << "  " << p.name << ": " << p.path << " (fnv1a " << p.hash << ")\n";
  }
  std::cout << "\nworld file keys:\n";
  for (const KeyDoc& k : WorldKeys()) PrintKey(k);
  return 0;
}

}  // namespace formica::app
