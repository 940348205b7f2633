#include <algorithm>
#include <charconv>
#include <cstring>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/batch_progress.h"
#include "app/commands.h"
#include "app/emergent.h"
#include "app/manifest.h"
#include "app/output.h"
#include "app/trace_writer.h"
#include "core/csv.h"
#include "core/engine.h"
#include "core/io.h"
#include "ga/evaluator.h"
#include "ga/failures.h"
#include "core/stats.h"
#include "core/world_spec.h"

namespace formica::app {

void AddEvaluateOptions(CLI::App& app, EvaluateOptions& o) {
  app.add_option("--world", o.world, "world file (YAML)")->required();
  app.add_option("--params", o.params, "parameter file (YAML)")->required();
  app.add_option("--replicates", o.replicates, "number of evaluations")->check(CLI::Range(1, 100000000));
  app.add_option("--first-replicate", o.first_replicate,
                 "index of the first replicate: --first-replicate K --replicates N runs replicates K..K+N-1, "
                 "the same layouts and draws as those of one longer run (to run a long evaluation in parts)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 52));
  AddSeedOption(app, o.seed, "master seed; replicate seeds are derived from it");
  AddParallelOptions(app, o.threads, o.mpi);
  app.add_option("--set", o.sets, "override a world key, e.g. errors.positional_sigma_cells=4.5");
  app.add_option("--out", o.out, "write evaluations.csv and manifest.json here");
  app.add_option("--format", o.format, "summary format")->check(CLI::IsMember({"text", "json"}));
  AddFailureOption(app, o.max_failed);
  app.add_option("--trace", o.trace,
                 "write a trace of each evaluation named by --trace-replicates into this folder, one folder "
                 "replicate-K each (docs/traces.md); results are the same with or without it");
  app.add_option("--trace-replicates", o.trace_replicates,
                 "the replicates to trace: K, K,L,... or K-M (default: the first run)")
      ->always_capture_default();
}

std::vector<std::int64_t> ParseReplicateList(const std::string& list, std::int64_t first, std::int64_t count) {
  auto bad = [&](const std::string& why) {
    return ConfigError("--trace-replicates", "trace-replicates", "'" + list + "': " + why);
  };
  auto number = [&](const std::string& text) {
    std::int64_t v = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || v < 0) {
      throw bad("'" + text + "' is not a replicate index (a whole number >= 0)");
    }
    if (v < first || v >= first + count) {
      throw bad("replicate " + text + " is not among those run (" + std::to_string(first) + "-" +
                std::to_string(first + count - 1) + ")");
    }
    return v;
  };
  std::vector<std::int64_t> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string item = list.substr(start, comma - start);
    const std::size_t dash = item.find('-');
    if (dash == std::string::npos) {
      out.push_back(number(item));
    } else {
      const std::int64_t a = number(item.substr(0, dash)), b = number(item.substr(dash + 1));
      if (b < a) throw bad("the range " + item + " runs backwards");
      for (std::int64_t k = a; k <= b; ++k) out.push_back(k);
    }
    start = comma + 1;
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

EvaluationTable TabulateEvaluations(const std::vector<EvaluationResult>& results, std::uint64_t seed,
                                    std::uint64_t first) {
  EvaluationTable t;
  // A metric named as a fixed column (a controller's "collected", say) is written as
  // "metric.NAME", so that no header names two columns alike.
  static const std::vector<std::string> kFixed = {"replicate", "layout_seed", "behaviour_seed", "ok", "collected", "failure"};
  t.metric_names = MetricNames(results);
  for (const std::string& name : t.metric_names) {
    const bool fixed = std::find(kFixed.begin(), kFixed.end(), name) != kFixed.end();
    t.metric_columns.push_back(fixed ? "metric." + name : name);
  }
  t.metrics.assign(t.metric_names.size(), {});
  t.has.assign(t.metric_names.size(), {});
  for (std::size_t m = 0; m < t.metric_names.size(); ++m) t.metrics[m].reserve(results.size()), t.has[m].reserve(results.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    const EvaluationSeeds s = SeedsForReplicate(seed, first + i);
    const EvaluationResult& r = results[i];
    t.replicate.push_back(first + i);
    t.layout_seed.push_back(s.layout);
    t.behaviour_seed.push_back(s.behaviour);
    t.ok.push_back(r.ok ? 1 : 0);
    t.collected.push_back(r.collected);
    for (std::size_t m = 0; m < t.metric_names.size(); ++m) {
      const double* v = r.FindMetric(t.metric_names[m]);
      t.metrics[m].push_back(v ? *v : std::nan(""));
      t.has[m].push_back(v != nullptr);
    }
    t.failure.push_back(r.failure);
  }
  return t;
}

std::string EvaluationTable::Csv() const {
  // One column per metric any evaluation reported, the same for every row (a failed
  // evaluation, or one without a metric, leaves its cell empty), whichever failed.
  std::ostringstream csv;
  csv << "replicate,layout_seed,behaviour_seed,ok,collected";
  for (const std::string& column : metric_columns) csv << "," << CsvCell(column);
  csv << ",failure\n";
  for (std::size_t i = 0; i < replicate.size(); ++i) {
    csv << replicate[i] << "," << layout_seed[i] << "," << behaviour_seed[i] << "," << ok[i] << "," << collected[i];
    for (std::size_t m = 0; m < metrics.size(); ++m) csv << "," << (has[m][i] ? FormatDouble(metrics[m][i]) : "");
    csv << "," << CsvCell(failure[i]) << "\n";
  }
  return csv.str();
}

EvaluateRun RunEvaluation(const EvaluateOptions& o, const Registry& registry, const std::vector<std::string>& argv,
                          ga::BatchEvaluator* mpi) {
  if (!o.out.empty()) PrepareOut(o.out, OutKind::kFolder, "evaluate");
  std::vector<std::int64_t> traced;
  if (!o.trace.empty()) {
    traced = o.trace_replicates.empty() ? std::vector<std::int64_t>{o.first_replicate}
                                        : ParseReplicateList(o.trace_replicates, o.first_replicate, o.replicates);
    PrepareOut(o.trace, OutKind::kFolder, "evaluate");
  } else if (!o.trace_replicates.empty()) {
    throw ConfigError("--trace-replicates", "trace-replicates", "given without --trace (the folder to write them in)");
  }
  std::vector<ConfigOverride> overrides;
  for (const std::string& s : o.sets) overrides.push_back(ConfigOverride::Parse(s));
  EvaluateRun run{LoadWorldFile(o.world, overrides, registry), {}, {}, {}, 0};
  const WorldSpec& world = run.world;
  run.genome = o.genome ? *o.genome
                        : LoadGenomeFile(o.params, world.controller->parameters(), world.controller_id, &registry, world.file);
  if (o.genome) {
    try {
      ValidateGenome(world.controller->parameters(), run.genome);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(o.params, "params", std::string(e.what()) + " (controller '" + world.controller_id + "')");
    }
  }
  const Genome& genome = run.genome;
  if (!traced.empty() && !world.engine->Traces()) {
    throw ConfigError(o.world, "engine", "--trace: the engine '" + world.engine_id + "' writes no traces");
  }

  // Run the replicates through the batch evaluator; results are keyed by task,
  // so the thread count never matters.
  const auto n = static_cast<std::size_t>(o.replicates);
  const auto first = static_cast<std::uint64_t>(o.first_replicate);
  std::vector<ga::EvaluationTask> tasks;
  for (std::size_t i = 0; i < n; ++i) tasks.push_back({0, SeedsForReplicate(o.seed, first + i)});
  ga::ThreadEvaluator threads(o.threads);
  ga::BatchEvaluator& evaluator = Pick(threads, mpi);
  // On a terminal, the evaluations done and how far the running ones have got (threads
  // only: MPI ranks send back results, not progress).
  TerminalBatchProgress progress("evaluate", world.duration_s);
  if (progress.on() && !mpi) threads.set_progress(&progress);
  const auto t0 = std::chrono::steady_clock::now();
  run.results = evaluator.EvaluateAll(world, {genome}, tasks);
  progress.Done();
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.table = TabulateEvaluations(run.results, o.seed, first);
  const std::vector<EvaluationResult>& results = run.results;

  // Results and manifest.
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    WriteFileAtomic(o.out + "/evaluations.csv", run.table.Csv());
    nlohmann::json extra;
    extra["subcommand"] = "evaluate";
    extra["replicates"] = o.replicates;
    extra["first_replicate"] = o.first_replicate;
    extra[mpi ? "mpi_ranks" : "threads"] = evaluator.parallelism();
    extra["overrides"] = o.sets;
    extra["wall_s"] = run.wall_s;
    std::vector<ManifestInput> inputs{{"world", o.world}};
    if (o.genome) {
      // Given by the embedding program, not read from a file: the values themselves.
      nlohmann::json values = nlohmann::json::object();
      const std::vector<ParameterSpec>& specs = world.controller->parameters();
      for (std::size_t i = 0; i < specs.size(); ++i) values[specs[i].name] = genome.values[i];
      extra["params"] = values;
    } else {
      inputs.push_back({"params", o.params});
    }
    const nlohmann::json manifest = MakeManifest(argv, o.seed, inputs, extra);
    WriteFileAtomic(o.out + "/manifest.json", manifest.dump(2) + "\n");
  }
  // Traces: each traced replicate run again, recorded; its result must be the batch's.
  for (const std::int64_t k : traced) {
    const std::size_t i = static_cast<std::size_t>(k - o.first_replicate);
    const EvaluationSeeds seeds = SeedsForReplicate(o.seed, static_cast<std::uint64_t>(k));
    TraceLog trace;
    const EvaluationResult r = EvaluateTraced(world, genome, seeds, trace);
    const EvaluationResult& batch = results[i];
    bool same = r.ok == batch.ok && r.collected == batch.collected && r.metrics.size() == batch.metrics.size();
    for (std::size_t m = 0; same && m < r.metrics.size(); ++m) {
      same = r.metrics[m].name == batch.metrics[m].name &&
             std::memcmp(&r.metrics[m].value, &batch.metrics[m].value, sizeof(double)) == 0;
    }
    if (!same) {
      throw std::logic_error("the traced run of replicate " + std::to_string(k) +
                             " differs from its untraced run (a bug: a trace must not change a result)");
    }
    nlohmann::json about;
    about["subcommand"] = "evaluate";
    about["world_file"] = o.world;
    about["params_file"] = o.params;
    about["overrides"] = o.sets;
    about["seed"] = o.seed;
    about["replicate"] = k;
    about["layout_seed"] = seeds.layout;
    about["behaviour_seed"] = seeds.behaviour;
    about["ok"] = r.ok;
    about["collected"] = r.collected;
    about["failure"] = r.failure;
    const std::string dir = o.trace + "/replicate-" + std::to_string(k);
    WriteTrace(trace, dir, about);
    if (o.format == "text") std::cerr << "formica evaluate: trace of replicate " << k << " in " << dir << "\n";
  }

  return run;
}

int RunEvaluate(const EvaluateOptions& o, const Registry& registry, const std::vector<std::string>& argv,
                ga::BatchEvaluator* mpi) {
  const EvaluateRun run = RunEvaluation(o, registry, argv, mpi);
  const WorldSpec& world = run.world;
  const std::vector<EvaluationResult>& results = run.results;
  const std::vector<std::string>& metric_names = run.table.metric_names;
  const double wall_s = run.wall_s;
  const auto n = static_cast<std::size_t>(o.replicates);
  const auto first = static_cast<std::uint64_t>(o.first_replicate);
  // Failed evaluations are counted and never scored (ga/failures.h).
  std::vector<double> collected;
  for (const EvaluationResult& r : results) {
    if (r.ok) collected.push_back(r.collected);
  }
  const int failed = ga::CountFailures(results).failed;

  // The failure policy, once what is valid is written: beyond it, exit code 1.
  const ga::FailurePolicy policy{o.max_failed};
  auto label = [first](std::size_t i) { return "replicate " + std::to_string(first + i); };
  ga::PoliceBatch(results, policy, "evaluate", label, &std::cerr, "formica ");

  // Summary.
  const Summary s = Summarize(collected);
  const bool physics = IsPhysicsResult(results.front());
  const bool lab_terms = HasEmergent(results.front());
  const nlohmann::json emergent = lab_terms ? EmergentErrors(results) : nlohmann::json();
  if (o.format == "json") {
    nlohmann::json j;
    j["n"] = s.n;
    j["failed"] = failed;
    j["mean"] = s.mean;
    j["sd"] = s.n > 1 ? nlohmann::json(s.sd) : nlohmann::json(nullptr);  // one evaluation has no spread to measure
    j["ci95"] = std::isfinite(s.ci95) ? nlohmann::json(s.ci95) : nlohmann::json(nullptr);
    j["min"] = *std::min_element(collected.begin(), collected.end());
    j["max"] = *std::max_element(collected.begin(), collected.end());
    j["world"] = o.world;
    j["params"] = o.params;
    j["seed"] = o.seed;
    j["first_replicate"] = o.first_replicate;
    j["wall_s"] = wall_s;
    nlohmann::json metrics;
    // Each metric's mean over the completed evaluations that report it, by name.
    for (const std::string& name : metric_names) {
      double sum = 0;
      int reported = 0;
      for (const EvaluationResult& r : results) {
        const double* v = r.ok ? r.FindMetric(name) : nullptr;
        if (v) sum += *v, ++reported;
      }
      metrics[name] = reported > 0 ? nlohmann::json(sum / reported) : nlohmann::json(nullptr);
    }
    j["metrics_mean"] = metrics;
    if (lab_terms) j["emergent"] = emergent;
    Out() << j.dump() << "\n";
  } else {
    Out() << "world " << o.world << " (" << world.engine_id << ", " << world.robots
              << " robots, " << world.layout->resource_count() << " resources), params " << o.params
              << "\n";
    Out() << "collected per evaluation: mean " << s.mean;
    if (s.n > 1) Out() << ", sd " << s.sd;
    if (std::isfinite(s.ci95)) Out() << ", 95% CI +/- " << s.ci95;
    Out() << " (n = " << s.n << (failed ? ", " + std::to_string(failed) + " failed" : "") << ", seed "
              << o.seed;
    if (first > 0) Out() << ", replicates " << first << "-" << first + n - 1;
    Out() << ", " << wall_s << " s)\n";
    if (physics) {
      auto fmt = [](const nlohmann::json& v) { return v.is_null() ? std::string("-") : FormatDouble(v.get<double>()); };
      for (const char* k : {"pickup_error", "arrival_error"}) {
        const nlohmann::json& e = emergent[k];
        Out() << k << " (estimated vs true position): mean " << fmt(e["mean_m"]) << " m, sd " << fmt(e["sd_m"])
                  << " m over " << e["n"].get<double>() << " events\n";
      }
      Out() << "collisions per evaluation: robot-robot " << emergent["robot_collisions_per_evaluation"].get<double>()
                << ", robot-fence " << emergent["fence_collisions_per_evaluation"].get<double>()
                << "; detection miss rate " << fmt(emergent["detection_miss_rate"]) << ", neighbour-count miss rate "
                << fmt(emergent["neighbour_count_miss_rate"]) << "\n";
      for (const auto& reason : emergent["failures"]) Out() << "failed: " << reason.get<std::string>() << "\n";
    }
    if (!o.out.empty()) Out() << "results in " << o.out << "/evaluations.csv\n";
  }
  return 0;
}

}  // namespace formica::app
