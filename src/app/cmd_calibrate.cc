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
//
// --model distance (the lab's form, docs/iant-robot.md): the localisation and travel
// profiles measured in 1 m bins of distance (app/emergent.h) are fitted with the lab's
// lines per axis (experiments/calibration.h FitDistanceError), and the two detection
// probabilities are written as the grid's miss rates: d_e = 1 − the tag detection
// probability, errors.neighbour_miss_rate = 1 − the neighbour detection probability. The
// measured world may be a physics world or a grid world (whose profiles come from its own
// injected errors: the round trip the tests make), or a measurement made before
// (--emergent: evaluate's JSON or compare's emergent.json#PARAMS/WORLD).
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "app/commands.h"
#include "app/emergent.h"
#include "app/output.h"
#include "core/io.h"
#include "core/plugin_loader.h"
#include "core/world_spec.h"
#include "experiments/calibration.h"
#include "ga/evaluator.h"
#include "ga/failures.h"

namespace formica::app {

void AddCalibrateOptions(CLI::App& app, CalibrateOptions& o) {
  CLI::Option* emergent =
      app.add_option("--emergent", o.emergent,
                     "--model distance: fit a measurement made before instead of running --world: evaluate's JSON "
                     "output (--format json), or compare's emergent.json#PARAMS/WORLD (labels as in its tables)");
  app.add_option("--world", o.world,
                 "the world whose errors are measured (physics; with --model distance a grid world too)")
      ->excludes(emergent);
  app.add_option("--params", o.params, "parameter file (YAML) the robots run")->excludes(emergent);
  app.add_option("--model", o.model,
                 "the grid's error model: sigma (a constant positional sigma and d_e) or distance (the lab's lines "
                 "of sd against the distance from the nest per axis, for localisation and travel, and its two "
                 "detection probabilities)")
      ->check(CLI::IsMember({"sigma", "distance"}));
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
  RefuseWhereInapplicable(
      app, {{"--grid-replicates", [&o] { return o.detection == "per-step" && o.model == "sigma"; },
             "the per-step fit of --model sigma only; --detection per-pass and --model distance run no grid "
             "evaluations"},
            {"--detection", [&o] { return o.model == "sigma"; },
             "--model sigma only; --model distance writes the measured detection probabilities as miss rates"},
            {"--emergent", [&o] { return o.model == "distance"; },
             "--model distance only (--model sigma fits d_e by running grid trials beside its measurement)"},
            {"--replicates", [&o] { return o.emergent.empty(); }, "a measurement made before (--emergent) runs nothing"},
            {"--set", [&o] { return o.emergent.empty(); }, "a measurement made before (--emergent) runs nothing"},
            {"--seed", [&o] { return o.emergent.empty(); }, "a measurement made before (--emergent) runs nothing"}});
}

namespace {

namespace fs = std::filesystem;

// The grid world's `plugins:` entries made to name the same libraries from the calibrated
// world's folder (a relative entry is relative to the file that holds it).
void MovePluginEntries(YAML::Node& root, const std::string& from_file, const std::string& to_file) {
  if (!root["plugins"] || !root["plugins"].IsSequence()) return;
  const fs::path to_dir = fs::absolute(to_file).parent_path();
  YAML::Node moved(YAML::NodeType::Sequence);
  for (const YAML::Node& e : root["plugins"]) {
    const std::string entry = e.as<std::string>();
    if (fs::path(entry).is_absolute()) {
      moved.push_back(entry);
      continue;
    }
    const fs::path lib = fs::absolute(ResolvePluginEntry(entry, from_file)).lexically_normal();
    moved.push_back(lib.lexically_relative(to_dir).string());
  }
  root["plugins"] = moved;
}

// Writes the calibrated world only once it loads as a world: into a file beside `path`,
// loaded there (its relative paths mean there what they mean at `path`), then renamed; a
// world that does not load leaves nothing behind.
void WriteCalibratedWorld(const std::string& path, const std::string& text, const Registry& registry) {
  const std::string checking = path + ".checking";
  WriteFileAtomic(checking, text);
  try {
    LoadWorldFile(checking, {}, registry);
  } catch (const ConfigError& e) {
    std::error_code ec;
    fs::remove(checking, ec);
    throw ConfigError(path, e.field(), "the calibrated world would not load, so it was not written: " + std::string(e.what()));
  }
  fs::rename(checking, path);
}

// Six significant digits, as the file shows them.
double Six(double v) {
  std::ostringstream t;
  t << std::setprecision(6) << v;
  return std::stod(t.str());
}

// A number as the file shows it: six significant digits (yaml-cpp would write a double's
// every digit, 0.48924499999999999 for 0.489245).
YAML::Node Number(double v) {
  std::ostringstream t;
  t << std::setprecision(6) << v;
  return YAML::Node(t.str());
}

// `genome` on --replicates evaluations of `measured` (seeds from --seed), under the
// failure policy: beyond --max-failed it throws; failed evaluations measure nothing
// (EmergentErrors skips them).
std::vector<EvaluationResult> Measure(const CalibrateOptions& o, const WorldSpec& measured, const Genome& genome,
                                      ga::BatchEvaluator& evaluator) {
  std::vector<ga::EvaluationTask> tasks;
  for (int i = 0; i < o.replicates; ++i) tasks.push_back({0, SeedsForReplicate(o.seed, static_cast<std::uint64_t>(i))});
  std::vector<EvaluationResult> results = evaluator.EvaluateAll(measured, {genome}, tasks);
  const ga::FailurePolicy policy{o.max_failed};
  auto label = [](std::size_t i) { return "replicate " + std::to_string(i); };
  ga::PoliceBatch(results, policy, "calibrate: " + o.world, label, &std::cerr);
  return results;
}

// The measurement named by --emergent: FILE (evaluate's JSON: its "emergent") or
// FILE#PARAMS/WORLD (compare's emergent.json).
nlohmann::json ReadEmergent(const std::string& source) {
  const std::size_t hash = source.find('#');
  const std::string path = source.substr(0, hash);
  const std::string pick = hash == std::string::npos ? "" : source.substr(hash + 1);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ReadInputFile(path));
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(path, "--emergent", std::string("not JSON: ") + e.what());
  }
  if (pick.empty()) {
    if (j.is_object() && j.contains("emergent")) return j["emergent"];
    if (j.is_object() && j.contains("localisation_error")) return j;
    throw ConfigError(path, "--emergent",
                      "holds no \"emergent\" object (evaluate's JSON); for compare's emergent.json name "
                      "FILE#PARAMS/WORLD");
  }
  const std::size_t slash = pick.find('/');
  const std::string params = pick.substr(0, slash), world = slash == std::string::npos ? "" : pick.substr(slash + 1);
  if (slash == std::string::npos || !j.is_object() || !j.contains(params) || !j[params].is_object() ||
      !j[params].contains(world)) {
    std::string known;
    if (j.is_object()) {
      for (const auto& [p, ws] : j.items()) {
        if (!ws.is_object()) continue;
        for (const auto& [w, e] : ws.items()) known += (known.empty() ? "" : ", ") + p + "/" + w;
      }
    }
    throw ConfigError(path, "--emergent", "no measurement '" + pick + "' (known: " + (known.empty() ? "none" : known) + ")");
  }
  return j[params][world];
}

