// `formica calibrate`: fits the grid's error model (SPEC §3) to what a physics world
// measured, and writes a grid world with those values.
//
// Positional error σ: the grid displaces a find when it is recorded and again on the
// way out, so a return to one's own find misses it by N(0, 2σ²) per axis, E|d|² = 4σ².
// The physics world measures d on every site-fidelity return (the robot's true place
// on arrival against the find's true place): σ = RMS(d) / 2.
// Detection error: the grid misses a resource with probability d_e per encounter; the
// physics world's detection miss rate is the share of tag passes through the camera's
// view that were never reported to the controller.
#include <cmath>
#include <iostream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "app/commands.h"
#include "app/emergent.h"
#include "core/io.h"
#include "core/world_spec.h"
#include "ga/evaluator.h"

namespace formica::app {

void AddCalibrateOptions(CLI::App& app, CalibrateOptions& o) {
  app.add_option("--world", o.world, "the physics world whose errors are measured")->required();
  app.add_option("--params", o.params, "parameter file (YAML) the robots run")->required();
  app.add_option("--grid", o.grid, "the grid world to calibrate (its errors section is replaced)");
  app.add_option("--replicates", o.replicates, "physics evaluations measured")->check(CLI::Range(1, 100000));
  app.add_option("--seed", o.seed, "master seed");
  AddParallelOptions(app, o.threads, o.mpi);
  app.add_option("--set", o.sets, "override a key of the physics world");
  app.add_option("--out", o.out, "the calibrated grid world (YAML)")->required();
}

int RunCalibrate(const CalibrateOptions& o, const Registry& registry, const std::vector<std::string>& argv,
                 ga::BatchEvaluator* mpi) {
  std::vector<ConfigOverride> overrides;
  for (const std::string& s : o.sets) overrides.push_back(ConfigOverride::Parse(s));
  const WorldSpec physics = LoadWorldFile(o.world, overrides, registry);
  if (physics.engine_id != "physics") {
    throw ConfigError(o.world, "engine", "calibrate measures a physics world; this one's engine is '" + physics.engine_id + "'");
  }
  const WorldSpec grid = LoadWorldFile(o.grid, {}, registry);
  if (grid.engine_id != "grid") throw ConfigError(o.grid, "engine", "--grid must name a grid world (engine: grid)");
  const Genome genome = LoadGenomeFile(o.params, physics.controller->parameters(), physics.controller_id);

  ga::ThreadEvaluator threads(o.threads);
  ga::BatchEvaluator& evaluator = Pick(threads, mpi);
  std::vector<ga::EvaluationTask> tasks;
  for (int i = 0; i < o.replicates; ++i) tasks.push_back({0, SeedsForReplicate(o.seed, static_cast<std::uint64_t>(i))});
  const std::vector<EvaluationResult> results = evaluator.EvaluateAll(physics, {genome}, tasks);
  const nlohmann::json e = EmergentErrors(results);
  const nlohmann::json& ret = e["site_fidelity_return_error"];
  if (!ret["rms_m"].is_number() || ret["n"].get<double>() < 1) {
    throw ConfigError(o.world, "", "no site-fidelity returns were measured in " + std::to_string(o.replicates) +
                                       " evaluations: run more, or longer");
  }
  if (!e["detection_miss_rate"].is_number()) {
    throw ConfigError(o.world, "", "no tag passed through a camera's view: nothing to measure the miss rate on");
  }
  const double sigma_m = 0.5 * ret["rms_m"].get<double>();
  const double sigma_cells = sigma_m / grid.arena.cell_m();
  const double miss = std::clamp(e["detection_miss_rate"].get<double>(), 0.0, 0.999);

  YAML::Node root = YAML::LoadFile(o.grid);
  root["name"] = root["name"] ? root["name"].as<std::string>() + "-calibrated" : std::string("calibrated");
  YAML::Node errors = root["errors"] ? root["errors"] : YAML::Node(YAML::NodeType::Map);
  errors.remove("positional_sigma_m");
  errors["positional_sigma_cells"] = sigma_cells;
  errors["detection_miss_rate"] = miss;
  root["errors"] = errors;
  YAML::Emitter out;
  out.SetDoublePrecision(6);
  out << root;
  std::ostringstream text;
  text << "# Calibrated by formica calibrate from the physics world " << o.world << " (params " << o.params << ", "
       << o.replicates << " evaluations, seed " << o.seed << ").\n"
       << "# Site-fidelity returns: " << ret["n"].get<double>() << ", RMS miss " << FormatDouble(ret["rms_m"].get<double>())
       << " m -> sigma = RMS / 2 = " << FormatDouble(sigma_m) << " m = " << FormatDouble(sigma_cells) << " cells.\n"
       << "# Tag passes: " << e["tag_passes"].get<double>() << ", detection miss rate " << FormatDouble(miss) << ".\n"
       << "# Command: ";
  for (const std::string& a : argv) text << a << " ";
  text << "\n" << out.c_str() << "\n";
  WriteFileAtomic(o.out, text.str());
  // The result must load as a grid world.
  LoadWorldFile(o.out, {}, registry);
  std::cout << "measured in " << o.world << ": " << ret["n"].get<double>() << " site-fidelity returns, RMS "
            << FormatDouble(ret["rms_m"].get<double>()) << " m; detection miss rate " << FormatDouble(miss) << " over "
            << e["tag_passes"].get<double>() << " passes\n"
            << "grid errors: positional_sigma_cells " << FormatDouble(sigma_cells) << " (" << FormatDouble(sigma_m)
            << " m), detection_miss_rate " << FormatDouble(miss) << "\n"
            << "calibrated grid world: " << o.out << "\n";
  return 0;
}

}  // namespace formica::app
