// The formica command line as a user meets it: exit codes, messages, outputs.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <thread>
#include <vector>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "app/builtins.h"
#include "core/world_spec.h"
#include "core/csv.h"
#include "tests/app/cli_support.h"
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

fs::path Scratch() { return formica::testing::Scratch("cli"); }
using formica::testing::Lines;
using formica::testing::LinesOf;
using formica::testing::Outcome;

// The comma-separated cells of a CSV line (an empty last cell is no element).
std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
  return cells;
}

// The first line of `text` that starts with `prefix` ("" if none).
std::string LineStartingWith(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix, 0) == 0) return line;
  }
  return "";
}
using formica::testing::RunFormica;
using formica::testing::Slurp;
using formica::testing::Write;


const std::string kWorld = std::string(FORMICA_SOURCE_DIR) + "/worlds/paper-grid.yaml";
const std::string kParams = std::string(FORMICA_SOURCE_DIR) + "/worlds/params/example.yaml";

std::string Evaluate(const std::string& world, const std::string& params, const std::string& extra = "",
                     int replicates = 4) {
  return "evaluate --world " + world + " --params " + params + " --replicates " + std::to_string(replicates) +
         " " + extra;
}

// Expects exit code 2 and a message containing each of `words`.
void ExpectBadInput(const Outcome& o, std::initializer_list<std::string> words) {
  EXPECT_EQ(o.code, 2) << o.err;
  for (const std::string& w : words) EXPECT_NE(o.err.find(w), std::string::npos) << "missing '" << w << "' in: " << o.err;
}

