// The `formica` command line.
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>

#include "app/builtins.h"
#include "app/commands.h"
#include "app/manifest.h"
#include "app/output.h"
#include "core/data_dir.h"
#include "core/error.h"
#include "core/io.h"
#include "core/plugin_loader.h"
#include "ga/mpi_evaluator.h"

namespace {

using namespace formica;

// Every command's options, filled by the parse.
struct Commands {
  app::EvaluateOptions eval;
  app::EvolveOptions evo;
  app::ExperimentOptions exp;
  app::CompareOptions cmp;
  app::CalibrateOptions cal;
  app::RenderCommandOptions ren;
  app::ViewOptions view_opts;
  std::vector<std::string> validate_paths;
  bool validate_load_plugins = false;
  app::PluginsFilter plugins_filter;
  std::vector<std::string> plugin_paths;
  CLI::App *evaluate = nullptr, *evolve = nullptr, *experiment = nullptr, *compare = nullptr, *calibrate = nullptr,
           *render = nullptr, *view = nullptr, *validate = nullptr, *plugins = nullptr;
};

// The subcommands and their options.
void DeclareCommands(CLI::App& app, Commands& c) {
  c.evaluate = app.add_subcommand("evaluate", "evaluate a parameter set on N layouts");
  app::AddEvaluateOptions(*c.evaluate, c.eval);
  c.evolve = app.add_subcommand("evolve", "evolve controller parameters (the study's GA or CMA-ES)");
  app::AddEvolveOptions(*c.evolve, c.evo);
  c.experiment = app.add_subcommand("experiment", "run an experiment file: GA replicates per condition, "
                                    "re-evaluation, parameter swapping, tables, figures, report");
  app::AddExperimentOptions(*c.experiment, c.exp);
  c.compare = app.add_subcommand("compare", "evaluate parameter sets in several worlds on paired layouts "
                                 "(grid vs physics): tables, paired tests, emergent errors, figures");
  app::AddCompareOptions(*c.compare, c.cmp);
  c.calibrate = app.add_subcommand("calibrate", "fit the grid's error model to a physics world's measured "
                                   "errors; write the calibrated grid world");
  app::AddCalibrateOptions(*c.calibrate, c.cal);
  c.render = app.add_subcommand("render", "a headless video (MP4) or still (PNG) of a physics-world run");
  app::AddRenderOptions(*c.render, c.ren);
  c.view = app.add_subcommand("view", "write one self-contained HTML page that replays a trace "
                              "(evaluate --trace) in a browser");
  app::AddViewOptions(*c.view, c.view_opts);
  c.validate = app.add_subcommand("validate", "check world, parameter or experiment files; list every problem "
                                  "(a world's plugins: libraries are checked as files, not loaded, unless "
                                  "--load-plugins: then their code runs, so name only worlds you trust)");
  c.validate->add_option("paths", c.validate_paths, "files to check")->required();
  c.validate->add_flag("--load-plugins", c.validate_load_plugins,
                       "load the worlds' plugins: libraries (their code runs) and check what they register too; "
                       "without it each entry is checked as a file (exists, an ELF library of at most 1 GiB) and not loaded");
  c.plugins = app.add_subcommand("plugins", "list plug-ins with their keys, units and defaults, "
                                 "and where each came from");
  app::AddPluginsOptions(*c.plugins, c.plugins_filter);
  // `--plugin PATH` (repeatable) on every command: plug-in libraries loaded before
  // any world is read, with those the command's world files name under `plugins:`.
  for (CLI::App* sub : {c.evaluate, c.evolve, c.experiment, c.compare, c.calibrate, c.render, c.validate, c.plugins}) {
    app::AddPluginOption(*sub, c.plugin_paths);
  }
}

// The first word that is not an option names the command: say so when it names none
// (CLI11 would only say that a subcommand is required). False when it names none.
bool NamesACommand(CLI::App& app, int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') continue;
    std::string known;
    bool found = false;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      known += (known.empty() ? "" : ", ") + sub->get_name();
      found = found || sub->get_name() == word;
    }
    if (!found) std::cerr << "formica: unknown command '" << word << "' (known: " << known << ")\n";
    return found;
  }
  return true;
}

// Shipped worlds and parameter files by name (`--world iant`, `--params example`):
// core/data_dir.h. A path is left as it is.
void ResolveShippedNames(Commands& c) {
  auto world = [](std::string& s, const char* option) { s = ResolveWorldArgument(s, option); };
  auto params = [](std::string& s, const char* option) { s = ResolveParamsArgument(s, option); };
  if (*c.evaluate) world(c.eval.world, "--world"), params(c.eval.params, "--params");
  if (*c.evolve) {
    world(c.evo.world, "--world");
    for (std::string& p : c.evo.initial) params(p, "--initial");
  }
  if (*c.render) world(c.ren.world, "--world"), params(c.ren.params, "--params");
  if (*c.compare) {
    for (std::string& w : c.cmp.worlds) world(w, "--worlds");
    for (std::string& p : c.cmp.params) params(p, "--params");
  }
  if (*c.calibrate) {
    if (!c.cal.world.empty()) world(c.cal.world, "--world");
    if (!c.cal.params.empty()) params(c.cal.params, "--params");
    world(c.cal.grid, "--grid");
  }
}

