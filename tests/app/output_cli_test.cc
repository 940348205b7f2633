// What every command does with its --out and with a signal (docs/errors.md):
// a bad --out is refused before any work (exit 2, naming --out, nothing written),
// and SIGINT leaves no temporary file, only a run that --resume finishes.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/csv.h"
#include "tests/app/cli_support.h"
#include "tests/render/offscreen.h"

namespace {

namespace fs = std::filesystem;
using formica::testing::ExitCode;
using formica::testing::Outcome;
using formica::testing::RunFormica;
using formica::testing::Slurp;
using formica::testing::Spawn;

const std::string kSrc = FORMICA_SOURCE_DIR;
const std::string kGrid = kSrc + "/worlds/paper-grid.yaml";
const std::string kPhysics = kSrc + "/worlds/paper-physics.yaml";
const std::string kParams = kSrc + "/worlds/params/paper-evolved.yaml";
const std::string kTiny = kSrc + "/tests/testdata/tiny-experiment.yaml";

fs::path Scratch() { return formica::testing::Scratch("output_cli"); }

// Every path below `dir`, as text (to see that nothing was written).
std::set<std::string> Tree(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) out.insert(fs::relative(e.path(), dir).string());
  return out;
}

// The temporary files (".tmp" in the name) below `dir`.
std::vector<std::string> TempFiles(const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp") != std::string::npos) out.push_back(e.path().string());
  }
  return out;
}

// A command line with its --out last, for each command.
struct Command {
  std::string name;
  bool file;  // --out names a file (calibrate, render), not a folder
  std::string args;
};

std::vector<Command> Commands() {
  const std::string quick = " --set evaluation.duration_s=8";
  return {
      {"evaluate", false, "evaluate --world " + kGrid + " --params " + kParams + " --replicates 2" + quick},
      {"evolve", false, "evolve --world " + kGrid + " --population 4 --generations 1 --evaluations 1" + quick},
      {"experiment", false, "experiment " + kTiny + " --no-figures"},
      {"compare", false, "compare --params " + kParams + " --worlds " + kGrid + "," + kGrid + " --replicates 2 --no-figures" + quick},
      {"calibrate", true, "calibrate --world " + kPhysics + " --params " + kParams + " --grid " + kGrid + " --replicates 1" + quick},
      {"render", true, "render --world " + kPhysics + " --params " + kParams + " --duration 1"},
  };
}

// Tests that every command refuses every kind of bad --out before any work: exit 2,
// a message naming --out, and nothing written or left behind.
TEST(OutputCli, EveryCommandRefusesEveryBadOut) {
  const fs::path dir = Scratch();
  const fs::path logs = dir / "logs", work = dir / "work";
  fs::create_directories(logs);
  fs::create_directories(work);
  std::ofstream(work / "a-file") << "not a folder\n";
  fs::create_directories(work / "a-folder");
  // A folder holding another command's run (evolve's, by its manifest and checkpoint).
  fs::create_directories(work / "evolve-run");
  std::ofstream(work / "evolve-run" / "manifest.json") << "{\"subcommand\": \"evolve\"}\n";
  std::ofstream(work / "evolve-run" / "checkpoint") << "formica-checkpoint 1\n";
  const std::set<std::string> before = Tree(work);
  for (const Command& c : Commands()) {
    const std::string ext = c.name == "render" ? ".mp4" : ".yaml";
    std::vector<std::string> bad;
    if (c.file) {
      bad = {(work / "a-folder").string() + "/",  // a folder where a file is wanted
             (work / "a-folder").string(),
             "/proc/formica-no-such/out" + ext,
             (work / "a-file").string() + "/out" + ext};  // its folder is a regular file
    } else {
      bad = {(work / "a-file").string(),  // a regular file where a folder is wanted
             "/proc/formica-no-such",
             "/proc/formica-no-such/deeper",
             (work / "a-file").string() + "/sub",
             (work / "evolve-run").string()};
      if (c.name == "evolve") bad.pop_back();  // its own run: evolve's own guard (--resume) applies
    }
    for (const std::string& out : bad) {
      const Outcome o = RunFormica(c.args + " --out " + out, logs);
      EXPECT_EQ(o.code, 2) << c.name << " --out " << out << ": " << o.err;
      EXPECT_NE(o.err.find("--out"), std::string::npos) << c.name << " --out " << out << ": " << o.err;
      EXPECT_EQ(Tree(work), before) << c.name << " --out " << out;
    }
  }
}

