// `formica compare`: parameter sets evaluated in several worlds on paired layouts and
// seeds (docs/model.md §8) — resources collected per world with 95% intervals, the gap to the
// first world, paired differences with a paired t-test, each physics world's emergent
// errors — written as CSV tables, a report, figures and a manifest.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <filesystem>
#include <functional>
#include <map>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "core/process.h"
#include "app/emergent.h"
#include "experiments/calibration.h"
#include "app/manifest.h"
#include "app/output.h"
#include "core/csv.h"
#include "core/io.h"
#include "core/world_spec.h"
#include "experiments/compare.h"
#include "ga/evaluator.h"
#include "ga/failures.h"


namespace formica::app {
namespace {

namespace fs = std::filesystem;

// Short, unique labels from file names: "paper-grid", "paper-physics", ...
std::vector<std::string> Labels(const std::vector<std::string>& files) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string stem = fs::path(files[i]).stem().string();
    const bool taken = std::find(out.begin(), out.end(), stem) != out.end();
    out.push_back(taken ? stem + "-" + std::to_string(i + 1) : stem);
  }
  return out;
}

// Parameter files' labels: the file's name, with its folder where two share a name
// ("runs/a/mean.yaml", "runs/b/mean.yaml": "a/mean", "b/mean"), and the controller
// before it where the files are for several ("cpfa:example", "ddsa:ddsa-params").
std::vector<std::string> ParamsLabels(const std::vector<std::string>& files, const std::vector<std::string>& controllers) {
  std::vector<std::string> stems;
  for (const std::string& f : files) stems.push_back(fs::path(f).stem().string());
  std::vector<std::string> out;
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::string label = stems[i];
    if (std::count(stems.begin(), stems.end(), stems[i]) > 1) {
      const std::string folder = fs::path(files[i]).parent_path().filename().string();
      if (!folder.empty()) label = folder + "/" + label;
    }
    if (std::adjacent_find(controllers.begin(), controllers.end(), std::not_equal_to<>()) != controllers.end()) {
      std::string c = controllers[i];
      if (c.rfind("formica.", 0) == 0) c = c.substr(8);
      label = c + ":" + label;
    }
    out.push_back(label);
  }
  // Still the same (the same file twice, say): numbered.
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (std::find(out.begin(), out.begin() + static_cast<long>(i), out[i]) != out.begin() + static_cast<long>(i)) {
      out[i] += "-" + std::to_string(i + 1);
    }
  }
  return out;
}

std::string Num(double v) { return std::isfinite(v) ? FormatDouble(v) : ""; }
std::string Num(const nlohmann::json& v) { return v.is_number() ? FormatDouble(v.get<double>()) : ""; }
nlohmann::json Finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

void AddCompareOptions(CLI::App& app, CompareOptions& o) {
  app.add_option("--params", o.params, "parameter file(s) (YAML, or shipped names); repeat for several, for one controller or several (each file runs the controller it is for; the first is the reference)")->required();
  app.add_option("--worlds", o.worlds, "world files (or shipped names), comma-separated; the first is the reference")
      ->required()
      ->delimiter(',');
  app.add_option("--replicates", o.replicates, "paired layouts and seeds per world")->check(CLI::Range(2, 100000));
  AddSeedOption(app, o.seed, "master seed; replicate i uses the same seeds in every world");
  AddParallelOptions(app, o.threads, o.mpi);
  app.add_option("--set", o.sets, "override a key in every world, e.g. evaluation.duration_s=600");
  app.add_option("--out", o.out, "write the tables, report, figures and manifest here")->required();
  app.add_flag("--no-figures", o.no_figures, "skip the figures (matplotlib)");
  AddFailureOption(app, o.max_failed);
}

