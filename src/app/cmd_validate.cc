#include <filesystem>
#include <iostream>

#include "app/commands.h"
#include "core/world_spec.h"
#include "experiments/experiment.h"
#include "physics/robot_model.h"

namespace formica::app {

namespace {
// Prints a file's problems; returns how many there were.
int Report(const std::string& path, const std::function<void()>& check) {
  try {
    check();
  } catch (const ConfigError& e) {
    const std::vector<ConfigError> problems = e.problems();
    for (const ConfigError& p : problems) std::cerr << p.what() << "\n";
    return static_cast<int>(problems.size());
  }
  std::cout << path << ": ok\n";
  return 0;
}

// Where a URDF's package:// URIs are looked for: the folder above its own (so that
// models/iant/iant.urdf finds package://iant/...), then the project's models/.
physics::UrdfOptions UrdfPackagePaths(const std::string& path) {
  namespace fs = std::filesystem;
  physics::UrdfOptions options;
  const fs::path dir = fs::absolute(fs::path(path)).parent_path();
  options.package_paths.push_back(dir.parent_path().string());
#ifdef FORMICA_SCRIPTS_DIR
  const fs::path models = fs::path(FORMICA_SCRIPTS_DIR).parent_path() / "models";
  std::error_code ec;
  if (fs::is_directory(models, ec)) options.package_paths.push_back(models.string());
#endif
  return options;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

int RunValidate(const std::vector<std::string>& paths, const Registry& registry) {
  int problems = 0;
  for (const std::string& path : paths) {
    problems += Report(path, [&] {
      if (EndsWith(path, ".urdf")) {
        physics::LoadRobotModel(path, UrdfPackagePaths(path));
        return;
      }
      const ConfigNode root = ConfigNode::LoadFile(path);
      // A world file names its engine, an experiment file its conditions;
      // anything else is read as a parameter file.
      if (root.IsMap() && root.Has("engine")) {
        ReadWorldSpec(root, registry);
        return;
      }
      if (root.IsMap() && root.Has("conditions")) {
        experiments::LoadExperiment(path, false, registry);
        return;
      }
      std::string controller = "formica.cpfa";
      if (root.IsMap() && root.Has("controller")) {
        const ConfigNode c = root.Child("controller");
        controller = c.AsString();
        if (!registry.FindController(controller)) {
          c.Fail("unknown controller '" + controller + "' (known: " + registry.ControllerIds() + ")");
        }
      }
      ReadGenome(root, registry.FindController(controller)->parameters(), controller);
    });
  }
  return problems == 0 ? 0 : 2;
}

}  // namespace formica::app
