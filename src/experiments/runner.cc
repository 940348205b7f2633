#include "experiments/runner.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/process.h"
#include "core/csv.h"
#include "core/hash.h"
#include "core/io.h"
#include "core/stats.h"
#include "ga/evolution.h"

namespace formica::experiments {

namespace {

namespace fs = std::filesystem;

std::string F(double v) { return FormatDouble(v); }


// What one replicate left behind.
struct Replicate {
  Genome mean_genome;               // the final generation's per-gene mean genome
  Genome best_genome;               // the final generation's best genome
  std::vector<ga::GenerationRecord> rows;  // generations.csv, one record per generation
  std::vector<double> validation;   // collected on each validation layout
};

// The records of a run's generations.csv (header skipped).
std::vector<ga::GenerationRecord> ReadGenerations(const std::string& path, std::size_t genes) {
  std::istringstream is(ReadFile(path));
  std::string line;
  std::getline(is, line);  // header
  std::vector<ga::GenerationRecord> rows;
  while (std::getline(is, line)) rows.push_back(ga::ParseGenerationRow(line, genes));
  return rows;
}

// One genome's evaluations on each of `n` layouts in one world, under the failure
// policy (`what` names the batch in its message).
std::vector<EvaluationResult> Collect(const WorldSpec& w, const Genome& g,
                                      EvaluationSeeds (*seeds)(const ExperimentSpec&, int), const ExperimentSpec& spec,
                                      int n, ga::BatchEvaluator& ev, const RunOptions& o, const std::string& what,
                                      std::ostream& log) {
  std::vector<ga::EvaluationTask> tasks;
  for (int i = 0; i < n; ++i) tasks.push_back({0, seeds(spec, i)});
  std::vector<EvaluationResult> results = ev.EvaluateAll(w, {g}, tasks);
  auto label = [](std::size_t i) { return "layout " + std::to_string(i); };
  ga::PoliceBatch(results, o.failures, what, label, &log);
  return results;
}

// What the completed evaluations collected (failed ones are never scored).
std::vector<double> Completed(const std::vector<EvaluationResult>& results) {
  std::vector<double> out;
  for (const EvaluationResult& r : results) {
    if (r.ok) out.push_back(r.collected);
  }
  return out;
}

// The swap test's evaluations in one world: [replicate][layout] for the world's
// own replicates' final mean genomes and for the baseline's.
struct SwapRuns {
  std::vector<std::vector<EvaluationResult>> own, base;
};

// Runs every replicate's final mean genome of the world and of the baseline on
// the swap layouts, as one batch: each genome once per layout.
SwapRuns RunSwap(const Condition& c, const std::vector<Replicate>& own, const std::vector<Replicate>& base,
                 const ExperimentSpec& spec, ga::BatchEvaluator& ev, const RunOptions& o, std::ostream& log) {
  std::vector<Genome> genomes;  // the world's replicates, then the baseline's
  for (const Replicate& r : own) genomes.push_back(r.mean_genome);
  for (const Replicate& r : base) genomes.push_back(r.mean_genome);
  const auto n = static_cast<std::size_t>(spec.swap_layouts);
  std::vector<ga::EvaluationTask> tasks;
  for (std::size_t g = 0; g < genomes.size(); ++g) {
    for (std::size_t i = 0; i < n; ++i) tasks.push_back({g, SwapSeeds(spec, static_cast<int>(i))});
  }
  const std::vector<EvaluationResult> results = ev.EvaluateAll(c.world, genomes, tasks);
  const std::string what = "swap in " + c.name;
  auto label = [&](std::size_t k) {
    const std::size_t g = k / n;
    return (g < own.size() ? "own replicate " + std::to_string(g) : "baseline replicate " + std::to_string(g - own.size())) +
           " layout " + std::to_string(k % n);
  };
  ga::PoliceBatch(results, o.failures, what, label, &log);
  SwapRuns runs;
  for (std::size_t g = 0; g < genomes.size(); ++g) {
    (g < own.size() ? runs.own : runs.base).emplace_back(results.begin() + static_cast<std::ptrdiff_t>(g * n),
                                                          results.begin() + static_cast<std::ptrdiff_t>((g + 1) * n));
  }
  return runs;
}

// The swap over all replicates in one world (docs/experiments.md, "The swap
// over all replicates"). With every genome on the same layouts, the mean of the
// R x R pair differences is the world's replicate mean minus the baseline's, so
// its interval is Welch's over the two sets of replicate means.
struct AllReplicatesSwap {
  std::vector<std::size_t> layouts;  // the layouts where every genome completed
  std::vector<double> own, base;     // each replicate's mean over those layouts
  double own_mean = NAN, own_sd = NAN, base_mean = NAN, base_sd = NAN;
  double difference = NAN, half_width = NAN;  // own - baseline, and its 95% half-width
  double pct = NAN, pct_half_width = NAN;     // the same as % of the baseline mean
  TTest welch{NAN, NAN, NAN};
  int pairs_better = 0;  // replicate pairs whose own genome collected more
};

AllReplicatesSwap SummarizeAllReplicates(const SwapRuns& runs) {
  AllReplicatesSwap s;
  const std::size_t n = runs.own.front().size();
  for (std::size_t i = 0; i < n; ++i) {
    bool all_ok = true;
    for (const auto* side : {&runs.own, &runs.base}) {
      for (const auto& r : *side) all_ok = all_ok && r[i].ok;
    }
    if (all_ok) s.layouts.push_back(i);
  }
  if (s.layouts.empty()) return s;
  for (const auto& [side, means] : {std::pair{&runs.own, &s.own}, std::pair{&runs.base, &s.base}}) {
    for (const auto& r : *side) {
      double sum = 0;
      for (std::size_t i : s.layouts) sum += r[i].collected;
      means->push_back(sum / static_cast<double>(s.layouts.size()));
    }
  }
  for (double a : s.own) {
    for (double b : s.base) s.pairs_better += a > b ? 1 : 0;
  }
  const Summary so = Summarize(s.own), sb = Summarize(s.base);
  s.own_mean = so.mean;
  s.base_mean = sb.mean;
  s.difference = so.mean - sb.mean;
  s.pct = sb.mean != 0 ? 100.0 * s.difference / sb.mean : NAN;
  if (so.n < 2 || sb.n < 2) return s;
  s.own_sd = so.sd;
  s.base_sd = sb.sd;
  s.welch = WelchTTest(s.own, s.base);
  s.half_width = StudentTQuantile(0.05, s.welch.dof) * std::sqrt(so.sd * so.sd / so.n + sb.sd * sb.sd / sb.n);
  s.pct_half_width = sb.mean != 0 ? 100.0 * s.half_width / sb.mean : NAN;
  return s;
}

}  // namespace

namespace {

// The tables the stages fill, written together at the end (WriteTables).
struct Tables {
  std::ostringstream validation, resources, parameters, generations, conditions;
  std::ostringstream swap, swap_raw, swap_all, swap_pairs, swap_all_raw;
};
using Replicates = std::map<std::string, std::vector<Replicate>>;

// The folder: a new experiment needs an empty one; --resume needs the same experiment.
void GuardFolder(const ExperimentSpec& spec, const RunOptions& o, const fs::path& dir) {
  const fs::path stamp = dir / "experiment.id";
  // What the GA runs depend on (each run also checks its own checkpoint); the
  // re-evaluations and the report are recomputed on every invocation.
  const std::string id = "experiment " + spec.name + " seed " + std::to_string(spec.seed) + " replicates " +
                         std::to_string(spec.replicates) + " optimizer " + spec.optimizer + " population " +
                         std::to_string(spec.settings.population) + " generations " +
                         std::to_string(spec.generations) + " evaluations " + std::to_string(spec.evaluations) + "\n";
  // Guard the folder: a new experiment needs an empty one; --resume needs the same experiment.
  if (fs::exists(stamp)) {
    if (!o.resume) throw ConfigError(stamp.string(), "--out", "this folder holds an experiment; pass --resume or choose another --out");
    if (ReadFile(stamp.string()) != id) {
      throw ConfigError(stamp.string(), "--resume", "this folder holds a different experiment (or other budgets): " + ReadFile(stamp.string()));
    }
  }
  fs::create_directories(dir / "tables");
  fs::create_directories(dir / "genomes");
  for (const char* sub : {"", "tables", "genomes"}) RemoveStaleTempFiles((dir / sub).string());
  WriteFileAtomic(stamp.string(), id);
}

void RunReplicates(const ExperimentSpec& spec, const RunOptions& o, std::ostream& log, const fs::path& dir,
                   const std::vector<ParameterSpec>& specs, ga::BatchEvaluator& ev, Replicates& reps) {
  // 1. The GA replicates of every condition (each resumable on its own).
  for (const Condition& c : spec.conditions) {
    for (int r = 0; r < spec.replicates; ++r) {
      const fs::path rdir = dir / "runs" / c.name / ("rep" + std::to_string(r));
      ga::EvolutionOptions eo;
      eo.world_file = spec.world_file;
      eo.optimizer = spec.optimizer;
      eo.generations = spec.generations;
      eo.evaluations = spec.evaluations;
      eo.settings = spec.settings;
      eo.settings.seed = ReplicateSeed(spec, c.name, r);
      eo.out_dir = rdir.string();
      eo.resume = true;
      eo.failures = o.failures;
      eo.warnings = &log;
      eo.plugins = o.plugins;
      const auto t0 = std::chrono::steady_clock::now();
      const ga::GenerationRecord last = ga::RunEvolution(eo, c.world, ev);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (last.generation > 0) {
        std::ostringstream line;
        line << "condition " << c.name << " replicate " << r + 1 << "/" << spec.replicates << ": final mean "
             << std::fixed << std::setprecision(2) << last.mean / spec.evaluations << " per evaluation ("
             << std::setprecision(1) << s << " s)\n";
        log << line.str() << std::flush;
      }
      Replicate rep;
      rep.mean_genome = LoadGenomeFile((rdir / "mean.yaml").string(), specs, c.world.controller_id);
      rep.best_genome = LoadGenomeFile((rdir / "best.yaml").string(), specs, c.world.controller_id);
      rep.rows = ReadGenerations((rdir / "generations.csv").string(), specs.size());
      reps[c.name].push_back(std::move(rep));
    }
  }

}

// Returns each condition's replicate whose genome did best on the validation layouts.
std::map<std::string, int> Validate(const ExperimentSpec& spec, const RunOptions& o, std::ostream& log,
                                    const fs::path& dir, const std::vector<ParameterSpec>& specs,
                                    ga::BatchEvaluator& ev, Replicates& reps, Tables& tables) {
  std::ostringstream &validation = tables.validation, &resources = tables.resources, &conditions = tables.conditions;
  std::map<std::string, int> best_rep;
  // 2. Re-evaluate each replicate's final mean genome on the same fresh layouts.
  validation << "condition,replicate,mean,sd,best_genome_mean,best_genome_sd\n";
  resources << "condition,positional_sigma_cells,sigma_reading,detection_miss_rate,replicates,mean,sd,ci95,"
               "best_genome_mean,best_genome_sd,best_genome_ci95\n";
  conditions << "condition,positional_sigma_cells,sigma_reading,detection_miss_rate,overrides\n";
  for (const Condition& c : spec.conditions) {
    std::vector<double> means, best_means;
    int best = 0;
    for (int r = 0; r < spec.replicates; ++r) {
      Replicate& rep = reps[c.name][static_cast<std::size_t>(r)];
      const std::string what = "condition " + c.name + " replicate " + std::to_string(r) + " validation";
      rep.validation = Completed(
          Collect(c.world, rep.mean_genome, ValidationSeeds, spec, spec.validation_layouts, ev, o, what + " (mean genome)", log));
      const Summary s = Summarize(rep.validation);
      const Summary sb = Summarize(Completed(Collect(c.world, rep.best_genome, ValidationSeeds, spec,
                                                     spec.validation_layouts, ev, o, what + " (best genome)", log)));
      validation << CsvCell(c.name) << "," << r << "," << F(s.mean) << "," << F(s.sd) << "," << F(sb.mean) << ","
                 << F(sb.sd) << "\n";
      means.push_back(s.mean);
      best_means.push_back(sb.mean);
      if (s.mean > means[static_cast<std::size_t>(best)]) best = r;
    }
    best_rep[c.name] = best;
    const Summary s = Summarize(means);
    const Summary sbest = Summarize(best_means);
    const char* reading = c.world.errors.sigma_reading == ErrorSpec::SigmaReading::kCells ? "cells" : "metres";
    resources << CsvCell(c.name) << "," << F(c.world.errors.positional_sigma_cells) << "," << reading << ","
              << F(c.world.errors.detection_miss_rate) << "," << s.n << "," << F(s.mean) << "," << F(s.sd) << ","
              << (std::isfinite(s.ci95) ? F(s.ci95) : "") << "," << F(sbest.mean) << "," << F(sbest.sd) << ","
              << (std::isfinite(sbest.ci95) ? F(sbest.ci95) : "") << "\n";
    std::string sets;
    for (const ConfigOverride& ov : c.sets) sets += (sets.empty() ? "" : " ") + ov.path + "=" + ov.value;
    conditions << CsvCell(c.name) << "," << F(c.world.errors.positional_sigma_cells) << "," << reading << ","
               << F(c.world.errors.detection_miss_rate) << "," << CsvCell(sets) << "\n";
    // The genome the swap uses: the replicate whose genome did best on the validation layouts.
    WriteFileAtomic((dir / "genomes" / (c.name + ".yaml")).string(),
                    GenomeToYaml(specs, reps[c.name][static_cast<std::size_t>(best)].mean_genome, c.world.controller_id,
                                 "Final mean genome of replicate " + std::to_string(best) + " of condition " + c.name +
                                     " (the best of " + std::to_string(spec.replicates) +
                                     " replicates on the validation layouts)"));
  }

  return best_rep;
}

void TabulateParameters(const ExperimentSpec& spec, const std::vector<ParameterSpec>& specs, Replicates& reps,
                        Tables& tables) {
  std::ostringstream &parameters = tables.parameters, &generations = tables.generations;
  // 3. Evolved parameters per condition (final mean genomes, spread over replicates),
  //    and the per-generation curves averaged over replicates.
  parameters << "condition,parameter,mean,sd,ci95\n";
  generations << "condition,generation,best_per_eval,best_ci95,mean_per_eval,mean_ci95";
  for (const ParameterSpec& p : specs) generations << "," << p.name;
  generations << "\n";
  for (const Condition& c : spec.conditions) {
    const auto& rs = reps[c.name];
    for (std::size_t j = 0; j < specs.size(); ++j) {
      std::vector<double> v;
      for (const Replicate& r : rs) v.push_back(r.mean_genome.values[j]);
      const Summary s = Summarize(v);
      parameters << CsvCell(c.name) << "," << specs[j].name << "," << F(s.mean) << "," << F(s.sd) << ","
                 << (std::isfinite(s.ci95) ? F(s.ci95) : "") << "\n";
    }
    for (std::size_t g = 0; g < rs.front().rows.size(); ++g) {
      std::vector<double> best, mean;
      for (const Replicate& r : rs) {
        best.push_back(r.rows[g].best / spec.evaluations);
        mean.push_back(r.rows[g].mean / spec.evaluations);
      }
      const Summary sb = Summarize(best), sm = Summarize(mean);
      generations << CsvCell(c.name) << "," << g + 1 << "," << F(sb.mean) << "," << (std::isfinite(sb.ci95) ? F(sb.ci95) : "")
                  << "," << F(sm.mean) << "," << (std::isfinite(sm.ci95) ? F(sm.ci95) : "");
      for (std::size_t j = 0; j < specs.size(); ++j) {
        double sum = 0;
        for (const Replicate& r : rs) sum += r.rows[g].mean_genome.values[j];
        generations << "," << F(sum / static_cast<double>(rs.size()));
      }
      generations << "\n";
    }
  }

}

void RunSwaps(const ExperimentSpec& spec, const RunOptions& o, std::ostream& log, ga::BatchEvaluator& ev,
              Replicates& reps, const std::map<std::string, int>& best_rep, Tables& tables) {
  std::ostringstream &swap = tables.swap, &swap_raw = tables.swap_raw, &swap_all = tables.swap_all,
                     &swap_pairs = tables.swap_pairs, &swap_all_raw = tables.swap_all_raw;
  // 4. Parameter swapping. In each swap world, every replicate's final mean genome
  //    of that world and of the baseline run on the same swap layouts (the same
  //    seeds for all; one batch, each genome once per layout). The study's form
  //    takes one genome each (the replicate best on the validation layouts); the
  //    all-replicates form sets every own replicate against every baseline one.
  swap << "world,baseline,n,mean_baseline_genome,sd_baseline_genome,mean_evolved_genome,sd_evolved_genome,"
          "pct_difference,t,dof,p,welch_t,welch_dof,welch_p,paired_t,paired_dof,paired_p\n";
  swap_raw << "world,layout,baseline_genome,evolved_genome\n";
  swap_all << "world,baseline,replicates,baseline_replicates,layouts,mean_baseline_genomes,sd_baseline_genomes,"
              "mean_evolved_genomes,sd_evolved_genomes,difference,difference_ci95_low,difference_ci95_high,"
              "pct_difference,pct_ci95_low,pct_ci95_high,welch_t,welch_dof,welch_p,pairs,pairs_evolved_better\n";
  swap_pairs << "world,replicate,baseline_replicate,layouts,mean_baseline_genome,mean_evolved_genome,difference,"
                "pct_difference\n";
  swap_all_raw << "world,genome,replicate,layout,collected\n";
  const std::vector<Replicate>& base_reps = reps[spec.baseline];
  for (const std::string& wname : spec.swap_worlds) {
    const Condition& c = spec.condition(wname);
    const SwapRuns runs = RunSwap(c, reps[c.name], base_reps, spec, ev, o, log);
    // The study's form: the two chosen genomes, paired where both completed.
    const std::vector<EvaluationResult>& ra = runs.base[static_cast<std::size_t>(best_rep.at(spec.baseline))];
    const std::vector<EvaluationResult>& rb = runs.own[static_cast<std::size_t>(best_rep.at(c.name))];
    std::vector<double> a, b;
    for (std::size_t i = 0; i < ra.size(); ++i) {
      if (!ra[i].ok || !rb[i].ok) continue;
      a.push_back(ra[i].collected);
      b.push_back(rb[i].collected);
      swap_raw << CsvCell(c.name) << "," << i << "," << F(a.back()) << "," << F(b.back()) << "\n";
    }
    const Summary sa = Summarize(a), sb = Summarize(b);
    const bool testable = a.size() >= 2;
    const TTest st = testable ? StudentTTest(b, a) : TTest{}, wt = testable ? WelchTTest(b, a) : TTest{},
                pt = testable ? PairedTTest(b, a) : TTest{};
    const double pct = sa.mean != 0 ? 100.0 * (sb.mean - sa.mean) / sa.mean : 0.0;
    swap << CsvCell(c.name) << "," << CsvCell(spec.baseline) << "," << a.size() << "," << F(sa.mean) << "," << F(sa.sd) << "," << F(sb.mean)
         << "," << F(sb.sd) << "," << F(pct) << "," << F(st.t) << "," << F(st.dof) << "," << F(st.p) << "," << F(wt.t)
         << "," << F(wt.dof) << "," << F(wt.p) << "," << F(pt.t) << "," << F(pt.dof) << "," << F(pt.p) << "\n";
    // Over all replicates: each genome's mean over the layouts where every genome completed.
    const AllReplicatesSwap all = SummarizeAllReplicates(runs);
    for (std::size_t i = 0; i < all.own.size(); ++i) {
      for (std::size_t j = 0; j < all.base.size(); ++j) {
        const double d = all.own[i] - all.base[j];
        swap_pairs << CsvCell(c.name) << "," << i << "," << j << "," << all.layouts.size() << "," << F(all.base[j]) << ","
                   << F(all.own[i]) << "," << F(d) << "," << (all.base[j] != 0 ? F(100.0 * d / all.base[j]) : "") << "\n";
      }
    }
    for (const auto& [side, rs] : {std::pair{"evolved", &runs.own}, std::pair{"baseline", &runs.base}}) {
      for (std::size_t r = 0; r < rs->size(); ++r) {
        for (std::size_t i : all.layouts) {
          swap_all_raw << CsvCell(c.name) << "," << side << "," << r << "," << i << "," << F((*rs)[r][i].collected) << "\n";
        }
      }
    }
    auto opt = [](double v) { return std::isfinite(v) ? F(v) : std::string(); };
    swap_all << CsvCell(c.name) << "," << CsvCell(spec.baseline) << "," << all.own.size() << "," << all.base.size() << ","
             << all.layouts.size() << "," << opt(all.base_mean) << "," << opt(all.base_sd) << "," << opt(all.own_mean) << ","
             << opt(all.own_sd) << "," << opt(all.difference) << "," << opt(all.difference - all.half_width) << ","
             << opt(all.difference + all.half_width) << "," << opt(all.pct) << "," << opt(all.pct - all.pct_half_width)
             << "," << opt(all.pct + all.pct_half_width) << "," << opt(all.welch.t) << "," << opt(all.welch.dof) << ","
             << opt(all.welch.p) << "," << all.own.size() * all.base.size() << "," << all.pairs_better << "\n";
  }

}

void WriteTables(const ExperimentSpec& spec, const RunOptions& o, std::ostream& log, const fs::path& dir,
                 const Tables& tables) {
  // 5. Tables (atomic), figures (a script) and the report.
  const fs::path t = dir / "tables";
  WriteFileAtomic((t / "conditions.csv").string(), tables.conditions.str());
  WriteFileAtomic((t / "validation.csv").string(), tables.validation.str());
  WriteFileAtomic((t / "resources_vs_error.csv").string(), tables.resources.str());
  WriteFileAtomic((t / "parameters.csv").string(), tables.parameters.str());
  WriteFileAtomic((t / "generations.csv").string(), tables.generations.str());
  WriteFileAtomic((t / "swap.csv").string(), tables.swap.str());
  WriteFileAtomic((t / "swap_layouts.csv").string(), tables.swap_raw.str());
  WriteFileAtomic((t / "swap_all.csv").string(), tables.swap_all.str());
  WriteFileAtomic((t / "swap_pairs.csv").string(), tables.swap_pairs.str());
  WriteFileAtomic((t / "swap_all_layouts.csv").string(), tables.swap_all_raw.str());
  nlohmann::json meta;
  meta["name"] = spec.name;
  meta["experiment_file"] = spec.file;
  meta["world_file"] = spec.world_file;
  meta["seed"] = spec.seed;
  meta["replicates"] = spec.replicates;
  meta["optimizer"] = spec.optimizer;
  meta["population"] = spec.settings.population;
  meta["generations"] = spec.generations;
  meta["evaluations"] = spec.evaluations;
  meta["validation_layouts"] = spec.validation_layouts;
  meta["swap_layouts"] = spec.swap_layouts;
  meta["baseline"] = spec.baseline;
  meta["swap_worlds"] = spec.swap_worlds;
  meta["curves"] = spec.curves;
  WriteFileAtomic((t / "experiment.json").string(), meta.dump(2) + "\n");
  if (!o.plot_script.empty()) {
    // Run without a shell: no character of the folder's name is interpreted. The script
    // writes the report before any figure, so a failed figure costs the figure only.
    const ProgramResult fig = RunProgram({PythonInterpreter(), o.plot_script, dir.string()});
    if (!fig.ok()) {
      throw std::runtime_error("the figure script " + o.plot_script + " failed (" + fig.Describe() + "); the tables are in " +
                               t.string() + (fs::exists(dir / "report.md") ? " and the report in " + (dir / "report.md").string() : ""));
    }
  }
  log << "tables in " << t.string();
  if (!o.plot_script.empty()) log << "; report " << (dir / "report.md").string();  // none with --no-figures
  log << "\n";
}

}  // namespace

void RunExperiment(const ExperimentSpec& spec, const RunOptions& o, std::ostream& log) {
  const fs::path dir(o.out);
  GuardFolder(spec, o, dir);
  const auto& specs = spec.conditions.front().world.controller->parameters();
  ga::ThreadEvaluator threads(o.threads);
  ga::BatchEvaluator& ev = o.evaluator ? *o.evaluator : threads;
  Replicates reps;
  RunReplicates(spec, o, log, dir, specs, ev, reps);  // 1. the GA replicates of every condition
  Tables tables;
  const std::map<std::string, int> best_rep = Validate(spec, o, log, dir, specs, ev, reps, tables);  // 2.
  TabulateParameters(spec, specs, reps, tables);                                                   // 3.
  RunSwaps(spec, o, log, ev, reps, best_rep, tables);                                              // 4.
  WriteTables(spec, o, log, dir, tables);                                                          // 5.
}

}  // namespace formica::experiments