// Tests that `evaluate --format json` prints n, mean, sd and ci95 and writes the CSV and manifest.
TEST(CliTest, EvaluateJsonAndFiles) {
  const fs::path dir = Scratch();
  const Outcome o = RunFormica(Evaluate(kWorld, kParams, "--format json --out " + (dir / "run").string()), dir);
  ASSERT_EQ(o.code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j["n"], 4);
  for (const char* k : {"mean", "sd", "ci95"}) EXPECT_TRUE(j[k].is_number()) << k;
  EXPECT_GT(j["mean"].get<double>(), 0);
  const std::string csv = Slurp(dir / "run" / "evaluations.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  EXPECT_EQ(csv.rfind("replicate,layout_seed,behaviour_seed,ok,collected", 0), 0u);
  const nlohmann::json m = nlohmann::json::parse(Slurp(dir / "run" / "manifest.json"));
  EXPECT_EQ(m["seed"], 1);
  EXPECT_EQ(m["inputs"].size(), 2u);
  EXPECT_EQ(m["inputs"][0]["fnv1a64"].get<std::string>().size(), 16u);
}

// Tests that results do not depend on the thread count and repeat exactly.
TEST(CliTest, SameResultsAnyThreads) {
  const fs::path dir = Scratch();
  ASSERT_EQ(RunFormica(Evaluate(kWorld, kParams, "--threads 1 --seed 9 --out " + (dir / "a").string(), 6), dir).code, 0);
  ASSERT_EQ(RunFormica(Evaluate(kWorld, kParams, "--threads 2 --seed 9 --out " + (dir / "b").string(), 6), dir).code, 0);
  ASSERT_EQ(RunFormica(Evaluate(kWorld, kParams, "--threads 2 --seed 9 --out " + (dir / "c").string(), 6), dir).code, 0);
  const std::string a = Slurp(dir / "a" / "evaluations.csv");
  EXPECT_EQ(a, Slurp(dir / "b" / "evaluations.csv"));
  EXPECT_EQ(a, Slurp(dir / "c" / "evaluations.csv"));
}

// Tests that --first-replicate K runs replicates K.. of the seed: a long evaluation run in
// parts gives the rows of one run, replicate numbers and seeds included.
TEST(CliTest, FirstReplicateRunsAPartOfOneLongerRun) {
  const fs::path dir = Scratch();
  ASSERT_EQ(RunFormica(Evaluate(kWorld, kParams, "--seed 9 --out " + (dir / "whole").string(), 6), dir).code, 0);
  const Outcome part = RunFormica(
      Evaluate(kWorld, kParams, "--seed 9 --first-replicate 4 --format json --out " + (dir / "part").string(), 2), dir);
  ASSERT_EQ(part.code, 0) << part.err;
  EXPECT_EQ(nlohmann::json::parse(part.out)["first_replicate"], 4);
  const std::vector<std::string> whole = LinesOf(Slurp(dir / "whole" / "evaluations.csv"));
  const std::vector<std::string> tail = LinesOf(Slurp(dir / "part" / "evaluations.csv"));
  ASSERT_EQ(whole.size(), 7u);
  ASSERT_EQ(tail.size(), 3u);
  EXPECT_EQ(tail[0], whole[0]);  // the header
  EXPECT_EQ(tail[1], whole[5]);
  EXPECT_EQ(tail[2], whole[6]);
  EXPECT_EQ(Cells(tail[1])[0], "4");
  EXPECT_EQ(nlohmann::json::parse(Slurp(dir / "part" / "manifest.json"))["first_replicate"], 4);
  // A negative first replicate is refused as bad input.
  EXPECT_EQ(RunFormica(Evaluate(kWorld, kParams, "--first-replicate -1", 1), dir).code, 2);
}

// Tests that --set overrides a world key (detection error 0.95 collects far less).
TEST(CliTest, SetOverridesWorld) {
  const fs::path dir = Scratch();
  const Outcome clean = RunFormica(Evaluate(kWorld, kParams, "--format json"), dir);
  const Outcome noisy = RunFormica(Evaluate(kWorld, kParams, "--format json --set errors.detection_miss_rate=0.95"), dir);
  ASSERT_EQ(clean.code, 0);
  ASSERT_EQ(noisy.code, 0) << noisy.err;
  EXPECT_LT(nlohmann::json::parse(noisy.out)["mean"].get<double>(),
            0.5 * nlohmann::json::parse(clean.out)["mean"].get<double>());
}

// Tests each kind of bad input: exit 2 with file, line and field.
TEST(CliTest, BadInputExitsTwoWithLocation) {
  const fs::path dir = Scratch();
  ExpectBadInput(RunFormica(Evaluate("/no/such/world.yaml", kParams), dir), {"/no/such/world.yaml", "cannot open"});
  const fs::path malformed = Write(dir, "malformed.yaml", "engine: grid\narena: {cells: 90\nrobots: 2\n");
  ExpectBadInput(RunFormica(Evaluate(malformed.string(), kParams), dir), {"malformed.yaml:", "malformed YAML"});
  const fs::path unknown = Write(dir, "unknown.yaml", "engine: grid\nrobots:\n  cuont: 6\n");
  ExpectBadInput(RunFormica(Evaluate(unknown.string(), kParams), dir), {"unknown.yaml:3: robots.cuont: unknown key"});
  const fs::path type = Write(dir, "type.yaml", "engine: grid\nrobots:\n  count: many\n");
  ExpectBadInput(RunFormica(Evaluate(type.string(), kParams), dir), {"type.yaml:3: robots.count: expected an integer"});
  const fs::path neg = Write(dir, "neg.yaml", "engine: grid\nerrors:\n  positional_sigma_cells: -2\n");
  ExpectBadInput(RunFormica(Evaluate(neg.string(), kParams), dir), {"neg.yaml:3: errors.positional_sigma_cells: must be >= 0"});
  const fs::path nan = Write(dir, "nan.yaml", "engine: grid\nerrors:\n  detection_miss_rate: .nan\n");
  ExpectBadInput(RunFormica(Evaluate(nan.string(), kParams), dir), {"nan.yaml:3: errors.detection_miss_rate: must be a finite number"});
  const fs::path both = Write(dir, "both.yaml", "engine: grid\nerrors:\n  positional_sigma_cells: 1\n  positional_sigma_m: 0.1\n");
  ExpectBadInput(RunFormica(Evaluate(both.string(), kParams), dir), {"both.yaml:4: errors.positional_sigma_m: set exactly one"});
  ExpectBadInput(RunFormica(Evaluate(kWorld, kParams, "--set errors.detection_miss_rate=-1"), dir),
                 {"--set errors.detection_miss_rate=-1: errors.detection_miss_rate: must be in [0, 1)"});
  ExpectBadInput(RunFormica(Evaluate(kWorld, kParams, "--set nonsense"), dir), {"expected key=value"});
  ExpectBadInput(RunFormica("evaluate --world " + kWorld, dir), {"--params"});
}

// Tests bad parameter files: negative, NaN, missing gene, unknown gene.
TEST(CliTest, BadParamsExitTwo) {
  const fs::path dir = Scratch();
  std::string good = Slurp(kParams);
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  const fs::path neg = Write(dir, "neg.yaml", with("search_give_up: 0.002", "search_give_up: -0.5"));
  ExpectBadInput(RunFormica(Evaluate(kWorld, neg.string()), dir), {"neg.yaml:", "search_give_up: must be >= 0"});
  const fs::path nan = Write(dir, "nan.yaml", with("search_give_up: 0.002", "search_give_up: .nan"));
  ExpectBadInput(RunFormica(Evaluate(kWorld, nan.string()), dir), {"nan.yaml:", "search_give_up: must be a finite number"});
  const fs::path missing = Write(dir, "missing.yaml", with("search_give_up: 0.002", ""));
  ExpectBadInput(RunFormica(Evaluate(kWorld, missing.string()), dir), {"missing.yaml", "search_give_up: missing required field"});
  const fs::path typo = Write(dir, "typo.yaml", with("search_give_up:", "search_giveup:"));
  ExpectBadInput(RunFormica(Evaluate(kWorld, typo.string()), dir), {"typo.yaml:", "search_giveup: unknown key"});
}

// Tests that validate accepts the shipped files and lists every problem of a bad one.
TEST(CliTest, Validate) {
  const fs::path dir = Scratch();
  const Outcome ok = RunFormica("validate " + kWorld + " " + kParams + " " + FORMICA_SOURCE_DIR +
                                "/worlds/experiments/paper.yaml", dir);
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_NE(ok.out.find("paper-grid.yaml: ok"), std::string::npos);
  const fs::path bad = Write(dir, "bad.yaml", "engine: grid\nrobots: {count: 0}\nerrors: {detection_miss_rate: 2}\nfoo: 1\n");
  const Outcome o = RunFormica("validate " + bad.string(), dir);
  ExpectBadInput(o, {"bad.yaml:2: robots.count", "bad.yaml:3: errors.detection_miss_rate", "bad.yaml:4: foo"});
}

// Tests that `formica plugins` lists each plug-in and the CPFA's nine parameters with units.
TEST(CliTest, PluginsListed) {
  const fs::path dir = Scratch();
  const Outcome o = RunFormica("plugins", dir);
  ASSERT_EQ(o.code, 0);
  for (const char* w : {"grid", "formica.cpfa", "formica.random_walk", "power_law", "clustered", "random",
                        "travel_give_up", "pheromone_decay_rate", "per tick", "positional_sigma_m"}) {
    EXPECT_NE(o.out.find(w), std::string::npos) << w;
  }
}

// Starts formica with `args` (no shell), output discarded; returns its pid.
pid_t SpawnFormica(std::vector<std::string> args) {
  args.insert(args.begin(), FORMICA_BIN);
  return formica::testing::Spawn(args);
}

std::vector<std::string> EvolveArgs(const fs::path& out) {
  return {"evolve", "--world", kWorld, "--population", "20", "--generations", "20", "--evaluations", "2",
          "--threads", "1", "--seed", "3", "--out", out.string()};
}

// Tests that a run killed with SIGKILL at a quarter, half and three quarters of
// its time, then resumed, writes byte-identical generations.csv and best.yaml
// to an uninterrupted run; at least one kill must land mid-run.
TEST(CliTest, KillNineAndResumeIsIdentical) {
  const fs::path dir = Scratch();
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t whole = SpawnFormica(EvolveArgs(dir / "whole"));
  int status = 0;
  waitpid(whole, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const auto total = std::chrono::steady_clock::now() - t0;
  const std::string csv = Slurp(dir / "whole" / "generations.csv");
  const std::string best = Slurp(dir / "whole" / "best.yaml");
  ASSERT_EQ(Lines(dir / "whole" / "generations.csv"), 21);
  int mid_run = 0;
  for (int quarter = 1; quarter <= 3; ++quarter) {
    const fs::path out = dir / ("killed" + std::to_string(quarter));
    const pid_t pid = SpawnFormica(EvolveArgs(out));
    std::this_thread::sleep_for(total * quarter / 4);
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    const int done = fs::exists(out / "generations.csv") ? Lines(out / "generations.csv") - 1 : 0;
    mid_run += done > 0 && done < 20;
    std::vector<std::string> resume = EvolveArgs(out);
    resume.push_back("--resume");
    const pid_t again = SpawnFormica(resume);
    waitpid(again, &status, 0);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "resume after " << done << " generations";
    EXPECT_EQ(Slurp(out / "generations.csv"), csv) << "killed after " << done << " generations";
    EXPECT_EQ(Slurp(out / "best.yaml"), best) << "killed after " << done << " generations";
  }
  EXPECT_GE(mid_run, 1);
}

// Tests that evolve refuses to overwrite a run and refuses a corrupt checkpoint
// (exit 2, the files left as they were).
TEST(CliTest, EvolveGuardsItsFolder) {
  const fs::path dir = Scratch();
  const std::string args = "evolve --world " + kWorld + " --population 6 --generations 2 --evaluations 1 --out " + (dir / "run").string();
  ASSERT_EQ(RunFormica(args, dir).code, 0);
  const std::string csv = Slurp(dir / "run" / "generations.csv");
  ExpectBadInput(RunFormica(args, dir), {"holds a run already", "--resume"});
  ExpectBadInput(RunFormica(args + " --resume --seed 5", dir), {"checkpoint: seed", "seed = 1"});
  std::string ck = Slurp(dir / "run" / "checkpoint");
  ck.resize(ck.size() - 10);
  std::ofstream(dir / "run" / "checkpoint") << ck;
  ExpectBadInput(RunFormica(args + " --resume", dir), {"corrupt checkpoint"});
  EXPECT_EQ(Slurp(dir / "run" / "generations.csv"), csv);
}

// Tests that evolve --initial starts the GA's first population from the files given: with
// two teams, both given, generation 1's best genome is one of them and its mean genome
// their mean; more files than teams, a bad file, or CMA-ES are bad input (exit 2).
TEST(CliTest, EvolveStartsFromGivenGenomes) {
  const fs::path dir = Scratch();
  const std::string a = kParams;
  const std::string b = std::string(FORMICA_SOURCE_DIR) + "/worlds/params/paper-evolved.yaml";
  const std::string args = "evolve --world " + kWorld + " --generations 1 --evaluations 1 ";
  ASSERT_EQ(RunFormica(args + "--population 2 --initial " + a + " " + b + " --out " + (dir / "run").string(), dir).code, 0);
  // The genes of a parameter file, in the CSV's order (the header's best.GENE columns).
  const std::vector<std::string> rows = LinesOf(Slurp(dir / "run" / "generations.csv"));
  ASSERT_EQ(rows.size(), 2u);
  const std::vector<std::string> header = Cells(rows[0]), row = Cells(rows[1]);
  auto gene = [](const std::string& file, const std::string& name) {
    const std::string line = LineStartingWith(Slurp(file), name + ":");
    return std::stod(line.substr(name.size() + 1));
  };
  bool best_is_a = true, best_is_b = true;
  int genes = 0;
  for (std::size_t k = 0; k < header.size(); ++k) {
    if (header[k].rfind("best.", 0) == 0) {
      const std::string name = header[k].substr(5);
      best_is_a = best_is_a && std::stod(row[k]) == gene(a, name);
      best_is_b = best_is_b && std::stod(row[k]) == gene(b, name);
      ++genes;
    } else if (header[k].rfind("mean.", 0) == 0) {
      const std::string name = header[k].substr(5);
      EXPECT_NEAR(std::stod(row[k]), 0.5 * (gene(a, name) + gene(b, name)), 1e-12 * (1 + gene(b, name))) << name;
    }
  }
  EXPECT_EQ(genes, 9);
  EXPECT_TRUE(best_is_a || best_is_b);
  const nlohmann::json m = nlohmann::json::parse(Slurp(dir / "run" / "manifest.json"));
  ASSERT_EQ(m["inputs"].size(), 3u);
  EXPECT_EQ(m["inputs"][1]["role"], "initial");
  // Bad input.
  ExpectBadInput(RunFormica(args + "--population 2 --initial " + a + " " + a + " " + b + " --out " + (dir / "x").string(), dir),
                 {"--initial", "3 parameter files for a population of 2"});
  const fs::path bad = Write(dir, "bad.yaml", "controller: formica.cpfa\ntravel_give_up: -1\n");
  ExpectBadInput(RunFormica(args + "--population 2 --initial " + bad.string() + " --out " + (dir / "y").string(), dir),
                 {"bad.yaml"});
  EXPECT_EQ(RunFormica(args + "--population 6 --optimizer cmaes --initial " + a + " --out " + (dir / "z").string(), dir).code, 2);
}

// Tests that `formica --version` is `git describe` of the source tree as it is now
// (found at build time, not configure time; skipped outside a git checkout).
TEST(CliTest, VersionIsTheCommitBuilt) {
  const fs::path dir = Scratch();
  const Outcome git = RunFormica("--version", dir);  // the binary's
  const std::string cmd = std::string("git -C ") + FORMICA_SOURCE_DIR + " describe --always --dirty --tags >" +
                          (dir / "describe.txt").string() + " 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) GTEST_SKIP() << "not a git checkout";
  std::string describe = Slurp(dir / "describe.txt");
  ASSERT_FALSE(describe.empty());
  ASSERT_EQ(git.code, 0);
  EXPECT_EQ(git.out, describe);
  // Every manifest carries it.
  ASSERT_EQ(RunFormica(Evaluate(kWorld, kParams, "--set evaluation.duration_s=8 --out " + (dir / "run").string(), 1), dir).code, 0);
  describe.pop_back();
  EXPECT_EQ(nlohmann::json::parse(Slurp(dir / "run" / "manifest.json"))["formica_version"], describe);
}

// Tests that `validate` reads a URDF: the iAnt model passes with exit code 0.
TEST(CliTest, ValidateUrdfOk) {
  const fs::path dir = Scratch();
  const std::string iant = std::string(FORMICA_SOURCE_DIR) + "/models/iant/iant.urdf";
  const Outcome o = RunFormica("validate " + iant, dir);
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find(iant + ": ok"), std::string::npos) << o.out;
  EXPECT_EQ(o.err, "");
}

// Tests that `validate` lists every problem of a broken URDF, each as file:line: element,
// and exits with code 2.
TEST(CliTest, ValidateUrdfBroken) {
  const fs::path dir = Scratch();
  const fs::path bad = Write(dir, "bad.urdf",
                             "<?xml version=\"1.0\"?>\n"
                             "<robot name=\"bad\">\n"
                             "  <link name=\"base\">\n"
                             "    <inertial><mass value=\"0\"/>\n"
                             "      <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>\n"
                             "  </link>\n"
                             "  <joint name=\"j\" type=\"hinge\"><parent link=\"base\"/><child link=\"ghost\"/></joint>\n"
                             "</robot>\n");
  const Outcome o = RunFormica("validate " + bad.string(), dir);
  ExpectBadInput(o, {bad.string() + ":4: link[base]/inertial/mass: value=0 must be > 0",
                     bad.string() + ":7: joint[j]: unknown type 'hinge'",
                     bad.string() + ":7: joint[j]/child: link 'ghost' is not defined"});
  EXPECT_EQ(o.out.find(": ok"), std::string::npos) << o.out;
}

}  // namespace