// Tests that `evaluate --out` into an evolve run's folder is refused with its manifest
// untouched, while evaluate re-run into its own folder still overwrites it.
TEST(OutputCli, EvaluateDoesNotWriteIntoAnEvolveRun) {
  const fs::path dir = Scratch();
  const std::string quick = " --set evaluation.duration_s=8";
  ASSERT_EQ(RunFormica("evolve --world " + kGrid + " --population 4 --generations 1 --evaluations 1" + quick + " --out " +
                           (dir / "evo").string(), dir).code, 0);
  const std::string manifest = Slurp(dir / "evo" / "manifest.json");
  const std::string evaluate = "evaluate --world " + kGrid + " --params " + kParams + " --replicates 2" + quick;
  const Outcome o = RunFormica(evaluate + " --out " + (dir / "evo").string(), dir);
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("holds a formica evolve run"), std::string::npos) << o.err;
  EXPECT_EQ(Slurp(dir / "evo" / "manifest.json"), manifest);
  EXPECT_FALSE(fs::exists(dir / "evo" / "evaluations.csv"));
  ASSERT_EQ(RunFormica(evaluate + " --out " + (dir / "ev").string(), dir).code, 0);
  EXPECT_EQ(RunFormica(evaluate + " --seed 2 --out " + (dir / "ev").string(), dir).code, 0);
}

// Starts formica with `args` (no shell); returns its pid.
pid_t SpawnFormica(std::vector<std::string> args, const fs::path& logs = {}) {
  args.insert(args.begin(), FORMICA_BIN);
  return Spawn(args, logs);
}

// Waits (polling) until `p` exists or `pid` has ended; true if it exists.
bool WaitFor(const fs::path& p, pid_t pid) {
  for (int i = 0; i < 20000; ++i) {
    if (fs::exists(p)) return true;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return fs::exists(p);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

std::vector<std::string> EvolveArgs(const fs::path& out) {
  return {"evolve", "--world", kGrid, "--population", "16", "--generations", "30", "--evaluations", "2",
          "--set", "evaluation.duration_s=300", "--threads", "1", "--seed", "5", "--out", out.string()};
}

// Tests that while one run writes in a folder, every command naming that folder as
// --out (the same command too) is refused with exit 2 and leaves the run's files alone,
// and that the folder is free again once the run has ended (issue 33, class 9).
TEST(OutputCli, TwoRunsCannotShareAnOut) {
  const fs::path dir = Scratch();
  const fs::path out = dir / "busy";
  // An evaluation that lasts until it is stopped (its files are written at its end, so
  // nothing in the folder says which command it is: only the lock keeps others out).
  const std::vector<std::string> busy = {"evaluate", "--world", kGrid, "--params", kParams, "--replicates", "100000",
                                         "--set", "evaluation.duration_s=100000", "--threads", "1", "--out", out.string()};
  const pid_t first = SpawnFormica(busy, dir);
  ASSERT_TRUE(WaitFor(out, first)) << Slurp(dir / "stderr.txt");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // made, then locked
  std::vector<std::string> lines;
  for (const Command& c : Commands()) {
    if (!c.file) lines.push_back(c.args + " --out " + out.string());
  }
  lines.push_back("evaluate --world " + kGrid + " --params " + kParams + " --replicates 1 --trace " + out.string());
  for (const std::string& line : lines) {
    SCOPED_TRACE(line);
    const Outcome o = RunFormica(line, dir);
    EXPECT_EQ(o.code, 2) << o.err;
    EXPECT_NE(o.err.find("another formica run is writing in this folder now"), std::string::npos) << o.err;
    EXPECT_TRUE(fs::is_empty(out)) << "a refused run wrote into the busy folder";
  }
  ::kill(first, SIGTERM);
  EXPECT_EQ(formica::testing::ExitCode(first), 128 + SIGTERM);
  // Ended: the folder is free again.
  const Outcome after = RunFormica("evaluate --world " + kGrid + " --params " + kParams + " --replicates 2 --out " + out.string(), dir);
  EXPECT_EQ(after.code, 0) << after.err;
  EXPECT_TRUE(fs::exists(out / "evaluations.csv"));
  // A folder a refused run made is not left behind.
  const Outcome bad = RunFormica("evaluate --world " + (dir / "no-such.yaml").string() + " --params " + kParams +
                                     " --out " + (dir / "fresh").string(),
                                 dir);
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "fresh"));
}