// A profile of the pooled emergent errors as the fit's bins.
std::vector<experiments::ProfileBin> Bins(const nlohmann::json& e, const std::string& name, const std::string& source) {
  if (!e.contains(name) || !e[name].is_array() || e[name].empty()) {
    throw ConfigError(source, name, "no " + name + " profile in the measurement (a physics world, or a grid world "
                                    "built since the grid kept profiles)");
  }
  auto num = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : std::nan(""); };
  std::vector<experiments::ProfileBin> bins;
  for (const nlohmann::json& b : e[name]) {
    experiments::ProfileBin p;
    p.from_m = num(b["from_m"]);
    p.to_m = num(b["to_m"]);
    p.n = num(b["n"]);
    p.mean_d_m = b.contains("mean_d_m") ? num(b["mean_d_m"]) : std::nan("");
    p.sd_m[0] = num(b["sd_x_m"]);
    p.sd_m[1] = num(b["sd_y_m"]);
    // A measurement given with --emergent is input like any other: checked, not trusted.
    const std::string bin = name + " bin " + std::to_string(bins.size());
    if (!(p.n >= 0) || !std::isfinite(p.n)) throw ConfigError(source, bin, "n = " + FormatDouble(p.n) + " is not a count");
    if (!(p.to_m > p.from_m)) throw ConfigError(source, bin, "from_m .. to_m is not a distance bin");
    for (const double sd : p.sd_m) {
      if (!std::isnan(sd) && !(sd >= 0 && std::isfinite(sd))) {
        throw ConfigError(source, bin, "sd " + FormatDouble(sd) + " m is not a standard deviation (finite, >= 0)");
      }
    }
    bins.push_back(p);
  }
  return bins;
}