namespace {

// What compare runs: each parameter file's genome and the worlds it runs in (copies of the
// worlds with robots.controller set to its controller where that is not the worlds').
struct CompareInputs {
  std::map<std::string, std::vector<WorldSpec>> worlds_of;  // by controller
  const std::vector<WorldSpec>* base = nullptr;             // the worlds as given
  std::vector<std::string> controllers;                     // of each parameter file
  std::vector<Genome> genomes;
  std::vector<const std::vector<WorldSpec>*> worlds_for;    // of each parameter file
};

CompareInputs LoadCompareInputs(const CompareOptions& o, const Registry& registry) {
  CompareInputs in;
  std::vector<std::string>& controllers = in.controllers;
  std::map<std::string, std::vector<WorldSpec>>& worlds_of = in.worlds_of;
  std::vector<Genome>& genomes = in.genomes;
  std::vector<const std::vector<WorldSpec>*>& worlds_for = in.worlds_for;
  std::vector<ConfigOverride> overrides;
  for (const std::string& s : o.sets) overrides.push_back(ConfigOverride::Parse(s));
  std::vector<WorldSpec> loaded;
  for (const std::string& w : o.worlds) loaded.push_back(LoadWorldFile(w, overrides, registry));
  for (const WorldSpec& w : loaded) {
    if (w.controller_id != loaded.front().controller_id) {
      throw ConfigError(w.file, "robots.controller", "every world must run the same controller ('" +
                                                         loaded.front().controller_id + "' in " + loaded.front().file +
                                                         "); a parameter file for another controller runs it in every world");
    }
  }
  std::vector<const WorldSpec*> ptrs;
  for (const WorldSpec& w : loaded) ptrs.push_back(&w);
  experiments::CheckPaired(ptrs, o.seed, o.replicates);
  // Each parameter file runs its own controller (its controller: key, or the controller
  // its keys belong to): a file for another controller than the worlds' runs in copies of
  // the worlds with robots.controller set to it, on the same layouts and seeds.
  for (const std::string& p : o.params) controllers.push_back(ParameterFileController(p, loaded.front().controller_id, registry));
  worlds_of.emplace(loaded.front().controller_id, std::move(loaded));
  in.base = &worlds_of.begin()->second;
  for (std::size_t p = 0; p < o.params.size(); ++p) {
    if (worlds_of.count(controllers[p])) continue;
    if (registry.FindController(controllers[p]) == nullptr) {
      throw ConfigError(o.params[p], "controller", "is for controller '" + controllers[p] +
                                                       "', which is not registered (load its plug-in with --plugin PATH)");
    }
    std::vector<ConfigOverride> with = overrides;
    with.push_back(ConfigOverride::Parse("robots.controller=" + controllers[p]));
    std::vector<WorldSpec> copies;
    for (const std::string& w : o.worlds) {
      try {
        copies.push_back(LoadWorldFile(w, with, registry));
      } catch (const ConfigError& e) {
        throw ConfigError(o.params[p], "controller",
                          "is for controller '" + controllers[p] + "', which cannot run in " + w +
                              " (compare runs every parameter file in every world, on the same layouts): " + e.what());
      }
    }
    worlds_of.emplace(controllers[p], std::move(copies));
  }
  for (std::size_t p = 0; p < o.params.size(); ++p) {
    const std::vector<WorldSpec>& ws = worlds_of.at(controllers[p]);
    genomes.push_back(LoadGenomeFile(o.params[p], ws.front().controller->parameters(), controllers[p], &registry, ws.front().file));
    worlds_for.push_back(&ws);
  }
  return in;
}

// The files are one set: an older run's manifest (written last) and report go first, so
// that tables written before a failure (a full disk) never stand beside another run's
// manifest. A folder holding manifest.json holds a complete set.
void ClearOlderRun(const CompareOptions& o) {
  fs::create_directories(o.out);
  for (const char* f : {"manifest.json", "report.md"}) {
    std::error_code ec;
    fs::remove(fs::path(o.out) / f, ec);
    if (ec) throw ConfigError(o.out, "--out", std::string("cannot remove the older run's ") + f + ": " + ec.message());
  }
}

// What compare writes, filled parameter file by parameter file.
struct CompareTables {
  std::ostringstream results_csv, summary_csv, paired_csv, params_csv, report, timing;
  nlohmann::json emergent_all;
  std::vector<std::vector<experiments::WorldResults>> by_world;  // per world, each parameter file's results
};

// One parameter file in every world: what each world gave.
struct ParamsRun {
  std::vector<experiments::WorldResults> per_world;
  std::vector<nlohmann::json> emergent;
  std::vector<double> wall, steps, yield;
  std::vector<std::array<double, 5>> share;
};

// Where the robots' time goes: shares of robot-time per mode (the grid has no approaching or
// counting; a physics robot avoids within its modes).
constexpr std::array<const char*, 5> kModes = {"travelling", "searching", "returning", "approaching", "counting"};

ParamsRun EvaluateParams(const CompareOptions& o, std::size_t p, const CompareInputs& in,
                         const std::vector<std::string>& world_labels, const std::vector<std::string>& params_labels,
                         ga::BatchEvaluator& evaluator, bool mpi, const std::vector<ga::EvaluationTask>& tasks,
                         CompareTables& tables) {
  const std::vector<Genome>& genomes = in.genomes;
  const std::vector<const std::vector<WorldSpec>*>& worlds_for = in.worlds_for;
  const auto n = static_cast<std::size_t>(o.replicates);
  const ga::FailurePolicy policy{o.max_failed};
  std::ostringstream &results_csv = tables.results_csv, &timing = tables.timing;
  auto& by_world = tables.by_world;
  ParamsRun run;
  const std::vector<WorldSpec>& worlds = *worlds_for[p];
  std::vector<experiments::WorldResults>& per_world = run.per_world;
  std::vector<nlohmann::json>& emergent = run.emergent;
  emergent.resize(worlds.size());
  std::vector<double>& wall = run.wall;
  wall.resize(worlds.size());
  // Search effort and its yield, in both kinds of world: search steps per evaluation
  // and resources found per step (what the grid's d_e governs; see calibrate).
  std::vector<double>& steps = run.steps;
  std::vector<double>& yield = run.yield;
  steps.resize(worlds.size()), yield.resize(worlds.size());
  std::vector<std::array<double, 5>>& share = run.share;
  share.resize(worlds.size());
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<EvaluationResult> results = evaluator.EvaluateAll(worlds[w], {genomes[p]}, tasks);
    wall[w] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // The failure policy, per world (failed replicates are left out of its pairs).
    const std::string what = params_labels[p] + " in " + world_labels[w];
    auto label = [](std::size_t i) { return "replicate " + std::to_string(i); };
    ga::PoliceBatch(results, policy, what, label, &std::cerr, "  ");
    experiments::WorldResults wr;
    wr.world = world_labels[w];
    for (std::size_t i = 0; i < n; ++i) {
      const EvaluationSeeds s = SeedsForReplicate(o.seed, i);
      wr.collected.push_back(results[i].collected);
      wr.ok.push_back(results[i].ok);
      results_csv << CsvCell(params_labels[p]) << "," << CsvCell(world_labels[w]) << "," << i << "," << s.layout << ","
                  << s.behaviour << "," << (results[i].ok ? 1 : 0) << "," << results[i].collected << ","
                  << CsvCell(results[i].failure) << "\n";
    }
    if (HasEmergent(results.front())) emergent[w] = EmergentErrors(results);
    // One pass over the completed evaluations: search steps, and robot-seconds per mode
    // (a mode an engine does not have is absent from its metrics and counts 0).
    double ok = 0, sum = 0;
    std::array<double, 5> t{};
    for (const EvaluationResult& r : results) {
      if (!r.ok) continue;
      ++ok, sum += r.metric("search_steps");
      for (const ResultMetrics::Ref m : r.metrics) {
        for (std::size_t k = 0; k < kModes.size(); ++k) {
          if (m.name.rfind("robot_s_", 0) == 0 && m.name.compare(8, std::string::npos, kModes[k]) == 0) t[k] += m.value;
        }
      }
    }
    steps[w] = ok > 0 ? sum / ok : std::nan("");
    yield[w] = experiments::FindsPerSearchStep(results);
    double total = 0;
    for (double v : t) total += v;
    for (std::size_t k = 0; k < t.size(); ++k) share[w][k] = total > 0 ? t[k] / total : std::nan("");
    std::cerr << "  " << params_labels[p] << " in " << world_labels[w] << ": " << n << " evaluations, " << FormatDouble(wall[w]) << " s\n";
    timing << "params " << params_labels[p] << " world " << world_labels[w] << " evaluations " << n << " wall_s "
           << FormatDouble(wall[w]) << " " << (mpi ? "mpi_ranks " : "threads ") << evaluator.parallelism() << "\n";
    experiments::WorldResults as_params = wr;
    as_params.world = params_labels[p];
    by_world[w].push_back(std::move(as_params));
    per_world.push_back(std::move(wr));
  }
  return run;
}