// Tests that SIGINT ends evolve by that signal (exit status 130) leaving no temporary
// file, that --resume removes a killed run's stale ones, and that the resumed run's
// files are byte-identical to an uninterrupted run's.
TEST(OutputCli, EvolveSigintLeavesOnlyAResumableRun) {
  const fs::path dir = Scratch();
  const pid_t whole = SpawnFormica(EvolveArgs(dir / "whole"));
  ASSERT_EQ(ExitCode(whole), 0);
  const fs::path out = dir / "stopped";
  const pid_t pid = SpawnFormica(EvolveArgs(out));
  ASSERT_TRUE(WaitFor(out / "checkpoint", pid));
  kill(pid, SIGINT);
  const int code = ExitCode(pid);
  ASSERT_EQ(code, 130) << "the run ended before the signal";
  EXPECT_EQ(TempFiles(out), std::vector<std::string>{});
  // What a process killed by SIGKILL would have left: --resume removes it.
  std::ofstream(out / "generations.csv.tmp.999999999") << "half a ro";
  std::ofstream(out / "checkpoint.tmp.999999999") << "formica-checkpoint 1\n";
  std::vector<std::string> resume = EvolveArgs(out);
  resume.push_back("--resume");
  ASSERT_EQ(ExitCode(SpawnFormica(resume)), 0);
  EXPECT_EQ(TempFiles(out), std::vector<std::string>{});
  for (const char* f : {"generations.csv", "best.yaml", "mean.yaml", "checkpoint"}) {
    EXPECT_EQ(Slurp(out / f), Slurp(dir / "whole" / f)) << f;
  }
}

// Tests that SIGINT during an experiment leaves no temporary file and --resume
// finishes it with the tables of an uninterrupted run.
TEST(OutputCli, ExperimentSigintLeavesOnlyAResumableRun) {
  const fs::path dir = Scratch();
  auto args = [&](const fs::path& out) {
    return std::vector<std::string>{"experiment", kTiny, "--no-figures", "--threads", "1", "--out", out.string()};
  };
  ASSERT_EQ(ExitCode(SpawnFormica(args(dir / "whole"))), 0);
  const fs::path out = dir / "stopped";
  const pid_t pid = SpawnFormica(args(out));
  ASSERT_TRUE(WaitFor(out / "runs" / "no-error" / "rep0" / "checkpoint", pid));
  kill(pid, SIGINT);
  ASSERT_EQ(ExitCode(pid), 130);
  EXPECT_EQ(TempFiles(out), std::vector<std::string>{});
  std::vector<std::string> resume = args(out);
  resume.push_back("--resume");
  ASSERT_EQ(ExitCode(SpawnFormica(resume)), 0);
  for (const auto& e : fs::directory_iterator(dir / "whole" / "tables")) {
    EXPECT_EQ(Slurp(out / "tables" / e.path().filename()), Slurp(e.path())) << e.path().filename();
  }
}

// Tests that SIGINT during a render removes the video's temporary file (nothing is
// left: a render has nothing to resume) and a stale one is removed by the next render.
TEST(OutputCli, RenderSigintLeavesNothing) {
  REQUIRE_OFFSCREEN();
  const fs::path dir = Scratch();
  const fs::path out = dir / "v.mp4";
  const std::vector<std::string> args{"render", "--world", kPhysics, "--params", kParams, "--duration", "60",
                                      "--fps", "30", "--size", "320x240", "--out", out.string()};
  const pid_t pid = SpawnFormica(args);
  const fs::path tmp = out.string() + ".tmp-" + std::to_string(pid) + ".mp4";
  ASSERT_TRUE(WaitFor(tmp, pid));
  kill(pid, SIGINT);
  EXPECT_EQ(ExitCode(pid), 130);
  EXPECT_EQ(TempFiles(dir), std::vector<std::string>{});
  EXPECT_FALSE(fs::exists(out));
  // A SIGKILLed render's temporary file is removed by the next render of that name.
  std::ofstream(out.string() + ".tmp-999999999.mp4") << "half a video";
  fs::create_directories(dir / "logs");
  const Outcome o = RunFormica("render --world " + kPhysics + " --params " + kParams +
                                   " --duration 0.2 --fps 10 --size 160x120 --out " + out.string(),
                               dir / "logs");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(TempFiles(dir), std::vector<std::string>{});
}