int RunCalibrateDistance(const CalibrateOptions& o, const Registry& registry, const std::vector<std::string>& argv,
                         ga::BatchEvaluator* mpi) {
  const WorldSpec grid = LoadWorldFile(o.grid, {}, registry);
  if (grid.engine_id != "grid") throw ConfigError(o.grid, "engine", "--grid must name a grid world (engine: grid)");
  nlohmann::json e;
  std::string source;  // what was measured, for the file and the terminal
  if (!o.emergent.empty()) {
    e = ReadEmergent(o.emergent);
    source = "the measurement " + o.emergent;
  } else {
    std::vector<ConfigOverride> overrides;
    for (const std::string& s : o.sets) overrides.push_back(ConfigOverride::Parse(s));
    const WorldSpec measured = LoadWorldFile(o.world, overrides, registry);
    const Genome genome =
        LoadGenomeFile(o.params, measured.controller->parameters(), measured.controller_id, &registry, measured.file);
    ga::ThreadEvaluator threads(o.threads);
    e = EmergentErrors(Measure(o, measured, genome, Pick(threads, mpi)));
    source = "the " + measured.engine_id + " world " + o.world + " (params " + o.params + ", " +
             std::to_string(o.replicates) + " evaluations, seed " + std::to_string(o.seed) + ")";
    // The measurement is kept before it is fitted: a fit that fails costs no rerun
    // (calibrate --model distance --emergent OUT.emergent.json fits it again).
    nlohmann::json kept;
    kept["emergent"] = e;
    WriteFileAtomic(o.out + ".emergent.json", kept.dump(2) + "\n");
  }
  // A failure of the fit names where the measurement is kept.
  const std::string kept_note = o.emergent.empty() ? " (the measurement is kept in " + o.out + ".emergent.json: fit it "
                                                        "again with --emergent " + o.out + ".emergent.json)"
                                                   : "";
  const std::string where = o.emergent.empty() ? o.world : o.emergent;
  const Vec2 nest = grid.arena.CellToWorld(grid.arena.nest);
  const double half = 0.5 * grid.arena.size_m;
  const double fence_m = std::min({half - nest.x(), half + nest.x(), half - nest.y(), half + nest.y()});
  auto probability = [&](const char* key) {
    if (!e.contains(key) || !e[key].is_number()) {
      throw ConfigError(where, key, std::string("not measured (no ") + key + " in the measurement: nothing passed or was counted)" + kept_note);
    }
    const double v = e[key].get<double>();
    if (!(v >= 0 && v <= 1)) throw ConfigError(where, key, FormatDouble(v) + " is not a probability (0 to 1)");
    return v;
  };
  const double p_tag = probability("tag_detection_probability");
  const double p_nb = probability("neighbour_detection_probability");
  experiments::DistanceFit fits[2];
  const char* names[2] = {"localisation_error", "travel_error"};
  for (int k = 0; k < 2; ++k) {
    try {
      const std::vector<experiments::ProfileBin> bins = Bins(e, names[k], where);
      fits[k] = experiments::FitDistanceError(bins, grid.arena.cell_m(), fence_m, names[k]);
    } catch (const ConfigError& x) {
      throw ConfigError(x.location(), x.field(), x.message() + kept_note);
    } catch (const std::runtime_error& x) {
      throw ConfigError(where, "", x.what() + kept_note);  // the message names the profile
    }
  }
  const double miss = Six(std::clamp(1 - p_tag, 0.0, 0.999));
  const double nb_miss = Six(std::clamp(1 - p_nb, 0.0, 0.999));

  YAML::Node root = YAML::LoadFile(o.grid);
  MovePluginEntries(root, o.grid, o.out);
  root["name"] = root["name"] ? root["name"].as<std::string>() + "-calibrated" : std::string("calibrated");
  YAML::Node errors = root["errors"] ? root["errors"] : YAML::Node(YAML::NodeType::Map);
  errors.remove("positional_sigma_m");
  errors["positional_sigma_cells"] = 0;
  errors["detection_miss_rate"] = Number(miss);
  errors["neighbour_miss_rate"] = Number(nb_miss);
  std::ostringstream lines;  // the fitted lines, for the file's comment and the terminal
  for (int k = 0; k < 2; ++k) {
    const DistanceError& m = fits[k].model;
    YAML::Node node(YAML::NodeType::Map);
    YAML::Node slope(YAML::NodeType::Sequence), intercept(YAML::NodeType::Sequence);
    for (int a = 0; a < 2; ++a) {
      slope.push_back(Number(m.slope[a]));
      intercept.push_back(Number(m.intercept_m[a]));
    }
    slope.SetStyle(YAML::EmitterStyle::Flow);
    intercept.SetStyle(YAML::EmitterStyle::Flow);
    node["slope"] = slope;
    node["intercept_m"] = intercept;
    node.SetStyle(YAML::EmitterStyle::Flow);
    errors[k == 0 ? "localisation" : "travel"] = node;
    for (int a = 0; a < 2; ++a) {
      lines << "# " << (k == 0 ? "localisation" : "travel") << " " << (a ? "y" : "x") << ": sd = "
            << FormatDouble(Six(m.slope[a])) << " d " << (m.intercept_m[a] < 0 ? "- " : "+ ")
            << FormatDouble(Six(std::fabs(m.intercept_m[a]))) << " m, from bins " << fits[k].bins_text[a] << " ("
            << fits[k].events_used[a] << " events)\n";
    }
  }
  root["errors"] = errors;
  YAML::Emitter out;
  out.SetDoublePrecision(6);
  out << root;
  std::ostringstream text;
  text << "# Calibrated by formica calibrate --model distance from " << source << ".\n"
       << "# The lab's lines (sd per axis = slope * d + intercept, d the distance from the nest in m), fitted by\n"
       << "# weighted least squares to the 1 m bins with 30 events or more, an sd of a cell or more and the fence\n"
       << "# more than two sd beyond them:\n"
       << lines.str() << "# Detection: tag detection probability " << FormatDouble(p_tag) << " -> detection_miss_rate "
       << FormatDouble(miss) << "; neighbour detection probability " << FormatDouble(p_nb) << " -> neighbour_miss_rate "
       << FormatDouble(nb_miss) << ".\n"
       << "# Command: ";
  for (const std::string& a : argv) text << a << " ";
  text << "\n" << out.c_str() << "\n";
  WriteCalibratedWorld(o.out, text.str(), registry);
  Out() << "measured: " << source << "\n" << lines.str() << "# detection: tag " << FormatDouble(p_tag)
            << " -> detection_miss_rate " << FormatDouble(miss) << ", neighbour " << FormatDouble(p_nb)
            << " -> neighbour_miss_rate " << FormatDouble(nb_miss) << "\n"
            << "calibrated grid world: " << o.out << "\n";
  return 0;
}

}  // namespace