// The error profiles of each world that has them (emergent.json's), in the report: per
// 1 m bin of distance from the nest to 6 m, the lab's two as sd x / y and the errors of
// going back to a find as rms, in cm, each with its count of events.
void ReportProfiles(const std::vector<std::string>& world_labels, const std::vector<nlohmann::json>& emergent,
                    std::ostringstream& report) {
  constexpr int kBins = 6;
  const std::array<std::pair<const char*, const char*>, 4> kinds{
      {{"localisation_error", "localisation sd x / y"}, {"travel_error", "travel sd x / y"},
       {"return_error", "return rms (own find)"}, {"recruit_error", "recruit rms (another's find)"}}};
  std::ostringstream rows;
  for (std::size_t w = 0; w < world_labels.size(); ++w) {
    const nlohmann::json& e = emergent[w];
    if (!e.is_object()) continue;
    for (const auto& [key, what] : kinds) {
      if (!e.contains(key) || !e[key].is_array() || e[key].empty()) continue;
      const bool axes = std::string(key) == "localisation_error" || std::string(key) == "travel_error";
      rows << "| " << world_labels[w] << " | " << what << " |";
      for (int k = 0; k < kBins; ++k) {
        const nlohmann::json b = k < static_cast<int>(e[key].size()) ? e[key][static_cast<std::size_t>(k)] : nlohmann::json();
        auto cm = [&](const char* f) {
          if (!b.is_object() || !b[f].is_number()) return std::string("—");
          std::ostringstream os;
          os << std::fixed << std::setprecision(1) << 100 * b[f].get<double>();
          return os.str();
        };
        const long n = b.is_object() && b["n"].is_number() ? std::lround(b["n"].get<double>()) : 0;
        rows << " " << (axes ? cm("sd_x_m") + " / " + cm("sd_y_m") : cm("rms_m")) << " (" << n << ") |";
      }
      rows << "\n";
    }
  }
  if (rows.str().empty()) return;
  report << "Errors by distance from the nest (cm; events in brackets): localisation (recorded find minus find) "
            "and travel (an informed trip's end minus its target) as each axis's sd; the errors of going back to a "
            "delivered find (the trip's true end against the find's true place) as the rms of their length. "
            "The lab's lines and their bins: docs/iant-world.md.\n\n"
         << "| world | error | 0–1 m | 1–2 m | 2–3 m | 3–4 m | 4–5 m | 5–6 m |\n|---|---|---|---|---|---|---|---|\n"
         << rows.str() << "\n";
}