// Tests that two identical compare runs write byte-identical results: the wall
// times are in timing.log only.
TEST(OutputCli, CompareResultsRepeatExactly) {
  const fs::path dir = Scratch();
  const std::string args = "compare --params " + kParams + " --worlds " + kGrid + "," + kGrid +
                           " --replicates 3 --set evaluation.duration_s=60 --no-figures --out ";
  ASSERT_EQ(RunFormica(args + (dir / "a").string(), dir).code, 0);
  ASSERT_EQ(RunFormica(args + (dir / "b").string(), dir).code, 0);
  for (const char* f : {"summary.csv", "results.csv", "paired.csv", "emergent.json", "report.md"}) {
    EXPECT_EQ(Slurp(dir / "a" / f), Slurp(dir / "b" / f)) << f;
  }
  EXPECT_EQ(Slurp(dir / "a" / "summary.csv").find("wall"), std::string::npos);
  EXPECT_NE(Slurp(dir / "a" / "timing.log").find("wall_s"), std::string::npos);
}

// Tests that compare's files are replaced as a set (issue 33, class 10): a second run into the
// same folder that fails part-way (here its emergent.json cannot be written) leaves no
// manifest or report of the first run beside its own tables, so no mixed set reads as whole.
TEST(OutputCli, CompareReplacesItsFilesAsASet) {
  const fs::path dir = Scratch();
  const std::string args = "compare --params " + kParams + " --worlds " + kGrid + "," + kGrid +
                           " --replicates 2 --set evaluation.duration_s=60 --no-figures --out " + (dir / "c").string();
  ASSERT_EQ(RunFormica(args + " --seed 1", dir).code, 0);
  ASSERT_TRUE(fs::exists(dir / "c" / "manifest.json"));
  fs::remove(dir / "c" / "emergent.json");
  fs::create_directories(dir / "c" / "emergent.json" / "in-the-way");
  const Outcome second = RunFormica(args + " --seed 2", dir);
  EXPECT_EQ(second.code, 1) << second.err;
  EXPECT_FALSE(fs::exists(dir / "c" / "manifest.json"));
  EXPECT_FALSE(fs::exists(dir / "c" / "report.md"));
  EXPECT_NE(Slurp(dir / "c" / "results.csv").find("replicate"), std::string::npos);  // the second run's, unvouched for
}

// Tests that options that do not apply are refused (exit 2), each naming the option.
TEST(OutputCli, InapplicableOptionsAreRefused) {
  const fs::path dir = Scratch();
  const std::string evolve = "evolve --world " + kGrid + " --population 6 --generations 1 --out " + (dir / "e").string();
  const std::string render = "render --world " + kPhysics + " --params " + kParams + " --duration 1 ";
  const std::string calibrate = "calibrate --world " + kPhysics + " --params " + kParams + " --out " + (dir / "c.yaml").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {evolve + " --sigma0 0.5", "--sigma0"},
      {evolve + " --optimizer cmaes --crossover-rate 0.2", "--crossover-rate"},
      {evolve + " --optimizer cmaes --mutation-rate 0.2", "--mutation-rate"},
      {evolve + " --optimizer cmaes --mutation-sd 0.2", "--mutation-sd"},
      {"experiment " + kTiny + " --quick --out " + (dir / "x").string(), "--quick"},
      {calibrate + " --detection per-pass --grid-replicates 5", "--grid-replicates"},
      {render + "--camera robot:0 --pip 1 --out " + (dir / "r.mp4").string(), "--pip"},
      {render + "--camera robot:0 --samples 4 --out " + (dir / "r.mp4").string(), "--samples"},
      {render + "--fps 10 --out " + (dir / "r.png").string(), "--fps"},
  };
  for (const auto& [args, option] : cases) {
    const Outcome o = RunFormica(args, dir);
    EXPECT_EQ(o.code, 2) << args << ": " << o.err;
    EXPECT_NE(o.err.find(option), std::string::npos) << args << ": " << o.err;
    EXPECT_NE(o.err.find("does not apply"), std::string::npos) << args << ": " << o.err;
  }
  for (const char* f : {"e", "x", "c.yaml", "r.mp4", "r.png"}) EXPECT_FALSE(fs::exists(dir / f)) << f;
}

