#pragma once
/// @file
/// The `formica` subcommands. Each Run* returns the process exit code; user-input
/// errors propagate as ConfigError and the caller turns them into exit code 2.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/engine.h"
#include "core/registry.h"

#include "ga/evolution.h"

namespace formica::app {

/// A file's `plugins:` as validate found them: what is wrong with them, and those that
/// were checked as files but not loaded (validate without --load-plugins).
struct FilePlugins {
  std::vector<ConfigError> problems;
  std::vector<std::string> unloaded;
};
/// By file, as named on the command line.
using PluginProblems = std::map<std::string, FilePlugins>;


// Every command that evaluates takes `--threads N` or `--mpi`. Under `--mpi`
// (`mpirun -np N formica CMD --mpi ...`) main makes the MPI job's evaluator on
// rank 0 and passes it to the command as `mpi`; the other ranks evaluate what
// it sends (src/ga/mpi_evaluator.h). Outputs are the same either way.

/// Adds `--threads N` (0 = all cores) and `--mpi`, which exclude each other.
void AddParallelOptions(CLI::App& app, int& threads, bool& mpi);

/// Adds `--max-failed FRACTION`: the largest share of a batch of evaluations
/// that may fail (default 0: any failure ends the command with exit code 1;
/// the policy: src/ga/failures.h, docs/errors.md).
void AddFailureOption(CLI::App& app, double& max_failed);

/// An option that has an effect only with some other choice.
struct ApplicableWhen {
  std::string option;            ///< e.g. "--sigma0"
  std::function<bool()> applies; ///< read after parsing
  std::string why;               ///< e.g. "CMA-ES only (--optimizer cmaes)"
};

/// Makes `app` refuse each rule's option (exit code 2, "OPTION: does not apply:
/// WHY") when it is given and does not apply; checked once parsing is done.
/// Every command's options that apply only with another one go through this
/// (one call per subcommand: it sets the subcommand's callback).
void RefuseWhereInapplicable(CLI::App& app, std::vector<ApplicableWhen> rules);

/// Adds `--seed N`: a whole number in [0, 2^64 - 1]. Anything else (a sign, a
/// fraction, a value past 2^64 - 1) is refused naming --seed and the range, where
/// CLI11's own conversion would wrap `-1` to 2^64 - 1.
CLI::Option* AddSeedOption(CLI::App& app, std::uint64_t& seed, const std::string& help);

/// The evaluator a command uses: the MPI job's where there is one, else `threads`.
inline ga::BatchEvaluator& Pick(ga::BatchEvaluator& threads, ga::BatchEvaluator* mpi) { return mpi ? *mpi : threads; }

/// Options of `formica evaluate`.
struct EvaluateOptions {
  std::string world;
  std::string params;
  int replicates = 30;
  /// --first-replicate: the index of the first replicate run, so that a long evaluation
  /// can be run in parts (replicates k..k+n-1 of one seed are those of a single run).
  std::int64_t first_replicate = 0;
  std::uint64_t seed = 1;
  int threads = 0;
  std::vector<std::string> sets;
  std::string out;
  std::string format = "text";
  bool mpi = false;
  double max_failed = 0;  ///< --max-failed
  std::string trace;      ///< --trace: a folder for the traces (app/trace_writer.h)
  /// --trace-replicates: which replicates to trace ("K", "K,L", "K-M"); empty: the first run.
  std::string trace_replicates;
  /// Given (by a program embedding formica): the genome to run, one value per parameter of
  /// the world's controller, in place of reading `params` (then only a label).
  std::optional<Genome> genome;
};

/// The replicates a --trace-replicates list names ("3", "0,2,5", "0-4", mixed), each in
/// [first, first + count); throws ConfigError("--trace-replicates", ...) otherwise.
std::vector<std::int64_t> ParseReplicateList(const std::string& list, std::int64_t first, std::int64_t count);

/// Adds the subcommand's options to `app`.
void AddEvaluateOptions(CLI::App& app, EvaluateOptions& o);

/// The rows of evaluations.csv (docs/results.md), column by column.
struct EvaluationTable {
  std::vector<std::uint64_t> replicate, layout_seed, behaviour_seed;
  std::vector<int> ok, collected;
  std::vector<std::string> metric_names;    ///< as the evaluations report them (MetricNames)
  std::vector<std::string> metric_columns;  ///< their column heads ("metric.NAME" where NAME is a fixed column's)
  std::vector<std::vector<double>> metrics;  ///< [metric][row]; NaN where a row has none (see has)
  std::vector<std::vector<bool>> has;       ///< [metric][row]: the row reports the metric
  std::vector<std::string> failure;
  /// evaluations.csv's text.
  std::string Csv() const;
};
/// The table of a batch of replicates first, first + 1, ... run with master seed `seed`.
EvaluationTable TabulateEvaluations(const std::vector<EvaluationResult>& results, std::uint64_t seed, std::uint64_t first);

/// What an evaluate run made, before its failure policy and summary.
struct EvaluateRun {
  WorldSpec world;
  Genome genome;
  std::vector<EvaluationResult> results;
  EvaluationTable table;
  double wall_s = 0;
};
/// formica evaluate but the summary: loads the world and parameters, runs the replicates,
/// writes --out's files and --trace's traces (a note on stderr per trace where o.format is
/// "text"). The failure policy is the caller's (RunEvaluate, the Python module).
EvaluateRun RunEvaluation(const EvaluateOptions& o, const Registry& registry, const std::vector<std::string>& argv,
                          ga::BatchEvaluator* mpi = nullptr);
int RunEvaluate(const EvaluateOptions& o, const Registry& registry, const std::vector<std::string>& argv,
                ga::BatchEvaluator* mpi = nullptr);

/// The loaded plug-ins as a checkpoint's identity holds them: "name hash" each, ';'-separated.
std::string PluginIdentity(const Registry& registry);

/// A script formica runs (its figures): DataDir()/scripts/NAME (core/data_dir.h).
std::string ScriptPath(const std::string& name);

/// Options of `formica view`.
struct ViewOptions {
  std::string trace;  ///< a trace folder
  std::string out;    ///< the page; empty: trace/view.html
};
void AddViewOptions(CLI::App& app, ViewOptions& o);
int RunView(const ViewOptions& o);
/// Base64 (RFC 4648, padded) of `n` bytes.
std::string Base64(const void* data, std::size_t n);

/// Options of `formica evolve`.
struct EvolveOptions {
  std::string world;
  int population = 100;
  int generations = 100;
  int evaluations = 8;
  std::string optimizer = "ga";
  std::uint64_t seed = 1;
  int threads = 0;
  std::vector<std::string> sets;
  double crossover_rate = 0.10;
  double mutation_rate = 0.10;
  double mutation_sd = 0.05;
  double sigma0 = 0.3;
  std::vector<std::string> initial;  ///< --initial: parameter files that start the first population
  std::string out;
  bool resume = false;
  bool mpi = false;
  double max_failed = 0;  ///< --max-failed
};

void AddEvolveOptions(CLI::App& app, EvolveOptions& o);

/// What an evolve run ended with.
struct EvolveOutcome {
  ga::GenerationRecord last;  ///< the last generation run (generation 0: the run was complete already)
  double wall_s = 0;          ///< of this call
};
/// formica evolve but the closing lines: runs (or resumes) the evolution and writes its
/// folder and manifest. `observer` (if given) is told of each generation in place of the
/// terminal's progress line, and may stop the run (ga::EvolutionObserver::StopRequested).
EvolveOutcome Evolve(const EvolveOptions& o, const Registry& registry, const std::vector<std::string>& argv,
                     ga::BatchEvaluator* mpi = nullptr, ga::EvolutionObserver* observer = nullptr);
int RunEvolve(const EvolveOptions& o, const Registry& registry, const std::vector<std::string>& argv,
              ga::BatchEvaluator* mpi = nullptr);

/// Options of `formica experiment`.
struct ExperimentOptions {
  std::string file;
  std::string out;
  int threads = 0;
  bool resume = false;
  bool quick = false;
  bool no_figures = false;
  bool mpi = false;
  double max_failed = 0;  ///< --max-failed
};

void AddExperimentOptions(CLI::App& app, ExperimentOptions& o);
int RunExperimentCommand(const ExperimentOptions& o, const Registry& registry, const std::vector<std::string>& argv,
                         ga::BatchEvaluator* mpi = nullptr);

/// Options of `formica compare`.
struct CompareOptions {
  std::vector<std::string> params;
  std::vector<std::string> worlds;
  int replicates = 30;
  std::uint64_t seed = 1;
  int threads = 0;
  std::vector<std::string> sets;
  std::string out;
  bool no_figures = false;
  bool mpi = false;
  double max_failed = 0;  ///< --max-failed
};

void AddCompareOptions(CLI::App& app, CompareOptions& o);
int RunCompare(const CompareOptions& o, const Registry& registry, const std::vector<std::string>& argv,
               ga::BatchEvaluator* mpi = nullptr);

/// Options of `formica calibrate`.
struct CalibrateOptions {
  std::string world;
  std::string params;
  std::string grid = "paper-grid";  ///< a shipped world by name (core/data_dir.h) or a path
  int replicates = 30;
  std::uint64_t seed = 1;
  int threads = 0;
  std::vector<std::string> sets;
  std::string out;
  bool mpi = false;
  double max_failed = 0;  ///< --max-failed
  std::string detection = "per-step";  ///< how d_e is found: per-step (fitted finds per step) | per-pass
  int grid_replicates = 200;           ///< grid evaluations per trial of the per-step fit
  std::string model = "sigma";         ///< sigma (a constant σ and d_e) | distance (the lab's lines)
  std::string emergent;                ///< --emergent FILE[#PARAMS/WORLD]: a measurement made before
};

void AddCalibrateOptions(CLI::App& app, CalibrateOptions& o);
int RunCalibrate(const CalibrateOptions& o, const Registry& registry, const std::vector<std::string>& argv,
                 ga::BatchEvaluator* mpi = nullptr);

/// Options of `formica render`.
struct RenderCommandOptions {
  std::string world;
  std::string params;
  std::uint64_t seed = 1;
  double duration_s = 30;
  double start_s = 0;  ///< a video shows [start_s, start_s + duration_s] of the run
  int fps = 30;
  std::string size;
  std::string camera = "overview";
  int pip = -1;
  int samples = 1;  // 4 smooths edges at about 3.5x the render time (llvmpipe)
  std::vector<std::string> sets;
  std::string out;
  /// --trails: seconds of each robot's true and estimated path drawn behind it (0: none);
  /// negative: the default (60 s in the overview, none in the other views).
  double trails_s = -1;
  bool hud = true;  ///< --hud / --no-hud: the clock and the collected count on the frame
};

void AddRenderOptions(CLI::App& app, RenderCommandOptions& o);
int RunRender(const RenderCommandOptions& o, const Registry& registry, const std::vector<std::string>& argv);

/// `formica validate PATH...`: reports every problem of each file, those of its plug-ins
/// (`plugin_problems`, from LoadCommandPlugins) first.
int RunValidate(const std::vector<std::string>& paths, const Registry& registry,
                const PluginProblems& plugin_problems = {});

/// `formica plugins`: lists the registered plug-ins with their keys and where
/// each came from (built-in, or the plug-in library's path), and the libraries loaded.
/// What `formica plugins` lists: the sections named (none: all) and, with `match`, only the
/// entries, parameters and keys whose names contain it (an entry whose id matches, whole).
struct PluginsFilter {
  std::vector<std::string> kinds;  ///< engines, controllers, layouts, libraries, keys
  std::string match;
  /// "text" (the list) or "markdown": the key reference, one table per section, as
  /// docs/world-keys.md holds it for formica's built-ins.
  std::string format = "text";
};
void AddPluginsOptions(CLI::App& app, PluginsFilter& filter);
int RunPlugins(const Registry& registry, const PluginsFilter& filter = {});

/// Adds `--plugin PATH` (repeatable): a plug-in library to load (core/plugin_loader.h).
void AddPluginOption(CLI::App& app, std::vector<std::string>& paths);

/// Loads every `--plugin` path, then every `plugins:` entry of `files` (world files,
/// or an experiment file's world), each path once, before any world is read.
/// Throws ConfigError naming the library and the reason; given `problems`, a file's
/// entry that cannot be loaded is recorded there under the file instead, and the others
/// are still loaded (validate lists them with the file's other problems).
void LoadCommandPlugins(const std::vector<std::string>& plugin_paths, const std::vector<std::string>& files,
                        Registry& registry, PluginProblems* problems = nullptr);

/// validate's default: each `plugins:` entry of `files` checked as a file (CheckPluginFile)
/// and not loaded, so none of its code runs; what is wrong, and what was left unloaded, by file.
PluginProblems CheckCommandPlugins(const std::vector<std::string>& files);

}  // namespace formica::app