// The files whose `plugins:` the command loads (an experiment file's world too).
std::vector<std::string> PluginFiles(const Commands& c) {
  if (*c.evaluate) return {c.eval.world};
  if (*c.evolve) return {c.evo.world};
  if (*c.render) return {c.ren.world};
  if (*c.experiment) return {c.exp.file};
  if (*c.compare) return c.cmp.worlds;
  if (*c.calibrate) return c.cal.world.empty() ? std::vector<std::string>{c.cal.grid} : std::vector<std::string>{c.cal.world, c.cal.grid};
  if (*c.validate) return c.validate_paths;
  return {};
}

// Loads the command's plug-ins into `registry`.
void LoadPlugins(const Commands& c, Registry& registry, app::PluginProblems& plugin_problems) {
  const std::vector<std::string> files = PluginFiles(c);
  // stdout is formica's alone from here (`--format json` must parse): app::Out() keeps
  // it, and std::cout, printf and descriptor 1 go to stderr (app/output.h).
  app::KeepStdoutForFormica();
  // validate checks a world's plug-in entries as files and loads them only when asked
  // (--load-plugins), listing their problems with the file's others; the other
  // commands load them and stop at the first problem.
  if (*c.validate && !c.validate_load_plugins) {
    app::LoadCommandPlugins(c.plugin_paths, {}, registry);
    plugin_problems = app::CheckCommandPlugins(files);
  } else {
    app::LoadCommandPlugins(c.plugin_paths, files, registry, *c.validate ? &plugin_problems : nullptr);
  }
  PinCLocale();
  InstallPluginCrashReport(registry);
  RecordPluginsInManifests(registry.plugins());
}

// Runs the command that was given.
int RunCommand(const Commands& c, const Registry& registry, const std::vector<std::string>& args,
               ga::BatchEvaluator* mpi, const app::PluginProblems& plugin_problems) {
  if (*c.evaluate) return app::RunEvaluate(c.eval, registry, args, mpi);
  if (*c.evolve) return app::RunEvolve(c.evo, registry, args, mpi);
  if (*c.experiment) return app::RunExperimentCommand(c.exp, registry, args, mpi);
  if (*c.compare) return app::RunCompare(c.cmp, registry, args, mpi);
  if (*c.calibrate) return app::RunCalibrate(c.cal, registry, args, mpi);
  if (*c.render) return app::RunRender(c.ren, registry, args);
  if (*c.validate) return app::RunValidate(c.validate_paths, registry, plugin_problems);
  if (*c.view) return app::RunView(c.view_opts);
  if (*c.plugins) return app::RunPlugins(registry, c.plugins_filter);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // The numbers formica writes are in the C locale, and stay so whatever a plug-in sets
  // (PinCLocale after loading them and after each evaluation of a plug-in controller).
  PinCLocale();
  const std::vector<std::string> args(argv, argv + argc);
  CLI::App app("formica: ant-inspired foraging swarms in a grid world and a physics world");
  // Every option's --help shows its default (subcommands take the defaults made before them).
  app.option_defaults()->always_capture_default();
  app.set_version_flag("--version", FormicaVersion());
  app.require_subcommand(1);
  Commands c;
  DeclareCommands(app, c);
  if (!NamesACommand(app, argc, argv)) return 2;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;  // a bad command line is bad input
  }

  // Under --mpi every rank gets here with the same command line: rank 0 runs
  // the command on the job's evaluator, the others evaluate what it sends.
  // (Declared before the try: the evaluator tells the workers to stop, then
  // the session ends MPI, whichever way the command ends.)
  std::optional<ga::MpiSession> session;
  std::optional<ga::MpiEvaluator> farm;
  try {
    ResolveShippedNames(c);
    Registry registry = BuiltinRegistry();
    app::PluginProblems plugin_problems;
    if (c.eval.mpi || c.evo.mpi || c.exp.mpi || c.cmp.mpi || c.cal.mpi) {
      session.emplace();
      if (session->rank() != 0) {
        // Every rank has the same command line, so loads the same plug-ins; one
        // that cannot refuses the worlds rank 0 sends (naming its rank) rather
        // than leave the job alone.
        std::string plugin_error;
        try {
          LoadPlugins(c, registry, plugin_problems);
        } catch (const std::exception& e) {
          plugin_error = e.what();
        }
        try {
          ga::RunMpiWorker(registry, plugin_error);
        } catch (const std::exception& e) {
          // Out of step with rank 0: end the whole job rather than leave it waiting.
          std::cerr << "formica: rank " << session->rank() << ": " << e.what() << "; ending the MPI job\n";
          session->Abort(1);
        }
        return 0;
      }
      farm.emplace(*session);
    }
    LoadPlugins(c, registry, plugin_problems);
    return RunCommand(c, registry, args, farm ? &*farm : nullptr, plugin_problems);
  } catch (const ConfigError& e) {  // one problem or several (ConfigErrors)
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "formica: error: " << e.what() << "\n";
    return 1;
  }
}