// The parameter file's section of the report, its summary and paired rows.
void ReportParams(const CompareOptions& o, std::size_t p, const CompareInputs& in, const ParamsRun& run,
                  const std::vector<std::string>& world_labels, const std::vector<std::string>& params_labels,
                  CompareTables& tables) {
  const std::vector<WorldSpec>& worlds = *in.worlds_for[p];
  const std::vector<std::string>& controllers = in.controllers;
  const std::vector<experiments::WorldResults>& per_world = run.per_world;
  const std::vector<nlohmann::json>& emergent = run.emergent;
  const std::vector<double>&steps = run.steps, &yield = run.yield;
  const std::vector<std::array<double, 5>>& share = run.share;
  std::ostringstream &summary_csv = tables.summary_csv, &paired_csv = tables.paired_csv, &report = tables.report;
  nlohmann::json& emergent_all = tables.emergent_all;
  const experiments::Comparison c = experiments::Compare(per_world);

  report << "## " << params_labels[p] << " (" << o.params[p] << ", controller " << controllers[p] << ")\n\n"
         << "| world | engine | n | failed | collected (mean ± 95% CI) | sd | gap to " << world_labels[0]
         << " | pickup error (m) | arrival error (m) | detection miss | neighbour-count miss | robot / fence collisions"
            " | search steps | finds per search step | robot-time % travel / search / return / approach / count |\n"
         << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    const experiments::WorldSummary& s = c.worlds[w];
    const nlohmann::json& e = emergent[w];
    const double gap = w == 0 ? 0.0 : c.paired[w - 1].gap;
    auto get = [&](const char* a, const char* b = nullptr) {
      if (e.is_null() || !e.contains(a)) return nlohmann::json();
      return b ? e[a][b] : e[a];
    };
    summary_csv << CsvCell(params_labels[p]) << "," << CsvCell(world_labels[w]) << "," << worlds[w].engine_id << "," << s.n << "," << s.failed << ","
                << Num(s.mean) << "," << Num(s.sd) << "," << Num(s.ci95) << "," << Num(gap) << "," << Num(get("pickup_error", "mean_m")) << ","
                << Num(get("arrival_error", "mean_m")) << "," << Num(get("detection_miss_rate")) << ","
                << Num(get("neighbour_count_miss_rate")) << "," << Num(get("robot_collisions_per_evaluation")) << ","
                << Num(get("fence_collisions_per_evaluation")) << "," << Num(steps[w]) << "," << Num(yield[w]) << ",";
    for (std::size_t k = 0; k < share[w].size(); ++k) summary_csv << (k ? "," : "") << Num(share[w][k]);
    summary_csv << "\n";
    auto cell = [&](const nlohmann::json& v, int digits) {
      if (!v.is_number()) return std::string("—");
      std::ostringstream os;
      os.setf(std::ios::fixed);
      os.precision(digits);
      os << v.get<double>();
      return os.str();
    };
    std::string split;
    for (std::size_t k = 0; k < share[w].size(); ++k) {
      if (k) split += " / ";
      split += cell(Finite(100 * share[w][k]), 0);
    }
    std::ostringstream ci;
    ci.setf(std::ios::fixed);
    ci.precision(1);
    ci << s.mean << " ± " << s.ci95;
    report << "| " << world_labels[w] << " | " << worlds[w].engine_id << " | " << s.n << " | " << s.failed << " | " << ci.str()
           << " | " << cell(s.sd, 1) << " | " << (w == 0 ? std::string("—") : cell(100 * gap, 1) + "%") << " | "
           << cell(get("pickup_error", "mean_m"), 3) << " | " << cell(get("arrival_error", "mean_m"), 3) << " | "
           << cell(get("detection_miss_rate"), 3) << " | " << cell(get("neighbour_count_miss_rate"), 3) << " | "
           << cell(get("robot_collisions_per_evaluation"), 0) << " / " << cell(get("fence_collisions_per_evaluation"), 0)
           << " | " << cell(Finite(steps[w]), 0) << " | " << cell(Finite(yield[w]), 4) << " | " << split << " |\n";
    emergent_all[params_labels[p]][world_labels[w]] = e;
  }
  report << "\nPaired differences (world − " << world_labels[0] << ", replicates both completed):\n\n"
         << "| world | n | mean difference ± 95% CI | sd | t | dof | p |\n|---|---|---|---|---|---|---|\n";
  for (const experiments::PairedDifference& d : c.paired) {
    paired_csv << CsvCell(params_labels[p]) << "," << CsvCell(d.world) << "," << CsvCell(d.reference) << "," << d.n << "," << Num(d.mean) << "," << Num(d.sd)
               << "," << Num(d.ci95) << "," << Num(d.gap) << "," << Num(d.t) << "," << Num(d.dof) << "," << Num(d.p) << "\n";
    std::ostringstream row;
    row.setf(std::ios::fixed);
    row.precision(2);
    row << "| " << d.world << " | " << d.n << " | " << d.mean << " ± " << d.ci95 << " | " << d.sd << " | " << d.t << " | "
        << d.dof << " | " << std::setprecision(4) << d.p << " |\n";
    report << row.str();
  }
  report << "\n";
  ReportProfiles(world_labels, emergent, report);
  Out() << report.str().substr(report.str().rfind("## " + params_labels[p]));
}

