// Plug-in libraries loaded at run time (issue 19): `--plugin PATH` and a world
// file's `plugins:`, `formica plugins`, and every bad plug-in refused with exit
// code 2 and a message naming the file and the reason, before anything runs.
// The libraries are the variants of test_plugin.cc (tests/CMakeLists.txt).
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/cli_support.h"

namespace {
namespace fs = std::filesystem;
using formica::testing::Outcome;
using formica::testing::RunFormica;
using formica::testing::Scratch;
using formica::testing::Slurp;
using formica::testing::Write;

std::string Lib(const std::string& variant) {
  return std::string(FORMICA_TEST_PLUGIN_DIR) + "/libformica_test_plugin_" + variant + ".so";
}
std::string Canonical(const std::string& p) { return fs::canonical(p).string(); }


// A small grid world run by `controller`, `extra` lines first (e.g. plugins:).
std::string World(const std::string& controller, const std::string& extra = "") {
  return extra + "engine: grid\narena: {cells: 30, size_m: 3.0}\nnest: {cell: [15, 15]}\nrobots: {count: 2, controller: " +
         controller + "}\nlayout: {type: random, singles: 20}\nevaluation: {ticks: 400}\n";
}

// `formica evaluate` of the test controller in `world`, with `more` options.
Outcome Evaluate(const fs::path& dir, const fs::path& world, const std::string& more) {
  const fs::path params = Write(dir, "params.yaml", "turn: 0.3\n");
  return RunFormica("evaluate --world " + world.string() + " --params " + params.string() +
                        " --replicates 2 --threads 1 " + more,
                    dir);
}

void ExpectRefused(const Outcome& o, const std::vector<std::string>& parts) {
  EXPECT_EQ(o.code, 2) << o.err;
  for (const std::string& p : parts) EXPECT_NE(o.err.find(p), std::string::npos) << "want '" << p << "' in: " << o.err;
}

// Tests that a good plug-in's controller is evaluated through --plugin (exit 0,
// an evaluations table), and that the same library named twice loads once.
TEST(PluginLoadingTest, GoodPluginThroughOption) {
  const fs::path dir = Scratch("plugin_loading");
  const fs::path world = Write(dir, "world.yaml", World("test.straight"));
  const Outcome o = Evaluate(dir, world, "--plugin " + Lib("good") + " --plugin " + Lib("good") + " --out " +
                                             (dir / "out").string());
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(formica::testing::Lines(dir / "out" / "evaluations.csv"), 3) << o.err;
  // The controller's metrics named as fixed columns are written apart from them, and a
  // name with a comma is quoted (issue 33, class 11): every header cell is distinct.
  const std::string header = formica::testing::LinesOf(formica::testing::Slurp(dir / "out" / "evaluations.csv")).front();
  EXPECT_NE(header.find(",collected,"), std::string::npos) << header;
  EXPECT_NE(header.find(",metric.collected,"), std::string::npos) << header;
  EXPECT_NE(header.find(",metric.failure,"), std::string::npos) << header;
  EXPECT_NE(header.find(",\"steps, turned\","), std::string::npos) << header;
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (const char c : header) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) cells.emplace_back();
    else cells.back() += c;
  }
  EXPECT_EQ(std::set<std::string>(cells.begin(), cells.end()).size(), cells.size()) << header;
  // The manifest names the library loaded, with its hash.
  const std::string manifest = Slurp(dir / "out" / "manifest.json");
  const std::string path = "\"path\": \"" + Canonical(Lib("good")) + "\"";
  EXPECT_NE(manifest.find(path), std::string::npos) << manifest;
  EXPECT_EQ(manifest.find(path), manifest.rfind(path)) << "loaded once: " << manifest;
}