int RunCalibrate(const CalibrateOptions& o, const Registry& registry, const std::vector<std::string>& argv,
                 ga::BatchEvaluator* mpi) {
  PrepareOut(o.out, OutKind::kFile, "calibrate");
  // The world it writes must not replace one of its inputs.
  {
    std::error_code ec;
    const auto out = std::filesystem::weakly_canonical(o.out, ec);
    const std::string emergent_file = o.emergent.substr(0, o.emergent.find('#'));
    for (const auto& [option, input] : {std::pair<const char*, std::string>{"--world", o.world}, {"--grid", o.grid},
                                        {"--params", o.params}, {"--emergent", emergent_file}}) {
      if (input.empty()) continue;
      std::error_code e2;
      if (std::filesystem::equivalent(out, input, e2)) {
        throw ConfigError("--out", "out", "'" + o.out + "' is the " + option + " file (" + input +
                                              "): calibrate would replace its own input; write the calibrated world elsewhere");
      }
    }
  }
  if (o.emergent.empty() && (o.world.empty() || o.params.empty())) {
    throw ConfigError("formica calibrate", o.world.empty() ? "--world" : "--params",
                      "give --world and --params (the world to measure and what its robots run)" +
                          std::string(o.model == "distance" ? ", or --emergent (a measurement made before)" : ""));
  }
  if (o.model == "distance") return RunCalibrateDistance(o, registry, argv, mpi);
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
  const ga::FailurePolicy policy{o.max_failed};
  const std::vector<EvaluationResult> results = Measure(o, physics, genome, evaluator);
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
  auto six = [](double v) { return Six(v); };
  const double sigma_m = 0.5 * ret["rms_m"].get<double>();
  const double sigma_cells = six(sigma_m / grid.arena.cell_m());
  const double per_pass = e["detection_miss_rate"].get<double>();

  YAML::Node root = YAML::LoadFile(o.grid);
  MovePluginEntries(root, o.grid, o.out);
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
  errors["positional_sigma_cells"] = Number(sigma_cells);
  errors["detection_miss_rate"] = Number(miss);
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
  WriteCalibratedWorld(o.out, text.str(), registry);
  Out() << "measured in " << o.world << ": " << ret["n"].get<double>() << " site-fidelity returns, RMS "
            << FormatDouble(ret["rms_m"].get<double>()) << " m\n"
            << "detection: " << how.str() << "\n"
            << "grid errors: positional_sigma_cells " << FormatDouble(sigma_cells) << " (" << FormatDouble(sigma_m)
            << " m), detection_miss_rate " << FormatDouble(miss) << "\n"
            << "calibrated grid world: " << o.out << "\n";
  return 0;
}

}  // namespace formica::app
