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

int main(int argc, char** argv) {
  using namespace formica;
  // The numbers formica writes are in the C locale, and stay so whatever a plug-in sets
  // (PinCLocale after loading them and after each evaluation of a plug-in controller).
  PinCLocale();
  const std::vector<std::string> args(argv, argv + argc);
  CLI::App app("formica: ant-inspired foraging swarms in a grid world and a physics world");
  // Every option's --help shows its default (subcommands take the defaults made before them).
  app.option_defaults()->always_capture_default();
  app.set_version_flag("--version", FormicaVersion());
  app.require_subcommand(1);

  app::EvaluateOptions eval;
  CLI::App* evaluate = app.add_subcommand("evaluate", "evaluate a parameter set on N layouts");
  app::AddEvaluateOptions(*evaluate, eval);

  app::EvolveOptions evo;
  CLI::App* evolve = app.add_subcommand("evolve", "evolve controller parameters (the study's GA or CMA-ES)");
  app::AddEvolveOptions(*evolve, evo);

  app::ExperimentOptions exp;
  CLI::App* experiment = app.add_subcommand("experiment", "run an experiment file: GA replicates per condition, "
                                            "re-evaluation, parameter swapping, tables, figures, report");
  app::AddExperimentOptions(*experiment, exp);

  app::CompareOptions cmp;
  CLI::App* compare = app.add_subcommand("compare", "evaluate parameter sets in several worlds on paired layouts "
                                         "(grid vs physics): tables, paired tests, emergent errors, figures");
  app::AddCompareOptions(*compare, cmp);

  app::CalibrateOptions cal;
  CLI::App* calibrate = app.add_subcommand("calibrate", "fit the grid's error model to a physics world's measured "
                                           "errors; write the calibrated grid world");
  app::AddCalibrateOptions(*calibrate, cal);

  app::RenderCommandOptions ren;
  CLI::App* render = app.add_subcommand("render", "a headless video (MP4) or still (PNG) of a physics-world run");
  app::AddRenderOptions(*render, ren);

  app::ViewOptions view_opts;
  CLI::App* view = app.add_subcommand("view", "write one self-contained HTML page that replays a trace "
                                      "(evaluate --trace) in a browser");
  app::AddViewOptions(*view, view_opts);

  std::vector<std::string> validate_paths;
  CLI::App* validate = app.add_subcommand("validate", "check world, parameter or experiment files; list every problem "
                                          "(a world's plugins: libraries are checked as files, not loaded, unless "
                                          "--load-plugins: then their code runs, so name only worlds you trust)");
  validate->add_option("paths", validate_paths, "files to check")->required();
  bool validate_load_plugins = false;
  validate->add_flag("--load-plugins", validate_load_plugins,
                     "load the worlds' plugins: libraries (their code runs) and check what they register too; "
                     "without it each entry is checked as a file (exists, an ELF library of at most 1 GiB) and not loaded");

  CLI::App* plugins = app.add_subcommand("plugins", "list plug-ins with their keys, units and defaults, "
                                         "and where each came from");
  app::PluginsFilter plugins_filter;
  app::AddPluginsOptions(*plugins, plugins_filter);

  // `--plugin PATH` (repeatable) on every command: plug-in libraries loaded before
  // any world is read, with those the command's world files name under `plugins:`.
  std::vector<std::string> plugin_paths;
  for (CLI::App* sub : {evaluate, evolve, experiment, compare, calibrate, render, validate, plugins}) {
    app::AddPluginOption(*sub, plugin_paths);
  }

  // The first word that is not an option names the command: say so when it names none
  // (CLI11 would only say that a subcommand is required).
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') continue;
    std::string known;
    bool found = false;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      known += (known.empty() ? "" : ", ") + sub->get_name();
      found = found || sub->get_name() == word;
    }
    if (!found) {
      std::cerr << "formica: unknown command '" << word << "' (known: " << known << ")\n";
      return 2;
    }
    break;
  }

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
    // Shipped worlds and parameter files by name (`--world iant`, `--params example`):
    // core/data_dir.h. A path is left as it is.
    {
      auto world = [](std::string& s, const char* option) { s = ResolveWorldArgument(s, option); };
      auto params = [](std::string& s, const char* option) { s = ResolveParamsArgument(s, option); };
      if (*evaluate) world(eval.world, "--world"), params(eval.params, "--params");
      if (*evolve) {
        world(evo.world, "--world");
        for (std::string& p : evo.initial) params(p, "--initial");
      }
      if (*render) world(ren.world, "--world"), params(ren.params, "--params");
      if (*compare) {
        for (std::string& w : cmp.worlds) world(w, "--worlds");
        for (std::string& p : cmp.params) params(p, "--params");
      }
      if (*calibrate) {
        if (!cal.world.empty()) world(cal.world, "--world");
        if (!cal.params.empty()) params(cal.params, "--params");
        world(cal.grid, "--grid");
      }
    }
    Registry registry = BuiltinRegistry();
    // The files whose `plugins:` the command loads (an experiment file's world too).
    std::vector<std::string> files;
    if (*evaluate) files = {eval.world};
    if (*evolve) files = {evo.world};
    if (*render) files = {ren.world};
    if (*experiment) files = {exp.file};
    if (*compare) files = cmp.worlds;
    if (*calibrate) files = cal.world.empty() ? std::vector<std::string>{cal.grid} : std::vector<std::string>{cal.world, cal.grid};
    if (*validate) files = validate_paths;
    app::PluginProblems plugin_problems;
    const auto load_plugins = [&] {
      // stdout is formica's alone from here (`--format json` must parse): app::Out() keeps
      // it, and std::cout, printf and descriptor 1 go to stderr (app/output.h).
      app::KeepStdoutForFormica();
      // validate checks a world's plug-in entries as files and loads them only when asked
      // (--load-plugins), listing their problems with the file's others; the other
      // commands load them and stop at the first problem.
      if (*validate && !validate_load_plugins) {
        app::LoadCommandPlugins(plugin_paths, {}, registry);
        plugin_problems = app::CheckCommandPlugins(files);
      } else {
        app::LoadCommandPlugins(plugin_paths, files, registry, *validate ? &plugin_problems : nullptr);
      }
      PinCLocale();
      InstallPluginCrashReport(registry);
      RecordPluginsInManifests(registry.plugins());
    };
    if (eval.mpi || evo.mpi || exp.mpi || cmp.mpi || cal.mpi) {
      session.emplace();
      if (session->rank() != 0) {
        // Every rank has the same command line, so loads the same plug-ins; one
        // that cannot refuses the worlds rank 0 sends (naming its rank) rather
        // than leave the job alone.
        std::string plugin_error;
        try {
          load_plugins();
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
    load_plugins();
    ga::BatchEvaluator* mpi = farm ? &*farm : nullptr;
    if (*evaluate) return app::RunEvaluate(eval, registry, args, mpi);
    if (*evolve) return app::RunEvolve(evo, registry, args, mpi);
    if (*experiment) return app::RunExperimentCommand(exp, registry, args, mpi);
    if (*compare) return app::RunCompare(cmp, registry, args, mpi);
    if (*calibrate) return app::RunCalibrate(cal, registry, args, mpi);
    if (*render) return app::RunRender(ren, registry, args);
    if (*validate) return app::RunValidate(validate_paths, registry, plugin_problems);
    if (*view) return app::RunView(view_opts);
    if (*plugins) return app::RunPlugins(registry, plugins_filter);
  } catch (const ConfigError& e) {  // one problem or several (ConfigErrors)
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "formica: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