// Tests that a world file's plugins: loads a library relative to the world
// file (no --plugin), also when --plugin names the same library.
TEST(PluginLoadingTest, GoodPluginThroughWorldKey) {
  const fs::path dir = Scratch("plugin_loading");
  fs::create_directories(dir / "lib");
  fs::copy_file(Lib("good"), dir / "lib" / "libgood.so");
  const fs::path world = Write(dir, "worlds/world.yaml", World("test.straight", "plugins: [../lib/libgood.so]\n"));
  EXPECT_EQ(Evaluate(dir, world, "").code, 0) << Slurp(dir / "stderr.txt");
  EXPECT_EQ(Evaluate(dir, world, "--plugin " + (dir / "lib" / "libgood.so").string()).code, 0)
      << Slurp(dir / "stderr.txt");
  // validate checks them as files without loading them, and loads them when asked.
  const Outcome v = RunFormica("validate " + world.string(), dir);
  EXPECT_EQ(v.code, 0) << v.err;
  EXPECT_NE(v.out.find("its plug-ins were checked as files, not loaded, so what they register was not checked "
                       "(robots.controller 'test.straight')"),
            std::string::npos)
      << v.out;
  const Outcome loaded = RunFormica("validate --load-plugins " + world.string(), dir);
  EXPECT_EQ(loaded.code, 0) << loaded.err;
  EXPECT_EQ(loaded.out.find("not loaded"), std::string::npos) << loaded.out;
}

// Tests that validate runs no plug-in code unless asked (issue 33, class 14): a world naming a
// library that talks when it registers is checked silently, and with --load-plugins the
// library runs; a parameter file's plugins: key (a key it may not have) is never loaded from.
TEST(PluginLoadingTest, ValidateRunsNoPluginCodeUnlessAsked) {
  const fs::path dir = Scratch("plugin_loading");
  const fs::path world = Write(dir, "world.yaml", World("test.straight", "plugins: [" + Lib("prints") + "]\n"));
  const Outcome quiet = RunFormica("validate " + world.string(), dir);
  EXPECT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ((quiet.out + quiet.err).find("the plug-in registers"), std::string::npos) << quiet.out << quiet.err;
  const Outcome loud = RunFormica("validate --load-plugins " + world.string(), dir);
  EXPECT_EQ(loud.code, 0) << loud.err;
  EXPECT_NE((loud.out + loud.err).find("the plug-in registers"), std::string::npos) << loud.out << loud.err;
  const fs::path params = Write(dir, "params.yaml", "controller: formica.random_walk\nsearch_give_up: 0.01\n"
                                                    "turn_sigma: 0.3\nplugins: [" + Lib("prints") + "]\n");
  for (const char* flag : {"", "--load-plugins "}) {
    const Outcome p = RunFormica(std::string("validate ") + flag + params.string(), dir);
    EXPECT_EQ(p.code, 2) << p.err;
    EXPECT_NE(p.err.find("plugins"), std::string::npos) << p.err;
    EXPECT_EQ((p.out + p.err).find("the plug-in registers"), std::string::npos) << p.out << p.err;
  }
  // A library that is no library is refused as a file, unloaded.
  const fs::path text = Write(dir, "libtext.so", "not a library\n");
  const fs::path bad = Write(dir, "bad.yaml", World("formica.random_walk", "plugins: [libtext.so]\n"));
  ExpectRefused(RunFormica("validate " + bad.string(), dir), {"bad.yaml:1: plugins: plug-in", "not an ELF file"});
}

// Tests that `formica plugins --plugin good.so` lists the plug-in's controller
// with the library's path, and the built-in ones as built-in.
TEST(PluginLoadingTest, PluginsListsWhereEachCameFrom) {
  const fs::path dir = Scratch("plugin_loading");
  const Outcome o = RunFormica("plugins --plugin " + Lib("good"), dir);
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string path = Canonical(Lib("good"));
  EXPECT_NE(o.out.find("  test.straight (" + path + "): "), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("  formica.cpfa (built-in): "), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("  grid (built-in): "), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("  test: " + path + " (fnv1a "), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("    turn [t], rad per search step"), std::string::npos) << o.out;
}