// Tests that `evaluate` runs the physics world as it runs the grid, and that its
// JSON adds the emergent errors (positional error at pickup and arrival,
// collisions, failed evaluations).
TEST(CliTest, EvaluatePhysicsWorldReportsEmergentErrors) {
  const fs::path dir = Scratch();
  const std::string src = FORMICA_SOURCE_DIR;
  const Outcome o = RunFormica("evaluate --world " + src + "/worlds/paper-physics.yaml --params " + src +
                                   "/worlds/params/example.yaml --replicates 2 --set evaluation.duration_s=120"
                                   " --format json --out " + (dir / "run").string(),
                               dir);
  ASSERT_EQ(o.code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j["n"], 2);
  EXPECT_GT(j["mean"].get<double>(), 0);
  ASSERT_TRUE(j.contains("emergent")) << o.out;
  const nlohmann::json& e = j["emergent"];
  EXPECT_GT(e["pickup_error"]["n"].get<double>(), 0);
  EXPECT_GE(e["pickup_error"]["mean_m"].get<double>(), 0);
  EXPECT_TRUE(e.contains("arrival_error"));
  EXPECT_TRUE(e.contains("robot_collisions_per_evaluation"));
  EXPECT_EQ(e["failed_evaluations"], 0);
  EXPECT_TRUE(fs::exists(dir / "run" / "evaluations.csv"));
}

