#include <filesystem>
#include <iostream>

#include "app/output.h"
#include "app/commands.h"
#include "core/world_spec.h"
#include "experiments/experiment.h"
#include "physics/robot_model.h"

namespace formica::app {

namespace {
bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// What kind of file `root` is, from strong evidence only, and why; kind "" when it
// cannot tell.
struct Kind {
  std::string kind;    // "world", "experiment", "parameter" or ""
  std::string reason;  // "it has an `engine` key", ...
  std::string controller;  // for a parameter file: the controller it is for
};

Kind KindOf(const ConfigNode& root, const Registry& registry) {
  if (!root.IsMap()) return {"", "it is not a mapping of keys", ""};
  const std::vector<std::string> keys = root.Keys();
  if (keys.empty()) return {"", "it is empty", ""};
  if (root.Has("engine")) return {"world", "it has an `engine` key", ""};
  for (const char* k : {"conditions", "world"}) {
    if (root.Has(k)) return {"experiment", std::string("it has a `") + k + "` key", ""};
  }
  if (root.Has("controller")) {
    const ConfigNode c = root.Child("controller");
    const std::string id = c.AsString();
    if (!registry.FindController(id)) {
      c.Fail("unknown controller '" + id + "' (known: " + registry.ControllerIds() + ")");
    }
    return {"parameter", "it has a `controller` key", id};
  }
  if (const std::string id = ControllerWithParameters(keys, registry); !id.empty()) {
    return {"parameter", "its keys are all parameters of " + id, id};
  }
  std::string list;
  for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
  return {"", "it has no key that tells (keys: " + list + ")", ""};
}

// The world a parameter file is checked against: the last world file before it.
struct WorldContext {
  std::string file;
  std::string controller;
};

// Checks one file as the kind it is, saying which kind and why; a world that reads
// becomes `world` for the parameter files after it.
void Check(const std::string& path, const Registry& registry, std::string& said, WorldContext& world) {
  if (EndsWith(path, ".urdf")) {
    said = "checked as a URDF robot model (its name ends in .urdf)";
    physics::LoadRobotModel(path, physics::DefaultUrdfOptions(path));
    return;
  }
  const ConfigNode root = ConfigNode::LoadFile(path);
  if (!world.file.empty() && root.IsMap() && !root.Has("engine") && !root.Has("conditions") && !root.Has("world")) {
    // After a world: a parameter file for that world's controller.
    said = "checked as a parameter file for the controller of " + world.file + " (" + world.controller + ")";
    ReadGenome(root, registry.FindController(world.controller)->parameters(), world.controller, &registry, world.file);
    return;
  }
  const Kind k = KindOf(root, registry);
  if (k.kind.empty()) {
    throw ConfigError(path, "", "cannot tell what kind of file this is: " + k.reason +
                                    "; a world file has an `engine` key, an experiment file `world` and "
                                    "`conditions`, a parameter file a `controller` key or only a "
                                    "controller's parameters, a robot model ends in .urdf");
  }
  said = "checked as " + std::string(k.kind == "experiment" ? "an " : "a ") + k.kind + " file (" + k.reason + ")";
  if (k.kind == "world") {
    const WorldSpec w = ReadWorldSpec(root, registry);
    world = WorldContext{path, w.controller_id};
  } else if (k.kind == "experiment") {
    experiments::LoadExperiment(path, false, registry);
  } else {
    ReadGenome(root, registry.FindController(k.controller)->parameters(), k.controller, &registry);
  }
}

}  // namespace

namespace {
// A problem that names an id a plug-in may register: an unknown engine, controller or layout.
bool RegisteredByPlugin(const ConfigError& p) {
  const std::string& f = p.field();
  return (f == "engine" || f == "robots.controller" || f == "controller" || f == "layout.type") &&
         p.message().rfind("unknown ", 0) == 0;
}
}  // namespace

int RunValidate(const std::vector<std::string>& paths, const Registry& registry, const PluginProblems& plugin_problems) {
  int problems = 0;
  WorldContext world;
  for (const std::string& path : paths) {
    std::string said;
    // The file's plug-in problems, then the rest of its problems (a controller or layout that
    // a library not loaded would have registered is unknown among them).
    std::vector<ConfigError> list;
    const auto it = plugin_problems.find(path);
    const FilePlugins none;
    const FilePlugins& plugins = it != plugin_problems.end() ? it->second : none;
    list = plugins.problems;
    std::vector<std::string> unchecked;  // what only the plug-ins not loaded could register
    try {
      Check(path, registry, said, world);
    } catch (const ConfigError& e) {
      for (const ConfigError& p : e.problems()) {
        // A plug-in entry not loaded: said above when it could not be, expected when unasked.
        if (p.field().rfind("plugins[", 0) == 0 && p.message().find("is not loaded") != std::string::npos &&
            (!plugins.problems.empty() || !plugins.unloaded.empty())) {
          continue;
        }
        if (!plugins.unloaded.empty() && RegisteredByPlugin(p)) {
          const std::size_t quote = p.message().find('\'');  // "unknown controller 'x' (known: ...)"
          unchecked.push_back(p.field() + " " + (quote == std::string::npos ? p.message() : p.message().substr(quote)));
          continue;
        }
        list.push_back(p);
      }
    }
    if (!unchecked.empty()) {
      std::string what;
      for (const std::string& u : unchecked) what += (what.empty() ? "" : "; ") + u.substr(0, u.find(" (known"));
      said += "; its plug-ins were checked as files, not loaded, so what they register was not checked (" + what +
              "): validate --load-plugins loads them (their code runs)";
    } else if (!plugins.unloaded.empty()) {
      said += "; its plug-ins were checked as files, not loaded";
    }
    if (list.empty()) {
      Out() << path << ": ok, " << said << "\n";
      continue;
    }
    if (!said.empty()) std::cerr << path << ": " << said << "\n";
    for (const ConfigError& p : list) std::cerr << p.what() << "\n";
    problems += static_cast<int>(list.size());
  }
  return problems == 0 ? 0 : 2;
}

}  // namespace formica::app
