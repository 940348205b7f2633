#include <iostream>

#include "app/commands.h"
#include "core/world_spec.h"

namespace formica::app {

namespace {
void PrintKey(const KeyDoc& k) {
  std::cout << "    " << k.name << " (" << k.type << (k.unit.empty() ? "" : ", " + k.unit)
            << "; default " << k.fallback << "): " << k.description << "\n";
}
}  // namespace

int RunPlugins(const Registry& registry) {
  std::cout << "engines:\n";
  for (const auto& e : registry.engines()) {
    std::cout << "  " << e->id() << ": " << e->description() << "\n";
    for (const KeyDoc& k : e->keys()) PrintKey(k);
  }
  std::cout << "\ncontrollers (evolvable parameters: name [symbol], unit, initial distribution):\n";
  for (const auto& c : registry.controllers()) {
    std::cout << "  " << c->id() << ": " << c->description() << "\n";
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
    std::cout << "  " << l->id() << ": " << l->description() << "\n";
    for (const KeyDoc& k : l->keys()) PrintKey(k);
  }
  std::cout << "\nworld file keys:\n";
  for (const KeyDoc& k : WorldKeys()) PrintKey(k);
  return 0;
}

}  // namespace formica::app