// Tests that --pip is checked as --pip: a robot that does not exist, and a frame too
// small for the inset (it was dropped silently), each exit 2 naming --pip.
TEST(OutputCli, RenderPipChecks) {
  const fs::path dir = Scratch();
  const std::string render = "render --world " + kPhysics + " --params " + kParams + " --duration 1 --out " +
                             (dir / "r.mp4").string();
  const Outcome missing = RunFormica(render + " --pip 99", dir);
  EXPECT_EQ(missing.code, 2) << missing.err;
  EXPECT_EQ(missing.err.rfind("--pip: robot 99 does not exist (the world has 6 robots", 0), 0u) << missing.err;
  const Outcome small = RunFormica(render + " --pip 0 --size 100x100", dir);
  EXPECT_EQ(small.code, 2) << small.err;
  for (const char* w : {"--pip", "--size is 100x100", "at least 174x134"}) {
    EXPECT_NE(small.err.find(w), std::string::npos) << w << " in " << small.err;
  }
  EXPECT_FALSE(fs::exists(dir / "r.mp4"));
}

// Tests that condition names are checked as the folder names they become (exit 2,
// file:line, nothing written), and that a name with a comma and a quote keeps every
// table's columns (RFC 4180 quoting).
TEST(OutputCli, ConditionNamesArePathsAndCells) {
  const fs::path dir = Scratch();
  const std::string head = "world: " + kGrid + "\nseed: 4\nreplicates: 1\nga: {population: 4, generations: 1, evaluations: 1}\n"
                           "validation_layouts: 2\nswap_layouts: 2\nconditions:\n  - name: base\n";
  for (const char* name : {"../../escape", "a/b", "..", ".hidden", "back\\\\slash", "\"\"", "\"tab\\there\""}) {
    std::ofstream(dir / "bad.yaml") << head << "  - name: " << name << "\n";
    const Outcome o = RunFormica("experiment " + (dir / "bad.yaml").string() + " --no-figures --out " + (dir / "out").string(), dir);
    EXPECT_EQ(o.code, 2) << name << ": " << o.err;
    EXPECT_NE(o.err.find("bad.yaml:9:"), std::string::npos) << name << ": " << o.err;
    EXPECT_NE(o.err.find("cannot name a folder"), std::string::npos) << name << ": " << o.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << name;
    EXPECT_FALSE(fs::exists(dir.parent_path() / "escape")) << name;
  }
  std::ofstream(dir / "good.yaml") << head << "  - name: 'a,\"b'\n    set: {errors.detection_miss_rate: 0.5}\n";
  const Outcome o = RunFormica("experiment " + (dir / "good.yaml").string() + " --no-figures --out " + (dir / "out").string(), dir);
  ASSERT_EQ(o.code, 0) << o.err;
  for (const char* t : {"conditions.csv", "validation.csv", "resources_vs_error.csv", "parameters.csv", "generations.csv",
                        "swap.csv", "swap_layouts.csv"}) {
    std::istringstream in(Slurp(dir / "out" / "tables" / t));
    std::string header, line;
    std::getline(in, header);
    const std::size_t columns = formica::CsvSplit(header).size();
    bool seen = false;
    while (std::getline(in, line)) {
      const std::vector<std::string> cells = formica::CsvSplit(line);
      EXPECT_EQ(cells.size(), columns) << t << ": " << line;
      seen = seen || cells.front() == "a,\"b";
    }
    EXPECT_TRUE(seen) << t;
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "genomes" / "a,\"b.yaml"));
}

}  // namespace