// Tests each bad plug-in: exit 2, a message naming the file and the reason, and
// nothing run (no --out folder made).
TEST(PluginLoadingTest, BadPluginsAreRefused) {
  const fs::path dir = Scratch("plugin_loading");
  const fs::path world = Write(dir, "world.yaml", World("formica.random_walk"));
  const fs::path text = Write(dir, "libtext.so", "this is not a shared library\n");
  fs::create_directories(dir / "libdir.so");
  struct Case {
    std::string lib;
    std::vector<std::string> want;
  };
  const std::vector<Case> cases = {
      {(dir / "libmissing.so").string(), {"libmissing.so: plug-in not found: no such file"}},
      {(dir / "libdir.so").string(), {"libdir.so: plug-in is not a regular file"}},
      {text.string(), {"libtext.so: not a loadable shared library: ", "libtext.so"}},
      {Lib("no_entry"), {Lib("no_entry") + ": no entry point formica_plugin_entry"}},
      {Lib("api_next"), {Lib("api_next") + ": built against plug-in API version 5, this formica has version 4"}},
      {Lib("duplicate_id"), {Lib("duplicate_id") + ": controller id 'formica.cpfa' is already registered (by built-in)"}},
      {Lib("throws"), {Lib("throws") + ": its registration threw: the test plug-in refuses to register"}},
      {Lib("empty_name"),
       {Lib("empty_name") + ": controller 'test.straight': invalid parameter declarations: parameter 2: empty name"}},
      {Lib("duplicate_param"),
       {Lib("duplicate_param") + ": controller 'test.straight': invalid parameter declarations: parameter 2 'turn': "
                                 "declared twice"}},
      {Lib("nonfinite_range"),
       {Lib("nonfinite_range") + ": controller 'test.straight': invalid parameter declarations: parameter 2 'reach': "
                                 "initial range U(0, ",
        "is not finite"}},
      {Lib("bad_setting"),
       {Lib("bad_setting") + ": controller 'test.straight': invalid setting declarations: setting 1 ('reach'): "
                             "the default '5' is not a valid number"}},
  };
  for (const Case& c : cases) {
    const fs::path out = dir / "out";
    ExpectRefused(Evaluate(dir, world, "--plugin " + c.lib + " --out " + out.string()), c.want);
    EXPECT_FALSE(fs::exists(out)) << c.lib;
  }
  // Every command takes --plugin and loads it before anything else.
  const fs::path params = Write(dir, "params.yaml", "turn: 0.3\n");
  const std::string w = world.string(), p = params.string(), out = " --out " + (dir / "never").string();
  for (const std::string& cmd :
       std::vector<std::string>{"plugins", "validate " + w, "evolve --world " + w + out, "experiment " + w + out,
                                "compare --worlds " + w + "," + w + " --params " + p + out,
                                "calibrate --world " + w + " --params " + p + out,
                                "render --world " + w + " --params " + p + out + "/x.png"}) {
    ExpectRefused(RunFormica(cmd + " --plugin " + cases.front().lib, dir), cases.front().want);
    EXPECT_FALSE(fs::exists(dir / "never")) << cmd;
  }
}

// Tests that a file the process cannot read is refused as unreadable (as root
// every file is readable: then it is skipped).
TEST(PluginLoadingTest, UnreadablePluginIsRefused) {
  if (geteuid() == 0) GTEST_SKIP() << "running as root: every file is readable";
  const fs::path dir = Scratch("plugin_loading");
  fs::copy_file(Lib("good"), dir / "libsecret.so");
  chmod((dir / "libsecret.so").c_str(), 0);
  ExpectRefused(RunFormica("plugins --plugin " + (dir / "libsecret.so").string(), dir),
                {"libsecret.so: cannot read the plug-in: "});
}

