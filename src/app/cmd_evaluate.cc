#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/manifest.h"
#include "core/engine.h"
#include "core/io.h"
#include "ga/evaluator.h"
#include "core/stats.h"
#include "core/world_spec.h"

namespace formica::app {

void AddEvaluateOptions(CLI::App& app, EvaluateOptions& o) {
  app.add_option("--world", o.world, "world file (YAML)")->required();
  app.add_option("--params", o.params, "parameter file (YAML)")->required();
  app.add_option("--replicates", o.replicates, "number of evaluations")->check(CLI::Range(1, 100000000));
  app.add_option("--seed", o.seed, "master seed; replicate seeds are derived from it");
  app.add_option("--threads", o.threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 4096));
  app.add_option("--set", o.sets, "override a world key, e.g. errors.positional_sigma_cells=4.5");
  app.add_option("--out", o.out, "write evaluations.csv and manifest.json here");
  app.add_option("--format", o.format, "summary format")->check(CLI::IsMember({"text", "json"}));
}

int RunEvaluate(const EvaluateOptions& o, const Registry& registry,
                const std::vector<std::string>& argv) {
  std::vector<ConfigOverride> overrides;
  for (const std::string& s : o.sets) overrides.push_back(ConfigOverride::Parse(s));
  const WorldSpec world = LoadWorldFile(o.world, overrides, registry);
  const Genome genome =
      LoadGenomeFile(o.params, world.controller->parameters(), world.controller_id);

  // Run the replicates through the batch evaluator; results are keyed by task,
  // so the thread count never matters.
  const auto n = static_cast<std::size_t>(o.replicates);
  std::vector<ga::EvaluationTask> tasks;
  for (std::size_t i = 0; i < n; ++i) tasks.push_back({0, SeedsForReplicate(o.seed, i)});
  ga::ThreadEvaluator evaluator(o.threads);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<EvaluationResult> results = evaluator.EvaluateAll(world, {genome}, tasks);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::vector<double> collected;
  int failed = 0;
  for (const EvaluationResult& r : results) {
    if (r.ok) collected.push_back(r.collected);
    else ++failed;
  }

  // Results and manifest.
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    std::ostringstream csv;
    csv << "replicate,layout_seed,behaviour_seed,ok,collected";
    for (const Metric& m : results.front().metrics) csv << "," << m.name;
    csv << ",failure\n";
    for (std::size_t i = 0; i < n; ++i) {
      const EvaluationSeeds s = SeedsForReplicate(o.seed, i);
      const EvaluationResult& r = results[i];
      csv << i << "," << s.layout << "," << s.behaviour << "," << (r.ok ? 1 : 0) << "," << r.collected;
      for (const Metric& m : r.metrics) csv << "," << FormatDouble(m.value);
      csv << "," << r.failure << "\n";
    }
    WriteFileAtomic(o.out + "/evaluations.csv", csv.str());
    nlohmann::json extra;
    extra["subcommand"] = "evaluate";
    extra["replicates"] = o.replicates;
    extra["threads"] = evaluator.parallelism();
    extra["overrides"] = o.sets;
    extra["wall_s"] = wall_s;
    const nlohmann::json manifest =
        MakeManifest(argv, o.seed, {{"world", o.world}, {"params", o.params}}, extra);
    WriteFileAtomic(o.out + "/manifest.json", manifest.dump(2) + "\n");
  }

  // Summary.
  if (collected.empty()) {
    std::cerr << "formica evaluate: every evaluation failed; first reason: " << results.front().failure << "\n";
    return 1;
  }
  const Summary s = Summarize(collected);
  // The physics world's emergent errors, pooled over every successful evaluation:
  // each reports the mean and sd of its own n events, so the pooled figures are exact.
  nlohmann::json emergent;
  auto pooled = [&](const std::string& key, const std::string& count) {
    double n_all = 0, sum = 0, sq = 0;
    for (const EvaluationResult& r : results) {
      if (!r.ok) continue;
      const double nk = r.metric(count), mk = r.metric(key + "_error_mean_m"), sk = r.metric(key + "_error_sd_m");
      n_all += nk;
      sum += nk * mk;
      sq += (nk > 1 ? (nk - 1) * sk * sk : 0.0) + nk * mk * mk;
    }
    nlohmann::json e;
    e["n"] = n_all;
    const double mean = n_all > 0 ? sum / n_all : 0.0;
    e["mean_m"] = n_all > 0 ? nlohmann::json(mean) : nlohmann::json(nullptr);
    e["sd_m"] = n_all > 1 ? nlohmann::json(std::sqrt(std::max(0.0, (sq - n_all * mean * mean) / (n_all - 1))))
                          : nlohmann::json(nullptr);
    emergent[key + "_error"] = e;
  };
  const bool physics = std::any_of(results.front().metrics.begin(), results.front().metrics.end(),
                                   [](const Metric& m) { return m.name == "pickup_error_mean_m"; });
  if (physics) {
    pooled("pickup", "pickups");
    pooled("arrival", "arrivals_informed");
    double robot = 0, fence = 0, passes = 0, detections = 0, whole = 0, whole_detected = 0, nb_true = 0, nb_counted = 0, frames = 0,
           gated = 0;
    for (const EvaluationResult& r : results) {
      if (!r.ok) continue;
      robot += r.metric("robot_collisions");
      fence += r.metric("fence_collisions");
      passes += r.metric("tag_passes");
      detections += r.metric("tag_detections");
      whole += r.metric("tag_passes_whole");
      whole_detected += r.metric("tag_detections_whole");
      nb_true += r.metric("neighbours_true");
      nb_counted += r.metric("neighbours_counted");
      frames += r.metric("camera_frames");
      gated += r.metric("camera_frames_gated");
    }
    auto rate = [](double missed_of, double of) { return of > 0 ? nlohmann::json(1 - missed_of / of) : nlohmann::json(nullptr); };
    emergent["tag_passes"] = passes;
    emergent["neighbour_count_miss_rate"] = rate(nb_counted, nb_true);
    if (frames + gated > 0) {
      // Camera detector: passes in which the tag's black square lay wholly in the image at
      // least once, and the decoder's own miss rate among them (the rest of the detection
      // miss rate is geometry: tags that only grazed the view).
      emergent["tag_passes_whole"] = whole;
      emergent["decoder_miss_rate"] = rate(whole_detected, whole);
      emergent["camera_frames_per_evaluation"] = frames / static_cast<double>(collected.size());
      emergent["camera_frames_gated_share"] = gated / (frames + gated);
    }
    const double ok_n = static_cast<double>(collected.size());
    emergent["robot_collisions_per_evaluation"] = robot / ok_n;
    emergent["fence_collisions_per_evaluation"] = fence / ok_n;
    emergent["detection_miss_rate"] = passes > 0 ? nlohmann::json(1 - detections / passes) : nlohmann::json(nullptr);
    emergent["failed_evaluations"] = failed;
    nlohmann::json reasons = nlohmann::json::array();
    for (const EvaluationResult& r : results) {
      if (!r.ok) reasons.push_back(r.failure);
    }
    emergent["failures"] = reasons;
  }
  if (o.format == "json") {
    nlohmann::json j;
    j["n"] = s.n;
    j["failed"] = failed;
    j["mean"] = s.mean;
    j["sd"] = s.sd;
    j["ci95"] = std::isfinite(s.ci95) ? nlohmann::json(s.ci95) : nlohmann::json(nullptr);
    j["min"] = *std::min_element(collected.begin(), collected.end());
    j["max"] = *std::max_element(collected.begin(), collected.end());
    j["world"] = o.world;
    j["params"] = o.params;
    j["seed"] = o.seed;
    j["wall_s"] = wall_s;
    nlohmann::json metrics;
    for (std::size_t k = 0; k < results.front().metrics.size(); ++k) {
      double sum = 0;
      for (const EvaluationResult& r : results) sum += r.metrics[k].value;
      metrics[results.front().metrics[k].name] = sum / static_cast<double>(n);
    }
    j["metrics_mean"] = metrics;
    if (physics) j["emergent"] = emergent;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "world " << o.world << " (" << world.engine_id << ", " << world.robots
              << " robots, " << world.layout->resource_count() << " resources), params " << o.params
              << "\n";
    std::cout << "collected per evaluation: mean " << s.mean << ", sd " << s.sd;
    if (std::isfinite(s.ci95)) std::cout << ", 95% CI +/- " << s.ci95;
    std::cout << " (n = " << s.n << (failed ? ", " + std::to_string(failed) + " failed" : "") << ", seed "
              << o.seed << ", " << wall_s << " s)\n";
    if (physics) {
      auto fmt = [](const nlohmann::json& v) { return v.is_null() ? std::string("-") : FormatDouble(v.get<double>()); };
      for (const char* k : {"pickup_error", "arrival_error"}) {
        const nlohmann::json& e = emergent[k];
        std::cout << k << " (estimated vs true position): mean " << fmt(e["mean_m"]) << " m, sd " << fmt(e["sd_m"])
                  << " m over " << e["n"].get<double>() << " events\n";
      }
      std::cout << "collisions per evaluation: robot-robot " << emergent["robot_collisions_per_evaluation"].get<double>()
                << ", robot-fence " << emergent["fence_collisions_per_evaluation"].get<double>()
                << "; footprint miss rate " << fmt(emergent["detection_miss_rate"]) << "\n";
      for (const auto& reason : emergent["failures"]) std::cout << "failed: " << reason.get<std::string>() << "\n";
    }
    if (!o.out.empty()) std::cout << "results in " << o.out << "/evaluations.csv\n";
  }
  return failed == 0 ? 0 : 1;
}

}  // namespace formica::app
