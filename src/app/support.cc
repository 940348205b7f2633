// Small helpers of the commands (declared in app/commands.h).
#include <string>

#include "app/commands.h"
#include "core/data_dir.h"
#include "core/registry.h"

namespace formica::app {

std::string PluginIdentity(const Registry& registry) {
  std::string s;
  for (const LoadedPlugin& p : registry.plugins()) s += (s.empty() ? "" : ";") + p.name + " " + p.hash;
  return s;
}

std::string ScriptPath(const std::string& name) {
  const std::string data = DataDir();
  return data.empty() ? name : data + "/scripts/" + name;
}

}  // namespace formica::app