// Tests that a world's plugins: entry that does not exist is refused at its
// file:line, and that plugins: cannot be given with --set.
TEST(PluginLoadingTest, WorldPluginEntriesAreChecked) {
  const fs::path dir = Scratch("plugin_loading");
  const fs::path world = Write(dir, "world.yaml", World("test.straight", "plugins:\n  - libnothere.so\n"));
  ExpectRefused(Evaluate(dir, world, ""),
                {"world.yaml:2: plugins: plug-in " + (dir / "libnothere.so").string(), "no such file"});
  ExpectRefused(RunFormica("validate " + world.string(), dir), {"world.yaml:2: plugins: "});
  // validate lists the world's other problems after a plug-in it cannot load (issue 33,
  // class 15), and goes on to the next file.
  std::string text = World("test.straight", "plugins:\n  - libnothere.so\n");
  text.replace(text.find("count: 2"), 8, "count: -1");
  const fs::path both = Write(dir, "both.yaml", text);
  const fs::path good = Write(dir, "good.yaml", World("formica.random_walk"));
  const Outcome v = RunFormica("validate " + both.string() + " " + good.string(), dir);
  ExpectRefused(v, {"both.yaml:2: plugins: plug-in " + (dir / "libnothere.so").string(), "robots.count",
                    "unknown controller 'test.straight'"});
  EXPECT_NE(v.out.find(good.string() + ": ok"), std::string::npos) << v.out;
  const fs::path plain = Write(dir, "plain.yaml", World("formica.random_walk"));
  ExpectRefused(Evaluate(dir, plain, "--set plugins=[" + Lib("good") + "]"),
                {"--set plugins=", "cannot be set with --set", "--plugin"});
}