namespace {

TEST(CliTest, CompareWritesTablesOfPairedWorlds) {
  const fs::path dir = Scratch();
  const std::string src = FORMICA_SOURCE_DIR;
  const fs::path out = dir / "cmp";
  const Outcome o = RunFormica("compare --params " + src + "/worlds/params/paper-evolved.yaml --worlds " + src +
                                   "/worlds/paper-grid.yaml," + src + "/worlds/paper-physics.yaml --replicates 3"
                                   " --set evaluation.duration_s=60 --threads 2 --out " + out.string(),
                               dir);
  ASSERT_EQ(o.code, 0) << o.err;
  for (const char* f : {"results.csv", "summary.csv", "paired.csv", "emergent.json", "report.md", "manifest.json", "compare.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const std::string summary = Slurp(out / "summary.csv");
  EXPECT_NE(summary.find("paper-evolved,paper-grid,grid,3,0,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("paper-evolved,paper-physics,physics,3,0,"), std::string::npos) << summary;
  const std::string paired = Slurp(out / "paired.csv");
  EXPECT_NE(paired.find("paper-evolved,paper-physics,paper-grid,3,"), std::string::npos) << paired;
  const nlohmann::json e = nlohmann::json::parse(Slurp(out / "emergent.json"));
  EXPECT_TRUE(e["paper-evolved"]["paper-physics"].contains("pickup_error"));
  // A grid world reports only the lab's terms of its injected errors (none here).
  const nlohmann::json& g_e = e["paper-evolved"]["paper-grid"];
  EXPECT_FALSE(g_e.contains("pickup_error")) << g_e;
  EXPECT_TRUE(g_e["localisation_error"].is_array()) << g_e;
  EXPECT_EQ(g_e["tag_detection_probability"], 1.0) << g_e;
  // The errors of going back to a find, in both worlds, and in the report's table of
  // profiles with each axis of the lab's two (a row per world and error).
  for (const char* w : {"paper-grid", "paper-physics"}) {
    for (const char* k : {"return_error", "recruit_error"}) {
      EXPECT_TRUE(e["paper-evolved"][w][k].is_array() && !e["paper-evolved"][w][k].empty()) << w << " " << k;
    }
  }
  const std::string report = Slurp(out / "report.md");
  EXPECT_NE(report.find("| world | error | 0–1 m | 1–2 m | 2–3 m | 3–4 m | 4–5 m | 5–6 m |"), std::string::npos) << report;
  for (const char* row : {"| paper-grid | localisation sd x / y |", "| paper-physics | travel sd x / y |",
                          "| paper-physics | return rms (own find) |", "| paper-grid | recruit rms (another's find) |"}) {
    EXPECT_NE(report.find(row), std::string::npos) << row << "\n" << report;
  }
  // The grid's results are those `evaluate` gives for the same seeds.
  const Outcome g = RunFormica("evaluate --world " + src + "/worlds/paper-grid.yaml --params " + src +
                                   "/worlds/params/paper-evolved.yaml --replicates 3 --set evaluation.duration_s=60 --format json",
                               dir);
  ASSERT_EQ(g.code, 0) << g.err;
  const double mean = nlohmann::json::parse(g.out)["mean"].get<double>();
  const std::string grid_row = LineStartingWith(summary, "paper-evolved,paper-grid,");
  const std::vector<std::string> cells = Cells(grid_row);
  ASSERT_GT(cells.size(), 5u);
  EXPECT_DOUBLE_EQ(std::stod(cells[5]), mean);
  // Search effort and yield, for the grid as for the physics world: the 16th and 17th
  // columns, search steps per evaluation and finds per search step.
  const std::string header = summary.substr(0, summary.find('\n'));
  EXPECT_EQ(header.substr(header.find("search_steps,")),
            "search_steps,finds_per_search_step,time_travelling,time_searching,time_returning,time_approaching,time_counting");
  const std::string rows[2] = {grid_row, LineStartingWith(summary, "paper-evolved,paper-physics,")};
  for (int row = 0; row < 2; ++row) {
    const std::string& line = rows[row];
    const std::vector<std::string> c = Cells(line);
    ASSERT_GT(c.size(), 16u) << line;
    EXPECT_GT(std::stod(c[15]), 0) << line;
    EXPECT_GT(std::stod(c[16]), 0) << line;
    EXPECT_LT(std::stod(c[16]), 1) << line;
    // Then the shares of robot-time travelling, searching, returning, approaching and
    // counting: they add up to 1; the grid's robots neither approach nor count.
    ASSERT_GT(c.size(), 21u) << line;
    double sum = 0;
    for (int k = 17; k <= 21; ++k) sum += std::stod(c[static_cast<std::size_t>(k)]);
    EXPECT_NEAR(sum, 1.0, 1e-12) << line;
    EXPECT_GT(std::stod(c[18]), 0) << line;
    if (row == 0) {
      EXPECT_EQ(std::stod(c[20]), 0) << line;
      EXPECT_EQ(std::stod(c[21]), 0) << line;
    } else {
      EXPECT_GT(std::stod(c[21]), 0) << line;  // the turn that counts neighbours after each pickup
    }
  }
}

// Tests that --help shows each option's default (issue 35's CLI habits).
TEST(CliTest, HelpShowsEachOptionsDefault) {
  const fs::path dir = Scratch();
  const Outcome evolve = RunFormica("evolve --help", dir);
  EXPECT_EQ(evolve.code, 0);
  EXPECT_NE(evolve.out.find("--population INT:INT in [2 - 1000000]=100"), std::string::npos) << evolve.out;
  EXPECT_NE(evolve.out.find("--optimizer TEXT:{ga,cmaes}=ga"), std::string::npos) << evolve.out;
  const Outcome render = RunFormica("render --help", dir);
  EXPECT_NE(render.out.find("--fps INT:INT in [1 - 240]=30"), std::string::npos) << render.out;
}

// Tests that `formica plugins` lists only the sections asked for (--kind) and the names
// that contain --match, and refuses an unknown kind with exit code 2.
TEST(CliTest, PluginsCanBeFilteredByKindAndName) {
  const fs::path dir = Scratch();
  const Outcome all = RunFormica("plugins", dir);
  ASSERT_EQ(all.code, 0) << all.err;
  EXPECT_NE(all.out.find("world file keys:"), std::string::npos);
  const Outcome give_up = RunFormica("plugins --kind controllers --match give_up", dir);
  ASSERT_EQ(give_up.code, 0) << give_up.err;
  EXPECT_NE(give_up.out.find("travel_give_up"), std::string::npos) << give_up.out;
  EXPECT_NE(give_up.out.find("search_give_up"), std::string::npos) << give_up.out;
  EXPECT_EQ(give_up.out.find("site_fidelity_rate"), std::string::npos) << give_up.out;  // a CPFA gene not matched
  EXPECT_EQ(give_up.out.find("engines:"), std::string::npos) << give_up.out;
  EXPECT_EQ(give_up.out.find("world file keys:"), std::string::npos) << give_up.out;
  EXPECT_LT(give_up.out.size(), all.out.size() / 4);
  const Outcome keys = RunFormica("plugins --kind keys --match arena.", dir);
  ASSERT_EQ(keys.code, 0) << keys.err;
  EXPECT_NE(keys.out.find("arena.cells"), std::string::npos) << keys.out;
  EXPECT_EQ(keys.out.find("evaluation.ticks"), std::string::npos) << keys.out;
  // An entry whose id matches is listed whole.
  const Outcome cpfa = RunFormica("plugins --kind controllers --match cpfa", dir);
  EXPECT_NE(cpfa.out.find("site_fidelity_rate"), std::string::npos) << cpfa.out;
  const Outcome bad = RunFormica("plugins --kind widgets", dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--kind"), std::string::npos) << bad.err;
}

// Tests that compare's figure script runs without a shell: an --out holding quotes and a
// command is a folder name and nothing else (the command is not run), an ordinary
// apostrophe works, and both get their figure and report.
TEST(CliTest, CompareRunsItsFigureScriptWithoutAShell) {
  const fs::path dir = Scratch();
  const std::string src = FORMICA_SOURCE_DIR;
  const fs::path copy = Write(dir, "paper-grid-copy.yaml", Slurp(src + "/worlds/paper-grid.yaml"));
  const fs::path pwned = dir / "PWNED";
  for (const std::string& name : {"x';touch " + pwned.string() + ";echo '", std::string("bob's run")}) {
    const fs::path out = dir / name;
    // Double quotes carry the name through the test's own shell as it is.
    const Outcome o = RunFormica("compare --params " + src + "/worlds/params/paper-evolved.yaml --worlds " + src +
                                     "/worlds/paper-grid.yaml," + copy.string() + " --replicates 2 --out \"" + out.string() + "\"",
                                 dir);
    ASSERT_EQ(o.code, 0) << name << ": " << o.err;
    EXPECT_FALSE(fs::exists(pwned)) << "the name's command ran";
    EXPECT_TRUE(fs::exists(out / "compare.png")) << name;
    EXPECT_NE(Slurp(out / "report.md").find("](compare.png)"), std::string::npos) << name;
  }
}

// A gene as large as accepted values go does not make the mean genome infinite (issue 33,
// class 13): two such genomes in a population of six give their mean, and mean.yaml is a
// parameter file evaluate takes.
TEST(CliTest, HugeGenesKeepTheMeanGenomeFinite) {
  const fs::path dir = Scratch();
  std::string text = Slurp(std::string(FORMICA_SOURCE_DIR) + "/worlds/params/example.yaml");
  const std::string from = "pheromone_decay_rate: 0.0005";
  text.replace(text.find(from), from.size(), "pheromone_decay_rate: 1.5e308");
  const fs::path huge = Write(dir, "huge.yaml", text);
  const Outcome e = RunFormica("evolve --world paper-grid --population 6 --generations 1 --evaluations 1 --initial " +
                                   huge.string() + " " + huge.string() + " --out " + (dir / "evo").string(),
                               dir);
  ASSERT_EQ(e.code, 0) << e.err;
  const std::string mean = Slurp(dir / "evo" / "mean.yaml");
  EXPECT_NE(mean.find("pheromone_decay_rate: 5e+307"), std::string::npos) << mean;
  const Outcome v = RunFormica("evaluate --world paper-grid --params " + (dir / "evo" / "mean.yaml").string() + " --replicates 1", dir);
  EXPECT_EQ(v.code, 0) << v.err;
}

TEST(CliTest, CompareCanPairControllers) {
  // The CPFA and the random walk on the same layouts, in one world: each file runs the
  // controller it names, labelled by it, and the pairs are the evaluations evaluate makes.
  const fs::path dir = Scratch();
  const fs::path out = dir / "cmp";
  const Outcome o = RunFormica("compare --params example --params random-walk --worlds paper-grid --replicates 5 --seed 4 "
                               "--no-figures --out " + out.string(),
                               dir);
  ASSERT_EQ(o.code, 0) << o.err;
  const std::vector<std::string> paired = LinesOf(Slurp(out / "paired_params.csv"));
  ASSERT_EQ(paired.size(), 2u);
  EXPECT_EQ(paired[0], "world,params,controller,reference,n,mean_difference,sd,ci95,gap,t,dof,p");
  EXPECT_EQ(paired[1].rfind("paper-grid,random_walk:random-walk,formica.random_walk,cpfa:example,5,", 0), 0u) << paired[1];
  const std::string report = Slurp(out / "report.md");
  EXPECT_NE(report.find("## Parameter sets against cpfa:example, per world"), std::string::npos) << report;
  // The random walk's column is evaluate's, replicate by replicate.
  const Outcome e = RunFormica("evaluate --world paper-grid --set robots.controller=formica.random_walk --params random-walk "
                               "--replicates 5 --seed 4 --out " + (dir / "rw").string(),
                               dir);
  ASSERT_EQ(e.code, 0) << e.err;
  std::vector<std::string> from_compare, from_evaluate;
  for (const std::string& line : LinesOf(Slurp(out / "results.csv"))) {
    if (line.rfind("random_walk:random-walk,", 0) == 0) from_compare.push_back(formica::CsvSplit(line)[6]);
  }
  const std::vector<std::string> rows = LinesOf(Slurp(dir / "rw" / "evaluations.csv"));
  for (std::size_t i = 1; i < rows.size(); ++i) from_evaluate.push_back(formica::CsvSplit(rows[i])[4]);
  EXPECT_EQ(from_compare, from_evaluate);
  ASSERT_EQ(from_compare.size(), 5u);
  // A file for a controller that is not registered: exit 2, naming it and what to do.
  const fs::path alien = Write(dir, "alien.yaml", "controller: someone.else\nstep: 1\n");
  const Outcome a = RunFormica("compare --params example --params " + alien.string() + " --worlds paper-grid --out " +
                                   (dir / "alien").string(),
                               dir);
  EXPECT_EQ(a.code, 2) << a.err;
  EXPECT_NE(a.err.find("someone.else"), std::string::npos) << a.err;
  EXPECT_NE(a.err.find("--plugin"), std::string::npos) << a.err;
}

TEST(CliTest, CompareRefusesOneWorldAndUnpairableWorlds) {
  const fs::path dir = Scratch();
  const std::string src = FORMICA_SOURCE_DIR;
  const Outcome one = RunFormica("compare --params " + src + "/worlds/params/paper-evolved.yaml --worlds " + src +
                                     "/worlds/paper-grid.yaml --out " + (dir / "x").string(),
                                 dir);
  EXPECT_EQ(one.code, 2);
  EXPECT_NE(one.err.find("compare needs two worlds or two parameter files"), std::string::npos) << one.err;
  const fs::path other = Write(dir, "small.yaml", Slurp(src + "/worlds/paper-grid.yaml") + "\n");
  std::string text = Slurp(other);
  text.replace(text.find("cells: 90"), 9, "cells: 60");
  std::ofstream(other) << text;
  const Outcome bad = RunFormica("compare --params " + src + "/worlds/params/paper-evolved.yaml --worlds " + src +
                                     "/worlds/paper-grid.yaml," + other.string() + " --out " + (dir / "y").string(),
                                 dir);
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("cannot be paired"), std::string::npos) << bad.err;
}

}  // namespace

namespace {

TEST(CliTest, CalibrationRecoversAnInjectedError) {
  // Footprint detector, perfect localisation: the only positional error is the injected
  // σ = 4.5 cells (0.5 m, at the recording and again on the way out) and the only
  // detection error the footprint's miss rate 0.3. Calibration must give them back
  // (the miss rate per pass through the view: --detection per-pass).
  const fs::path dir = Scratch();
  const std::string src = FORMICA_SOURCE_DIR;
  const fs::path out = dir / "calibrated.yaml";
  const Outcome o = RunFormica("calibrate --world " + src + "/worlds/paper-physics.yaml --params " + src +
                                   "/worlds/params/paper-evolved.yaml --grid " + src + "/worlds/paper-grid.yaml"
                                   " --replicates 4 --threads 2 --set evaluation.duration_s=600"
                                   " --set sensing.localisation=perfect --set errors.positional_sigma_cells=4.5"
                                   " --set sensing.footprint.miss_rate=0.3 --detection per-pass --out " + out.string(),
                               dir);
  ASSERT_EQ(o.code, 0) << o.err;
  const formica::Registry registry = formica::BuiltinRegistry();
  const formica::WorldSpec w = formica::LoadWorldFile(out.string(), {}, registry);
  EXPECT_EQ(w.engine_id, "grid");
  // σ from ~120 returns: its relative sd is about 1 / (2 sqrt(n)) * sqrt(2) = 6.5%; 25%
  // also holds the 0.5-cell arrival tolerance. The miss rate from ~1000 passes: sd 0.015;
  // 0.06 is 4 sd.
  EXPECT_NEAR(w.errors.positional_sigma_cells, 4.5, 0.25 * 4.5);
  EXPECT_NEAR(w.errors.detection_miss_rate, 0.3, 0.06);
  // A grid world is no physics world to measure.
  const Outcome g = RunFormica("calibrate --world " + src + "/worlds/paper-grid.yaml --params " + src +
                                   "/worlds/params/paper-evolved.yaml --out " + (dir / "x.yaml").string(),
                               dir);
  EXPECT_EQ(g.code, 2);
  EXPECT_FALSE(fs::exists(dir / "x.yaml"));
}

// Resources picked up per search step over an evaluations.csv's completed evaluations
// (both worlds write the ok, pickups and search_steps columns).
double FindsPerStep(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = Cells(line);
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t ok = column("ok"), pickups = column("pickups"), steps = column("search_steps");
  EXPECT_LT(std::max({ok, pickups, steps}), header.size()) << csv;
  double p = 0, s = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> row = Cells(line);
    // Failed evaluations do not count, as in calibrate.
    if (row.size() <= std::max({ok, pickups, steps}) || row[ok] != "1") continue;
    p += std::stod(row[pickups]);
    s += std::stod(row[steps]);
  }
  return s > 0 ? p / s : 0.0;
}

TEST(CliTest, PerStepCalibrationMakesTheGridFindAsManyPerStepAsThePhysicsRobots) {
  // A footprint detector that misses 90% of the tags passing through its view: the
  // physics robots then find fewer resources per search step than a perfect grid robot,
  // and the default calibration fits d_e so that the grid's find as many per step. The
  // written world, evaluated on the fit's seeds and duration, must do so: within 2%
  // (the bisection stops within 1e-4 of d_e; the rest is the trials' jitter).
  const fs::path dir = Scratch();
  const std::string src = FORMICA_SOURCE_DIR;
  const std::string physics = " --world " + src + "/worlds/paper-physics.yaml --params " + src +
                              "/worlds/params/paper-evolved.yaml --replicates 2 --threads 2"
                              " --set evaluation.duration_s=600 --set sensing.footprint.miss_rate=0.9";
  const fs::path out = dir / "calibrated.yaml";
  const Outcome c = RunFormica("calibrate" + physics + " --grid " + src + "/worlds/paper-grid.yaml --out " + out.string(), dir);
  ASSERT_EQ(c.code, 0) << c.err;
  const formica::Registry registry = formica::BuiltinRegistry();
  const formica::WorldSpec w = formica::LoadWorldFile(out.string(), {}, registry);
  EXPECT_GT(w.errors.detection_miss_rate, 0.0);
  EXPECT_LT(w.errors.detection_miss_rate, 0.999);
  EXPECT_NE(Slurp(out).find("# Detection: finds per search step"), std::string::npos) << Slurp(out);

  ASSERT_EQ(RunFormica("evaluate" + physics + " --out " + (dir / "physics").string(), dir).code, 0);
  const Outcome g = RunFormica("evaluate --world " + out.string() + " --params " + src +
                                   "/worlds/params/paper-evolved.yaml --replicates 200 --threads 2"
                                   " --set evaluation.duration_s=600 --out " + (dir / "grid").string(),
                               dir);
  ASSERT_EQ(g.code, 0) << g.err;
  const double target = FindsPerStep(dir / "physics" / "evaluations.csv");
  ASSERT_GT(target, 0);
  EXPECT_NEAR(FindsPerStep(dir / "grid" / "evaluations.csv"), target, 0.02 * target);
}

// A 20 x 20 m iAnt grid (250 cells of 8 cm, the iAnt's clock) with `errors`: big enough
// that the fence cuts short none of the errors of the bins the fit uses out to 7 m.
std::string BigIantGrid(const std::string& errors) {
  return "engine: grid\narena: {cells: 250, size_m: 20.0}\nnest: {cell: [125, 125]}\n"
         "robots: {count: 6, controller: formica.cpfa}\nlayout: {type: power_law}\nevaluation: {duration_s: 3600}\n"
         "grid: {tick_s: 0.49079754601226994, search_step_ticks: 1, count_ticks: 29}\nerrors:\n" + errors;
}

// Tests that every file shipped under worlds/ passes `formica validate`, so that a shipped
// file cannot rot unseen: the worlds and experiments together, and each parameter set on
// its own (beside a world, validate checks it against that world's controller, and the
// random walk's set is for another controller than the worlds').
TEST(CliTest, EveryShippedWorldExperimentAndParameterFileValidates) {
  const fs::path dir = Scratch();
  const fs::path worlds = fs::path(FORMICA_SOURCE_DIR) / "worlds";
  std::string command = "validate";
  int n = 0;
  for (const fs::path& sub : {worlds, worlds / "experiments"}) {
    for (const auto& e : fs::directory_iterator(sub)) {
      if (e.path().extension() != ".yaml") continue;
      command.push_back(' ');
      command.append(e.path().string());
      ++n;
    }
  }
  EXPECT_GE(n, 13);  // 9 worlds and 4 experiments today
  const Outcome o = RunFormica(command, dir);
  EXPECT_EQ(o.code, 0) << o.out << o.err;
  EXPECT_NE(o.out.find("iant-swap.yaml: ok"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("iant-grid-calibrated.yaml: ok"), std::string::npos) << o.out;
  for (const auto& e : fs::directory_iterator(worlds / "params")) {
    if (e.path().extension() != ".yaml") continue;
    std::string one = "validate ";
    one.append(e.path().string());
    const Outcome p = RunFormica(one, dir);
    EXPECT_EQ(p.code, 0) << e.path() << p.out << p.err;
  }
}

TEST(CliTest, DistanceCalibrationGivesBackAKnownModel) {
  // The measured world is a grid with the lab's lines and detection probabilities
  // injected; calibrating the same grid without errors from it must give them back.
  // Tolerances: over 200 evaluations (5,000-6,000 finds, 16,000-21,000 informed trips
  // in the bins used) three seeds gave slopes within 3% and intercepts within 0.015 m of
  // the truth; the tests allow twice that (the travel x slope, 0.045, within 0.006), and
  // 0.02 on the miss rates (their standard errors are under 0.005).
  const fs::path dir = Scratch();
  const std::string src = FORMICA_SOURCE_DIR;
  const fs::path known = Write(dir, "known.yaml", BigIantGrid(
      "  localisation: {slope: [0.164, 0.166], intercept_m: [-0.153, -0.161]}\n"
      "  travel: {slope: [0.045, 0.173], intercept_m: [0.0932, -0.139]}\n"
      "  detection_miss_rate: 0.45\n  neighbour_miss_rate: 0.57\n"));
  const fs::path clean = Write(dir, "clean.yaml", BigIantGrid("  detection_miss_rate: 0\n"));
  const fs::path out = dir / "calibrated.yaml";
  const Outcome o = RunFormica("calibrate --model distance --world " + known.string() + " --params " + src +
                                   "/worlds/params/paper-evolved.yaml --grid " + clean.string() +
                                   " --replicates 200 --threads 2 --out " + out.string(),
                               dir);
  ASSERT_EQ(o.code, 0) << o.err;
  const formica::Registry registry = formica::BuiltinRegistry();
  const formica::WorldSpec w = formica::LoadWorldFile(out.string(), {}, registry);
  const formica::ErrorSpec& e = w.errors;
  ASSERT_TRUE(e.localisation.on && e.travel.on);
  EXPECT_EQ(e.positional_sigma_cells, 0.0);
  EXPECT_NEAR(e.localisation.slope[0], 0.164, 0.06 * 0.164);
  EXPECT_NEAR(e.localisation.slope[1], 0.166, 0.06 * 0.166);
  EXPECT_NEAR(e.localisation.intercept_m[0], -0.153, 0.03);
  EXPECT_NEAR(e.localisation.intercept_m[1], -0.161, 0.03);
  EXPECT_NEAR(e.travel.slope[0], 0.045, 0.006);
  EXPECT_NEAR(e.travel.slope[1], 0.173, 0.06 * 0.173);
  EXPECT_NEAR(e.travel.intercept_m[0], 0.0932, 0.03);
  EXPECT_NEAR(e.travel.intercept_m[1], -0.139, 0.03);
  EXPECT_NEAR(e.detection_miss_rate, 0.45, 0.02);
  ASSERT_TRUE(e.neighbour_miss_given);
  EXPECT_NEAR(e.neighbour_miss_rate, 0.57, 0.02);
  EXPECT_NE(Slurp(out).find("# localisation x: sd = "), std::string::npos) << Slurp(out);
  EXPECT_EQ(w.arena.cells, 250);  // the rest is the --grid world's

  // The same from a measurement made before: compare's emergent.json, by PARAMS/WORLD.
  const Outcome c = RunFormica("compare --params " + src + "/worlds/params/paper-evolved.yaml --worlds " + clean.string() + "," +
                                   known.string() + " --replicates 200 --threads 2 --no-figures --out " + (dir / "cmp").string(),
                               dir);
  ASSERT_EQ(c.code, 0) << c.err;
  const fs::path again = dir / "again.yaml";
  const Outcome r = RunFormica("calibrate --model distance --emergent " + (dir / "cmp" / "emergent.json").string() +
                                   "#paper-evolved/known --grid " + clean.string() + " --out " + again.string(),
                               dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const formica::WorldSpec a = formica::LoadWorldFile(again.string(), {}, registry);
  EXPECT_NEAR(a.errors.localisation.slope[0], e.localisation.slope[0], 1e-5);  // compare's seeds are calibrate's
  EXPECT_NEAR(a.errors.travel.intercept_m[1], e.travel.intercept_m[1], 1e-5);

  // Refused with exit 2, writing nothing: a measurement not in the file (naming those that
  // are), --emergent beside --world, --detection (the sigma model's), nothing to measure.
  const std::string grid = " --grid " + clean.string() + " --out " + (dir / "x.yaml").string();
  const Outcome missing = RunFormica("calibrate --model distance --emergent " + (dir / "cmp" / "emergent.json").string() +
                                         "#paper-evolved/nothing" + grid, dir);
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("known: paper-evolved/clean, paper-evolved/known"), std::string::npos) << missing.err;
  EXPECT_EQ(RunFormica("calibrate --model distance --emergent " + (dir / "cmp" / "emergent.json").string() +
                           "#paper-evolved/known --world " + known.string() + grid, dir).code, 2);
  EXPECT_EQ(RunFormica("calibrate --model distance --detection per-pass --world " + known.string() + " --params " + src +
                           "/worlds/params/paper-evolved.yaml" + grid, dir).code, 2);
  const Outcome none = RunFormica("calibrate --model distance" + grid, dir);
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("--world"), std::string::npos) << none.err;
  // A world without errors has nothing to fit.
  const Outcome flat = RunFormica("calibrate --model distance --world " + clean.string() + " --params " + src +
                                      "/worlds/params/paper-evolved.yaml --replicates 20" + grid, dir);
  EXPECT_EQ(flat.code, 2);
  EXPECT_NE(flat.err.find("localisation_error"), std::string::npos) << flat.err;
  EXPECT_FALSE(fs::exists(dir / "x.yaml"));
}

}  // namespace

namespace {

// A physics world whose evaluations fail while they run (legal at load: a coarse
// step with one solver iteration flips robots over within seconds; at the default
// seed in 40 s it flips one in replicate 0 and in most others).
// The reference's robots on hinges flip at so coarse a step (the fast profile's fail sooner).
const std::string kFlipping =
    " --set physics.profile=reference --set physics.time_step_s=0.1 --set physics.solver_iterations=1 --set evaluation.duration_s=40";

// Tests the one failed-evaluation policy across the commands that evaluate: with the
// default --max-failed 0 each ends with exit code 1 naming the first failure's reason
// (evolve used to exit 0 with "best 0, mean 0"); evaluate still writes its rows; within
// --max-failed the failures are counted and left out of the mean.
TEST(CliTest, FailedEvaluationsEndEveryCommand) {
  const fs::path dir = Scratch();
  const std::string src = FORMICA_SOURCE_DIR;
  const std::string physics = src + "/worlds/paper-physics.yaml", params = src + "/worlds/params/paper-evolved.yaml";
  auto expect_failed = [&](const Outcome& o, const std::string& what) {
    EXPECT_EQ(o.code, 1) << what << ": " << o.err;
    EXPECT_NE(o.err.find("evaluations failed"), std::string::npos) << what << ": " << o.err;
    EXPECT_NE(o.err.find("flipped over"), std::string::npos) << what << ": " << o.err;
  };
  const Outcome ev = RunFormica("evaluate --world " + physics + " --params " + params + " --replicates 2" + kFlipping +
                                    " --out " + (dir / "ev").string(), dir);
  expect_failed(ev, "evaluate");
  EXPECT_EQ(Lines(dir / "ev" / "evaluations.csv"), 3);
  const Outcome evo = RunFormica("evolve --world " + physics + " --population 4 --generations 2 --evaluations 1" + kFlipping +
                                     " --out " + (dir / "evo").string(), dir);
  expect_failed(evo, "evolve");
  EXPECT_EQ(evo.out.find("best"), std::string::npos) << evo.out;
  // The failed generation is not recorded: the table holds the generations before it.
  const auto at = evo.err.find("error: generation ");
  ASSERT_NE(at, std::string::npos) << evo.err;
  const int failed_generation = std::stoi(evo.err.substr(at + 18));
  EXPECT_EQ(fs::exists(dir / "evo" / "generations.csv") ? Lines(dir / "evo" / "generations.csv") : 1, failed_generation);
  expect_failed(RunFormica("compare --params " + params + " --worlds " + physics + "," + physics + " --replicates 2 --no-figures" +
                               kFlipping + " --out " + (dir / "cmp").string(), dir),
                "compare");
  expect_failed(RunFormica("calibrate --world " + physics + " --params " + params + " --grid " + src +
                               "/worlds/paper-grid.yaml --replicates 2" + kFlipping +
                               " --out " + (dir / "cal.yaml").string(), dir),
                "calibrate");
  EXPECT_FALSE(fs::exists(dir / "cal.yaml"));
  const fs::path exp = Write(dir, "exp.yaml", "world: " + physics + "\nreplicates: 1\nga: {population: 4, generations: 1, evaluations: 1}\n"
                             "validation_layouts: 2\nswap_layouts: 2\nconditions:\n  - name: flipping\n    set: {physics.profile: reference, physics.time_step_s: 0.1,"
                             " physics.solver_iterations: 1, evaluation.duration_s: 40}\n");
  expect_failed(RunFormica("experiment " + exp.string() + " --no-figures --out " + (dir / "exp").string(), dir), "experiment");

  // Within the rule: in 20 s the coarse step fails 1 of these 4 evaluations (the last).
  const std::string some = " --set physics.profile=reference --set physics.time_step_s=0.1 --set physics.solver_iterations=1"
                           " --set evaluation.duration_s=20";
  const Outcome allowed = RunFormica("evaluate --world " + physics + " --params " + params + " --replicates 4 --format json"
                                     " --max-failed 0.5" + some, dir);
  ASSERT_EQ(allowed.code, 0) << allowed.err;
  const nlohmann::json j = nlohmann::json::parse(allowed.out);
  EXPECT_EQ(j["n"], 3);
  EXPECT_EQ(j["failed"], 1);
  EXPECT_NE(allowed.err.find("1 of 4 evaluations failed (within --max-failed 0.5)"), std::string::npos) << allowed.err;
  // The failed evaluation's row has a cell for every column (its metrics empty), the
  // header is the same whichever replicate failed, and metric means are by name.
  const Outcome rows = RunFormica("evaluate --world " + physics + " --params " + params + " --replicates 4 --max-failed 0.5" + some +
                                      " --out " + (dir / "rows").string(), dir);
  ASSERT_EQ(rows.code, 0) << rows.err;
  auto cells = [](const std::string& line) {  // CSV cells, quotes respected
    int n = 1;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) ++n;
    }
    return n;
  };
  std::istringstream table(Slurp(dir / "rows" / "evaluations.csv"));
  std::string header, line;
  std::getline(table, header);
  EXPECT_NE(header.find(",tag_passes,"), std::string::npos) << header;
  int row_count = 0, failed_rows = 0;
  while (std::getline(table, line)) {
    ++row_count;
    EXPECT_EQ(cells(line), cells(header)) << line;
    failed_rows += line.find("flipped over") != std::string::npos;
  }
  EXPECT_EQ(row_count, 4);
  EXPECT_EQ(failed_rows, 1);
  const Outcome beyond = RunFormica("evaluate --world " + physics + " --params " + params + " --replicates 4 --max-failed 0.2" + some, dir);
  EXPECT_EQ(beyond.code, 1) << beyond.err;
  EXPECT_NE(beyond.err.find("1 of 4 evaluations failed (more than --max-failed 0.2 allows); first: replicate "), std::string::npos)
      << beyond.err;
}

}  // namespace