// The parameter sets against the first, world by world.
void ReportParamsAgainstFirst(const CompareOptions& o, const CompareInputs& in, const std::vector<std::string>& world_labels,
                              const std::vector<std::string>& params_labels, CompareTables& tables) {
  const std::vector<WorldSpec>& base = *in.base;
  const std::vector<std::string>& controllers = in.controllers;
  const auto& by_world = tables.by_world;
  std::ostringstream &report = tables.report, &params_csv = tables.params_csv;
  if (in.genomes.size() > 1) {
    report << "## Parameter sets against " << params_labels[0] << ", per world\n\n"
           << "Each set against " << params_labels[0] << " (" << o.params[0]
           << ") in the same world on the same layouts and seeds (replicates both completed).\n\n";
    for (std::size_t w = 0; w < base.size(); ++w) {
      const experiments::Comparison c = experiments::Compare(by_world[w]);
      report << "### " << world_labels[w] << "\n\n| params | controller | n | collected (mean ± 95% CI) | difference ± 95% CI | gap | t | dof | p |\n"
             << "|---|---|---|---|---|---|---|---|---|\n";
      for (std::size_t p = 0; p < c.worlds.size(); ++p) {
        const experiments::WorldSummary& s = c.worlds[p];
        std::ostringstream row;
        row.setf(std::ios::fixed);
        row.precision(1);
        row << "| " << params_labels[p] << " | " << controllers[p] << " | " << s.n << " | " << s.mean << " ± " << s.ci95 << " | ";
        if (p == 0) {
          row << "— | — | — | — | — |\n";
        } else {
          const experiments::PairedDifference& d = c.paired[p - 1];
          row << std::setprecision(2) << d.mean << " ± " << d.ci95 << " | " << std::setprecision(1) << 100 * d.gap << "% | "
              << std::setprecision(2) << d.t << " | " << d.dof << " | " << std::setprecision(4) << d.p << " |\n";
          params_csv << CsvCell(world_labels[w]) << "," << CsvCell(d.world) << "," << CsvCell(controllers[p]) << ","
                     << CsvCell(d.reference) << "," << d.n << "," << Num(d.mean) << "," << Num(d.sd) << "," << Num(d.ci95)
                     << "," << Num(d.gap) << "," << Num(d.t) << "," << Num(d.dof) << "," << Num(d.p) << "\n";
        }
        report << row.str();
      }
      report << "\n";
    }
    Out() << report.str().substr(report.str().rfind("## Parameter sets against"));
  }

}

}  // namespace

