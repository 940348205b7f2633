#include <iostream>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/manifest.h"
#include "app/output.h"
#include "core/config.h"
#include "core/io.h"
#include "experiments/runner.h"


namespace formica::app {

void AddExperimentOptions(CLI::App& app, ExperimentOptions& o) {
  app.add_option("file", o.file, "experiment file (YAML)")->required();
  app.add_option("--out", o.out, "output folder")->required();
  AddParallelOptions(app, o.threads, o.mpi);
  app.add_flag("--resume", o.resume, "continue the experiment in --out");
  app.add_flag("--quick", o.quick, "use the file's quick: budget (the whole pipeline in minutes)");
  app.add_flag("--no-figures", o.no_figures, "write tables only (no matplotlib needed)");
  AddFailureOption(app, o.max_failed);
}

int RunExperimentCommand(const ExperimentOptions& o, const Registry& registry, const std::vector<std::string>& argv,
                         ga::BatchEvaluator* mpi) {
  PrepareOut(o.out, OutKind::kFolder, "experiment");
  const experiments::ExperimentSpec spec = experiments::LoadExperiment(o.file, o.quick, registry);
  // --quick applies only to a file with a quick: budget.
  if (o.quick && !ConfigNode::LoadFile(o.file).Has("quick")) {
    throw ConfigError("--quick", "", "does not apply: " + o.file + " has no quick: section");
  }
  experiments::RunOptions ro;
  ro.out = o.out;
  ro.plugins = PluginIdentity(registry);
  ro.threads = o.threads;
  ro.evaluator = mpi;
  ro.resume = o.resume;
  ro.failures.max_failed = o.max_failed;
  if (!o.no_figures) ro.plot_script = ScriptPath("plot_experiment.py");
  const auto t0 = std::chrono::steady_clock::now();
  experiments::RunExperiment(spec, ro, Out());
  nlohmann::json extra;
  extra["subcommand"] = "experiment";
  extra["quick"] = o.quick;
  extra["resumed"] = o.resume;
  extra["wall_s_this_invocation"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  WriteFileAtomic(o.out + "/manifest.json",
                  MakeManifest(argv, spec.seed, {{"experiment", o.file}, {"world", spec.world_file}}, extra).dump(2) + "\n");
  return 0;
}

}  // namespace formica::app
