// `formica calibrate`: fits the grid's error model (docs/model.md §3) to what a physics world
// measured, and writes a grid world with those values.
//
// Positional error σ: the grid displaces a find when it is recorded and again on the
// way out, so a return to one's own find misses it by N(0, 2σ²) per axis, E|d|² = 4σ².
// The physics world measures d on every site-fidelity return (the robot's true place
// on arrival against the find's true place): σ = RMS(d) / 2.
// Detection error (--detection per-step, the default): the grid misses a resource with
// probability d_e at each search step's look-ahead check, so d_e sets the resources its
// robots find per search step. The physics robots' finds per search step are measured,
// and d_e is fitted (experiments/calibration.h) so that the grid's robots, running the
// same genome with the calibrated σ, find as many per step. --detection per-pass writes
// instead the share of tag passes through the view never reported to the controller:
// the detector's own miss rate, which is not the grid's unit (a pass through a view
// wider than one cell is no look-ahead check).
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "app/commands.h"
#include "app/emergent.h"
#include "app/output.h"
#include "core/io.h"
#include "core/world_spec.h"
#include "experiments/calibration.h"
#include "ga/evaluator.h"
#include "ga/failures.h"

namespace formica::app {

void AddCalibrateOptions(CLI::App& app, CalibrateOptions& o) {
  app.add_option("--world", o.world, "the physics world whose errors are measured")->required();
  app.add_option("--params", o.params, "parameter file (YAML) the robots run")->required();
  app.add_option("--grid", o.grid, "the grid world to calibrate (its errors section is replaced)");
  app.add_option("--replicates", o.replicates, "physics evaluations measured")->check(CLI::Range(1, 100000));
  AddSeedOption(app, o.seed, "master seed");
  AddParallelOptions(app, o.threads, o.mpi);
  app.add_option("--set", o.sets, "override a key of the physics world");
  app.add_option("--out", o.out, "the calibrated grid world (YAML)")->required();
  app.add_option("--detection", o.detection,
                 "how the grid's d_e is found: per-step (fitted so that the grid's robots find as many resources "
                 "per search step as the physics robots did) or per-pass (the share of tag passes through the "
                 "view not detected)")
      ->check(CLI::IsMember({"per-step", "per-pass"}));
  app.add_option("--grid-replicates", o.grid_replicates, "grid evaluations per trial of the per-step fit")
      ->check(CLI::Range(1, 100000));
  AddFailureOption(app, o.max_failed);
  RefuseWhereInapplicable(app, {{"--grid-replicates", [&o] { return o.detection == "per-step"; },
                                 "the per-step fit only; --detection per-pass runs no grid evaluations"}});
}

int RunCalibrate(const CalibrateOptions& o, const Registry& registry, const std::vector<std::string>& argv,
                 ga::BatchEvaluator* mpi) {
  PrepareOut(o.out, OutKind::kFile, "calibrate");
  std::vector<ConfigOverride> overrides;
  for (const std::string& s : o.sets) overrides.push_back(ConfigOverride::Parse(s));
  const WorldSpec physics = LoadWorldFile(o.world, overrides, registry);
  if (physics.engine_id != "physics") {
    throw ConfigError(o.world, "engine", "calibrate measures a physics world; this one's engine is '" + physics.engine_id + "'");
  }
  const WorldSpec grid = LoadWorldFile(o.grid, {}, registry);
  if (grid.engine_id != "grid") throw ConfigError(o.grid, "engine", "--grid must name a grid world (engine: grid)");
  const Genome genome = LoadGenomeFile(o.params, physics.controller->parameters(), physics.controller_id, &registry, physics.file);

  ga::ThreadEvaluator threads(o.threads);
  ga::BatchEvaluator& evaluator = Pick(threads, mpi);
  std::vector<ga::EvaluationTask> tasks;
  for (int i = 0; i < o.replicates; ++i) tasks.push_back({0, SeedsForReplicate(o.seed, static_cast<std::uint64_t>(i))});
  const std::vector<EvaluationResult> results = evaluator.EvaluateAll(physics, {genome}, tasks);
  // The failure policy: failed evaluations measure nothing (EmergentErrors skips them).
  const ga::FailurePolicy policy{o.max_failed};
  auto label = [](std::size_t i) { return "replicate " + std::to_string(i); };
  const ga::FailureCount count = ga::ApplyFailurePolicy(results, policy, "calibrate: " + o.world, label);
  if (count.failed > 0) std::cerr << ga::DescribeFailures(results, count, policy, "calibrate: " + o.world, label) << "\n";
  const nlohmann::json e = EmergentErrors(results);
  const nlohmann::json& ret = e["site_fidelity_return_error"];
  if (!ret["rms_m"].is_number() || ret["n"].get<double>() < 1) {
    throw ConfigError(o.world, "", "no site-fidelity returns were measured in " + std::to_string(o.replicates) +
                                       " evaluations: run more, or longer");
  }
  if (!e["detection_miss_rate"].is_number()) {
    throw ConfigError(o.world, "", "no tag passed through a camera's view: nothing to measure the miss rate on");
  }
  // Six significant digits, as the file shows them; the fit runs with the values written.
  auto six = [](double v) {
    std::ostringstream t;
    t << std::setprecision(6) << v;
    return std::stod(t.str());
  };
  const double sigma_m = 0.5 * ret["rms_m"].get<double>();
  const double sigma_cells = six(sigma_m / grid.arena.cell_m());
  const double per_pass = e["detection_miss_rate"].get<double>();

  YAML::Node root = YAML::LoadFile(o.grid);
  std::ostringstream how;  // how d_e was found, for the file and the terminal
  double miss = 0;
  if (o.detection == "per-pass") {
    miss = six(std::clamp(per_pass, 0.0, 0.999));
    how << "d_e = the detection miss rate per pass through the view, " << FormatDouble(per_pass) << " over "
        << e["tag_passes"].get<double>() << " passes (--detection per-pass)";
  } else {
    const double target = experiments::FindsPerSearchStep(results);
    if (!std::isfinite(target)) throw ConfigError(o.world, "", "the physics robots made no search step: nothing to fit");
    // The grid world at d_e = d with the calibrated σ, as long as the physics evaluations
    // (finds per step fall as resources run out), as file + overrides (MPI ranks load it too).
    const bool sigma_in_m = root["errors"] && root["errors"]["positional_sigma_m"];
    const std::string sigma_key = sigma_in_m ? "errors.positional_sigma_m" : "errors.positional_sigma_cells";
    const double sigma_value = sigma_in_m ? sigma_cells * grid.arena.cell_m() : sigma_cells;
    auto grid_at = [&](double d) {
      return LoadWorldFile(o.grid,
                           {ConfigOverride::Parse("evaluation.duration_s=" + FormatDouble(physics.duration_s)),
                            ConfigOverride::Parse(sigma_key + "=" + FormatDouble(sigma_value)),
                            ConfigOverride::Parse("errors.detection_miss_rate=" + FormatDouble(six(d)))},
                           registry);
    };
    ga::PolicedEvaluator policed(evaluator, policy, "calibrate: grid trial", &std::cerr);
    const Genome grid_genome = LoadGenomeFile(o.params, grid.controller->parameters(), grid.controller_id, &registry, grid.file);
    const experiments::DetectionFit fit =
        experiments::FitDetectionMissRate(grid_at, grid_genome, target, o.grid_replicates, o.seed, policed, 1e-4);
    miss = six(fit.miss_rate);
    how << "finds per search step " << FormatDouble(target) << " in the physics world (pickups / search steps); the grid's "
        << FormatDouble(fit.at_zero) << " with d_e = 0, " << FormatDouble(fit.achieved) << " with d_e = " << miss << " ("
        << fit.evaluations << " grid evaluations of " << FormatDouble(physics.duration_s) << " s, as the physics ones, "
        << o.grid_replicates << " per trial)";
    if (fit.at_bound && miss == 0) {
      how << "; the physics robots find at least as many per step as grid robots that miss nothing, so d_e = 0";
    } else if (fit.at_bound) {
      how << "; fewer than the grid gives at d_e = 0.999, so d_e = 0.999";
    }
    how << ". (Per pass through the view the detector missed " << FormatDouble(per_pass) << " of "
        << e["tag_passes"].get<double>() << " passes.)";
  }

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
       << "# Detection: " << how.str() << "\n"
       << "# Command: ";
  for (const std::string& a : argv) text << a << " ";
  text << "\n" << out.c_str() << "\n";
  WriteFileAtomic(o.out, text.str());
  // The result must load as a grid world.
  LoadWorldFile(o.out, {}, registry);
  std::cout << "measured in " << o.world << ": " << ret["n"].get<double>() << " site-fidelity returns, RMS "
            << FormatDouble(ret["rms_m"].get<double>()) << " m\n"
            << "detection: " << how.str() << "\n"
            << "grid errors: positional_sigma_cells " << FormatDouble(sigma_cells) << " (" << FormatDouble(sigma_m)
            << " m), detection_miss_rate " << FormatDouble(miss) << "\n"
            << "calibrated grid world: " << o.out << "\n";
  return 0;
}

}  // namespace formica::app