int RunCompare(const CompareOptions& o, const Registry& registry, const std::vector<std::string>& argv,
               ga::BatchEvaluator* mpi) {
  PrepareOut(o.out, OutKind::kFolder, "compare");
  if (o.worlds.size() < 2 && o.params.size() < 2) {
    throw ConfigError("--worlds", "worlds", "compare needs two worlds or two parameter files (got one of each): name more worlds "
                                            "(--worlds A,B) or more parameter files (--params A --params B)");
  }
  const CompareInputs in = LoadCompareInputs(o, registry);
  ClearOlderRun(o);
  const std::vector<std::string> world_labels = Labels(o.worlds), params_labels = ParamsLabels(o.params, in.controllers);
  ga::ThreadEvaluator threads(o.threads);
  ga::BatchEvaluator& evaluator = Pick(threads, mpi);
  std::vector<ga::EvaluationTask> tasks;
  for (std::size_t i = 0; i < static_cast<std::size_t>(o.replicates); ++i) tasks.push_back({0, SeedsForReplicate(o.seed, i)});

  CompareTables tables;
  std::ostringstream &results_csv = tables.results_csv, &summary_csv = tables.summary_csv,
                     &paired_csv = tables.paired_csv, &params_csv = tables.params_csv, &report = tables.report,
                     &timing = tables.timing;
  nlohmann::json& emergent_all = tables.emergent_all;
  results_csv << "params,world,replicate,layout_seed,behaviour_seed,ok,collected,failure\n";
  summary_csv << "params,world,engine,n,failed,mean,sd,ci95,gap,pickup_error_m,arrival_error_m,detection_miss_rate,"
                 "neighbour_count_miss_rate,robot_collisions,fence_collisions,search_steps,finds_per_search_step,"
                 "time_travelling,time_searching,time_returning,time_approaching,time_counting\n";
  paired_csv << "params,world,reference,n,mean_difference,sd,ci95,gap,t,dof,p\n";
  // Between parameter sets, per world (each against the first set, on the same layouts).
  params_csv << "world,params,controller,reference,n,mean_difference,sd,ci95,gap,t,dof,p\n";
  tables.by_world.resize(in.base->size());
  report << "# Grid versus physics: " << o.replicates << " paired replicates, seed " << o.seed << "\n\n"
         << "Replicate i uses the same layout and behaviour seeds in every world (the same resource cells; "
            "the physics world places tags at their centres). The first world is the reference.\n\n";
  for (std::size_t p = 0; p < in.genomes.size(); ++p) {
    const ParamsRun run = EvaluateParams(o, p, in, world_labels, params_labels, evaluator, mpi != nullptr, tasks, tables);
    ReportParams(o, p, in, run, world_labels, params_labels, tables);
  }
  ReportParamsAgainstFirst(o, in, world_labels, params_labels, tables);

  WriteFileAtomic(o.out + "/results.csv", results_csv.str());
  WriteFileAtomic(o.out + "/paired_params.csv", params_csv.str());
  WriteFileAtomic(o.out + "/summary.csv", summary_csv.str());
  WriteFileAtomic(o.out + "/paired.csv", paired_csv.str());
  WriteFileAtomic(o.out + "/emergent.json", emergent_all.dump(2) + "\n");
  WriteFileAtomic(o.out + "/timing.log", timing.str());
  std::vector<ManifestInput> inputs;
  for (std::size_t i = 0; i < o.worlds.size(); ++i) inputs.push_back({"world " + world_labels[i], o.worlds[i]});
  for (std::size_t i = 0; i < o.params.size(); ++i) inputs.push_back({"params " + params_labels[i], o.params[i]});
  nlohmann::json extra;
  extra["subcommand"] = "compare";
  extra["replicates"] = o.replicates;
  extra[mpi ? "mpi_ranks" : "threads"] = evaluator.parallelism();
  extra["overrides"] = o.sets;
  // The figure, by a script run without a shell (no character of --out is interpreted);
  // its failure costs the figure only: the tables, report and manifest are written.
  std::string figure_failure;
  if (!o.no_figures) {
    const std::string script = ScriptPath("plot_compare.py");
    const ProgramResult fig = RunProgram({PythonInterpreter(), script, o.out});
    if (fig.ok()) {
      report << "![resources collected per world](compare.png)\n";
    } else {
      figure_failure = "the figure script " + script + " failed (" + fig.Describe() + ")";
      report << "(No figure: " << figure_failure << ".)\n";
    }
    extra["figures"] = fig.ok() ? "compare.png" : figure_failure;
  }
  WriteFileAtomic(o.out + "/report.md", report.str());
  WriteFileAtomic(o.out + "/manifest.json", MakeManifest(argv, o.seed, inputs, extra).dump(2) + "\n");
  if (!figure_failure.empty()) {
    throw std::runtime_error(figure_failure + "; the tables, report and manifest are in " + o.out);
  }
  Out() << "tables, report and figures in " << o.out << "\n";
  return 0;
}

}  // namespace formica::app