// Tests that the look for `plugins:` follows an experiment file's world once: two
// experiment files naming each other are refused as bad input, not followed for ever.
TEST(PluginLoadingTest, ExperimentFilesNamingEachOtherAreRefused) {
  const fs::path dir = Scratch("plugin_loading");
  const fs::path a = Write(dir, "a.yaml", "name: a\nworld: b.yaml\nconditions:\n  - name: x\n");
  Write(dir, "b.yaml", "name: b\nworld: a.yaml\nconditions:\n  - name: x\n");
  const Outcome o = RunFormica("experiment " + a.string() + " --out " + (dir / "out").string(), dir);
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// Tests that an exception escaping a plug-in controller fails the evaluation
// with a message naming the controller and the library (exit 1: no failures allowed).
TEST(PluginLoadingTest, ControllerExceptionNamesThePlugin) {
  const fs::path dir = Scratch("plugin_loading");
  const fs::path world = Write(dir, "world.yaml", World("test.eval_throws"));
  const Outcome o = Evaluate(dir, world, "--plugin " + Lib("eval_throws"));
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_NE(o.err.find("controller 'test.eval_throws' (plug-in " + Canonical(Lib("eval_throws")) +
                       "): the evaluation threw: the test controller's search step failed"),
            std::string::npos)
      << o.err;
}

// What a plug-in returns is not trusted (issue 33, class 2 and 3): a controller that
// throws an int, makes no team or sends robots to NaN fails the evaluation naming it (exit 1
// with no failures allowed); a layout whose cells are off the lattice, doubled or fewer than
// it declares ends the run naming the layout and the fault (exit 1), never a write out of
// bounds.
TEST(PluginLoadingTest, WhatAPluginReturnsIsChecked) {
  const fs::path dir = Scratch("plugin_loading");
  struct Case {
    std::string controller, lib, message;
  };
  for (const Case& c : {Case{"test.throws_int", "throws_int", "the evaluation threw something that is not a std::exception"},
                        Case{"test.null_team", "null_team", "controller 'test.null_team' made no team (MakeTeam returned null)"},
                        Case{"test.nan_target", "nan_target", "controller 'test.nan_target' sent robot 0 to a point that is not finite"}}) {
    SCOPED_TRACE(c.controller);
    const fs::path world = Write(dir, "world.yaml", World(c.controller));
    const Outcome o = Evaluate(dir, world, "--plugin " + Lib(c.lib));
    EXPECT_EQ(o.code, 1) << o.err;
    EXPECT_NE(o.err.find(c.message), std::string::npos) << o.err;
  }
  for (const auto& [fault, message] : {std::pair<std::string, std::string>{"off", "returned cell (35, 0) off the lattice"},
                                       {"twice", "returned cell (0, 0) twice"},
                                       {"count", "returned 9 cells (30x30 lattice, 10 resources declared)"}}) {
    SCOPED_TRACE(fault);
    std::string text = World("test.straight");
    const std::string from = "layout: {type: random, singles: 20}";
    text.replace(text.find(from), from.size(), "layout: {type: test.bad_layout, fault: " + fault + "}");
    const fs::path world = Write(dir, "world.yaml", text);
    const Outcome o = Evaluate(dir, world, "--plugin " + Lib("bad_layout"));
    EXPECT_EQ(o.code, 1) << o.err;
    EXPECT_NE(o.err.find("layout 'test.bad_layout' " + message), std::string::npos) << o.err;
  }
}

// stdout is formica's whatever a plug-in prints (issue 33, class 16): --format json still
// parses, and the plug-in's words go to stderr.
TEST(PluginLoadingTest, APluginPrintingLeavesStdoutToFormica) {
  const fs::path dir = Scratch("plugin_loading");
  const fs::path world = Write(dir, "world.yaml", World("test.straight"));
  const Outcome o = Evaluate(dir, world, "--plugin " + Lib("prints") + " --format json");
  ASSERT_EQ(o.code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);  // throws if anything else is there
  EXPECT_EQ(j["n"], 2);
  for (const char* said : {"the plug-in registers, on stdout", "the plug-in makes a team, on stdout",
                           "the plug-in's search step talks on stdout"}) {
    EXPECT_NE(o.err.find(said), std::string::npos) << said << " in: " << o.err;
  }
}

// The files formica writes are in the C locale whatever a plug-in sets (issue 33, class
// 12): a plug-in that sets a grouping locale when it registers and at every team changes
// no byte of evaluate's table nor of an evolve run, which resumes.
TEST(PluginLoadingTest, APluginsLocaleChangesNoFile) {
  const fs::path dir = Scratch("plugin_loading");
  const fs::path world = Write(dir, "world.yaml", World("test.straight"));
  for (const char* lib : {"good", "locale"}) {
    SCOPED_TRACE(lib);
    const fs::path out = dir / lib;
    ASSERT_EQ(Evaluate(dir, world, "--plugin " + Lib(lib) + " --seed 12345678901 --out " + (out / "ev").string()).code, 0);
    const Outcome e = RunFormica("evolve --plugin " + Lib(lib) + " --world " + world.string() +
                                     " --population 6 --generations 2 --evaluations 2 --threads 1 --out " + (out / "evo").string(),
                                 dir);
    ASSERT_EQ(e.code, 0) << e.err;
    // Every other writer too: compare's tables and a trace's tables.
    const Outcome c = RunFormica("compare --plugin " + Lib(lib) + " --params " + (dir / "params.yaml").string() +
                                     " --worlds " + world.string() + "," + world.string() +
                                     " --replicates 3 --threads 1 --no-figures --out " + (out / "cmp").string(),
                                 dir);
    ASSERT_EQ(c.code, 0) << c.err;
    ASSERT_EQ(Evaluate(dir, world, "--plugin " + Lib(lib) + " --trace " + (out / "tr").string()).code, 0);
  }
  for (const char* f : {"cmp/results.csv", "cmp/summary.csv", "cmp/paired.csv", "cmp/emergent.json",
                        "tr/replicate-0/robots.csv.gz", "tr/replicate-0/events.csv.gz", "tr/replicate-0/tags.csv"}) {
    EXPECT_EQ(Slurp(dir / "good" / f), Slurp(dir / "locale" / f)) << f;
  }
  EXPECT_EQ(Slurp(dir / "good" / "ev" / "evaluations.csv"), Slurp(dir / "locale" / "ev" / "evaluations.csv"));
  EXPECT_EQ(Slurp(dir / "good" / "evo" / "generations.csv"), Slurp(dir / "locale" / "evo" / "generations.csv"));
  EXPECT_EQ(Slurp(dir / "good" / "evo" / "mean.yaml"), Slurp(dir / "locale" / "evo" / "mean.yaml"));
  const Outcome r = RunFormica("evolve --plugin " + Lib("locale") + " --world " + world.string() +
                                   " --population 6 --generations 2 --evaluations 2 --threads 1 --resume --out " +
                                   (dir / "locale" / "evo").string(),
                               dir);
  EXPECT_EQ(r.code, 0) << r.err;
}

// A file that is no shared library is refused from its first bytes, and one larger than any
// plug-in from its size, before it is read (issue 33, class 4): a sparse 2 GiB file is refused
// at once, without 2 GiB of memory.
TEST(PluginLoadingTest, WhatIsNoLibraryIsRefusedBeforeItIsRead) {
  const fs::path dir = Scratch("plugin_loading");
  const fs::path text = Write(dir, "libtext.so", "this is not a library, only text that ends in .so\n");
  ExpectRefused(RunFormica("plugins --plugin " + text.string(), dir), {"libtext.so", "not a loadable shared library: not an ELF file"});
  const fs::path big = dir / "libbig.so";
  {
    std::ofstream(big) << "\x7f" "ELF";
  }
  fs::resize_file(big, std::uintmax_t{2} << 30);  // sparse: no disk, no memory
  ExpectRefused(RunFormica("plugins --plugin " + big.string(), dir), {"libbig.so", "plug-in is 2147483648 bytes, more than any shared library"});
  fs::remove(big);
}

// A controller with nothing to evolve is refused by evolve (issue 33, class 7), with the GA
// and with CMA-ES, before any run; it can still be evaluated.
TEST(PluginLoadingTest, NothingToEvolveIsRefused) {
  const fs::path dir = Scratch("plugin_loading");
  const fs::path world = Write(dir, "world.yaml", World("test.straight"));
  for (const char* optimizer : {"ga", "cmaes"}) {
    SCOPED_TRACE(optimizer);
    const Outcome o = RunFormica("evolve --plugin " + Lib("no_params") + " --world " + world.string() + " --optimizer " + optimizer +
                                     " --population 6 --generations 1 --evaluations 1 --out " + (dir / optimizer).string(),
                                 dir);
    EXPECT_EQ(o.code, 2) << o.err;
    EXPECT_NE(o.err.find("controller 'test.straight' declares no evolvable parameters: nothing to evolve"), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(dir / optimizer));
  }
  const fs::path params = Write(dir, "none.yaml", "controller: test.straight\n");
  const Outcome e = RunFormica("evaluate --plugin " + Lib("no_params") + " --world " + world.string() + " --params " + params.string() +
                                   " --replicates 1",
                               dir);
  EXPECT_EQ(e.code, 0) << e.err;
}

// A run is never resumed with another build of its plug-in (issue 33, class 8): the
// checkpoint holds every loaded library's name and hash; the same library resumes, another
// file giving the same controller is refused naming both, and nothing is mixed.
TEST(PluginLoadingTest, ResumeRefusesAnotherBuildOfThePlugin) {
  const fs::path dir = Scratch("plugin_loading");
  const fs::path world = Write(dir, "world.yaml", World("test.straight"));
  const std::string run = "evolve --world " + world.string() + " --population 6 --generations 2 --evaluations 2 --threads 1 --out " +
                          (dir / "evo").string();
  ASSERT_EQ(RunFormica(run + " --plugin " + Lib("good"), dir).code, 0);
  const std::string generations = Slurp(dir / "evo" / "generations.csv");
  EXPECT_EQ(RunFormica(run + " --resume --plugin " + Lib("good"), dir).code, 0);
  const Outcome other = RunFormica(run + " --resume --plugin " + Lib("locale"), dir);
  EXPECT_EQ(other.code, 2) << other.err;
  EXPECT_NE(other.err.find("plugins"), std::string::npos) << other.err;
  EXPECT_EQ(Slurp(dir / "evo" / "generations.csv"), generations);
}

// Tests that a crash is blamed on the plug-in whose own code faulted, and on none when
// the faulting instruction lies elsewhere (the C library, called by a plug-in) or when the
// signal was raised (no faulting instruction): then the line names the plug-ins loaded.
// Each still ends the process with the signal.
TEST(PluginLoadingTest, CrashIsBlamedOnlyWhereTheFaultingCodeIs) {
  const fs::path dir = Scratch("plugin_loading");
  const fs::path world = Write(dir, "world.yaml", World("test.crash"));
  const fs::path params = Write(dir, "params.yaml", "turn: 0.3\n");
  auto crash = [&](const std::string& variant) {
    const pid_t pid = formica::testing::Spawn({FORMICA_BIN, "evaluate", "--world", world.string(), "--params",
                                               params.string(), "--replicates", "1", "--threads", "1", "--plugin",
                                               Lib(variant)},
                                              dir);
    EXPECT_EQ(formica::testing::ExitCode(pid), 128 + SIGSEGV) << variant;
    return Slurp(dir / "stderr.txt");
  };
  const std::string head = "formica: crashed (signal " + std::to_string(SIGSEGV) + ")";
  std::string err = crash("crash");
  EXPECT_NE(err.find(head + " in the code of the plug-in " + Canonical(Lib("crash")) + "\n"), std::string::npos) << err;
  err = crash("crash_libc");
  EXPECT_NE(err.find(head + " outside every plug-in's own code (in formica or a library it uses, perhaps called "
                            "from a plug-in); plug-ins loaded: " + Canonical(Lib("crash_libc")) + "\n"),
            std::string::npos)
      << err;
  err = crash("crash_raise");
  EXPECT_NE(err.find("formica: crashed (signal " + std::to_string(SIGSEGV) + ", sent by kill or raise); plug-ins loaded: " +
                     Canonical(Lib("crash_raise")) + " \u2014 a crash inside a plug-in's code is the plug-in's\n"),
            std::string::npos)
      << err;
}

// Tests that calibrate's world names the grid world's plug-ins from its own folder (issue 33,
// class 10): a relative `plugins:` entry is relative to the file holding it, so copied as it
// stands it would name another file; the written world loads (validate) and no half-checked
// file is left.
TEST(PluginLoadingTest, CalibrateMovesTheGridWorldsPluginPaths) {
  const fs::path dir = Scratch("plugin_loading");
  fs::create_directories(dir / "grid" / "lib");
  fs::create_directories(dir / "out");
  fs::copy_file(Lib("good"), dir / "grid" / "lib" / "libgood.so");
  const std::string src = FORMICA_SOURCE_DIR;
  const fs::path grid = Write(dir / "grid", "world.yaml", Slurp(src + "/worlds/paper-grid.yaml") + "plugins: [lib/libgood.so]\n");
  const fs::path out = dir / "out" / "cal.yaml";
  const Outcome o = RunFormica("calibrate --world " + src + "/worlds/paper-physics.yaml --params " + src +
                                   "/worlds/params/paper-evolved.yaml --grid " + grid.string() +
                                   " --replicates 1 --set evaluation.duration_s=600 --out " + out.string(),
                               dir);
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string text = Slurp(out);
  EXPECT_NE(text.find("../grid/lib/libgood.so"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out.string() + ".checking"));
  const Outcome v = RunFormica("validate " + out.string(), dir);
  EXPECT_EQ(v.code, 0) << v.err;
}

#ifdef FORMICA_MPIEXEC
// Tests that under MPI a worker rank that cannot load a plug-in refuses the job
// naming its rank and the plug-in's error (exit 2), rather than exit alone: the
// relative --plugin path exists only in rank 0's folder (mpirun -wdir).
TEST(PluginLoadingTest, MpiRankWithoutThePluginRefuses) {
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  const fs::path dir = Scratch("plugin_loading");
  fs::create_directories(dir / "rank0");
  fs::create_directories(dir / "workers");
  fs::copy_file(Lib("good"), dir / "rank0" / "libgood.so");
  const fs::path world = Write(dir, "world.yaml", World("test.straight"));
  const std::vector<std::string> evolve = {FORMICA_BIN, "evolve", "--world", world.string(), "--population", "4",
                                           "--generations", "1", "--evaluations", "1", "--mpi", "--plugin",
                                           "libgood.so", "--out", (dir / "run").string()};
  std::vector<std::string> c = {FORMICA_MPIEXEC, "--oversubscribe", "-np", "1", "-wdir", (dir / "rank0").string()};
  c.insert(c.end(), evolve.begin(), evolve.end());
  c.insert(c.end(), {":", "-np", "1", "-wdir", (dir / "workers").string()});
  c.insert(c.end(), evolve.begin(), evolve.end());
  EXPECT_EQ(formica::testing::ExitCode(formica::testing::Spawn(c, dir)), 2);
  const std::string err = Slurp(dir / "stderr.txt");
  EXPECT_NE(err.find("world: rank 1: cannot load a plug-in: libgood.so: plug-in not found"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir / "run" / "generations.csv"));
}
#endif

}  // namespace
