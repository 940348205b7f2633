// Bad input as a hostile user gives it (issue 14): every problem is refused with
// exit code 2 and names where it is (file:line, the --set override or the option).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "tests/app/cli_support.h"
#include "tests/test_worlds.h"

namespace {

namespace fs = std::filesystem;
using formica::testing::LinesOf;
using formica::testing::Outcome;
using formica::testing::RunFormica;
using formica::testing::Slurp;

fs::path Scratch() { return formica::testing::Scratch("input-cli"); }

const std::string kSrc = FORMICA_SOURCE_DIR;
const std::string kGrid = kSrc + "/worlds/paper-grid.yaml";
const std::string kPhysics = kSrc + "/worlds/paper-physics.yaml";
const std::string kParams = kSrc + "/worlds/params/example.yaml";

fs::path Write(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

// Expects exit code 2 and each of `words` in stderr.
void ExpectRefused(const Outcome& o, const std::vector<std::string>& words) {
  EXPECT_EQ(o.code, 2) << o.err;
  for (const std::string& w : words) EXPECT_NE(o.err.find(w), std::string::npos) << "no '" << w << "' in:\n" << o.err;
}

// A short evaluation of `world` (refused input never gets to run it).
std::string Evaluate(const std::string& world, const std::string& extra = "") {
  return "evaluate --world " + world + " --params " + kParams + " --replicates 2 --threads 1 " + extra;
}

// Tests that a key given twice is refused at its second occurrence, for every key
// (top-level and nested) of the shipped grid world (issue 14, defect 11).
TEST(InputCli, EveryDuplicatedKeyOfTheGridWorldIsRefusedAtItsLine) {
  const fs::path dir = Scratch();
  const std::vector<std::string> lines = LinesOf(Slurp(kGrid));
  int keys = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    const auto colon = l.find(':');
    const auto start = l.find_first_not_of(' ');
    if (start == std::string::npos || l[start] == '#' || colon == std::string::npos) continue;
    const std::string key = l.substr(start, colon - start);
    // The copy goes right after the line (a mapping's copy has no children: still a duplicate).
    std::string text;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      text += lines[k] + "\n";
      if (k == i) text += l + "\n";
    }
    const fs::path world = Write(dir / ("dup-" + std::to_string(i) + ".yaml"), text);
    SCOPED_TRACE(key);
    ExpectRefused(RunFormica(Evaluate(world.string()), dir),
                  {world.string() + ":" + std::to_string(i + 2) + ": " + key + ": duplicate key (first given at line " +
                   std::to_string(i + 1) + ")"});
    ++keys;
  }
  EXPECT_GE(keys, 15);
  // The case: the first `engine` no longer wins silently.
  const fs::path both = Write(dir / "engines.yaml", "engine: grid\n" + Slurp(kGrid) + "engine: physics\n");
  ExpectRefused(RunFormica(Evaluate(both.string()), dir), {"engines.yaml:", "engine: duplicate key"});
}

// Tests that a duplicated key is refused in parameter and experiment files as well.
TEST(InputCli, DuplicateKeysInParameterAndExperimentFiles) {
  const fs::path dir = Scratch();
  const fs::path params = Write(dir / "p.yaml", Slurp(kParams) + "search_give_up: 0.5\n");
  ExpectRefused(RunFormica("evaluate --world " + kGrid + " --params " + params.string() + " --replicates 2", dir),
                {"p.yaml:", "search_give_up: duplicate key"});
  const fs::path exp = Write(dir / "e.yaml", "world: " + kGrid + "\nseed: 1\nseed: 2\nconditions: [{name: a}]\n");
  ExpectRefused(RunFormica("validate " + exp.string(), dir), {"e.yaml:3: seed: duplicate key (first given at line 2)"});
}

// Tests that every --set of an unknown key, under every mapping of the grid and the
// physics world, names the override, not the file (issue 14, defect 13).
TEST(InputCli, EverySetOfAnUnknownKeyNamesTheOverride) {
  const fs::path dir = Scratch();
  for (const std::string& world : {kGrid, kPhysics}) {
    std::vector<std::string> paths;
    formica::testing::MappingPaths(YAML::LoadFile(world), "", paths);
    ASSERT_GE(paths.size(), 5u);
    for (const std::string& p : paths) {
      for (const std::string& key : {std::string("bogus"), std::string("bogus.key")}) {
        const std::string set = (p.empty() ? "" : p + ".") + key + "=1";
        const std::string field = (p.empty() ? "" : p + ".") + "bogus";
        SCOPED_TRACE(set);
        const Outcome o = RunFormica(Evaluate(world, "--set " + set), dir);
        ExpectRefused(o, {"--set " + set + ": " + field + ": unknown key"});
        EXPECT_EQ(o.err.find(world + ":"), std::string::npos) << o.err;
      }
    }
  }
}

// Tests that every command refuses a seed outside [0, 2^64 - 1] with exit 2, naming
// --seed, where CLI11 wrapped -1 to 2^64 - 1 (issue 14, defect 10).
TEST(InputCli, EveryCommandRefusesAnOutOfRangeSeed) {
  const fs::path dir = Scratch();
  const std::string out = (dir / "out").string();
  const std::vector<std::string> commands = {
      "evaluate --world " + kGrid + " --params " + kParams,
      "evolve --world " + kGrid + " --out " + out,
      "compare --worlds " + kGrid + "," + kGrid + " --params " + kParams + " --out " + out,
      "calibrate --world " + kPhysics + " --params " + kParams + " --out " + out + ".yaml",
      "render --world " + kPhysics + " --params " + kParams + " --out " + out + ".png",
      "experiment " + kSrc + "/tests/testdata/tiny-experiment.yaml --out " + out,
      "validate " + kGrid,
  };
  for (const std::string& c : commands) {
    for (const char* seed : {"-1", "18446744073709551616"}) {
      SCOPED_TRACE(c + " --seed " + seed);
      ExpectRefused(RunFormica(c + " --seed " + seed, dir), {"--seed"});
      EXPECT_FALSE(fs::exists(out));
    }
  }
  // The ends of the range are accepted.
  EXPECT_EQ(RunFormica("evaluate --world " + kGrid + " --params " + kParams +
                           " --replicates 2 --set evaluation.ticks=10 --seed 18446744073709551615", dir).code, 0);
}

// Tests that an unknown command is named with the known ones (issue 14, defect 19).
TEST(InputCli, AnUnknownCommandIsNamed) {
  const fs::path dir = Scratch();
  ExpectRefused(RunFormica("bogus", dir), {"unknown command 'bogus'", "known: evaluate, evolve"});
  ExpectRefused(RunFormica("bogus --world x", dir), {"unknown command 'bogus'"});
}

// Tests that the YAML parser's depth limit reads as that, with the line (defect 19).
TEST(InputCli, DeepNestingIsNamed) {
  const fs::path dir = Scratch();
  const fs::path deep = Write(dir / "deep.yaml", "engine: grid\nname: " + std::string(500, '[') + std::string(500, ']') + "\n");
  ExpectRefused(RunFormica("validate " + deep.string(), dir), {"deep.yaml:2: nested more than", "levels deep"});
}

// Tests that random-walk parameters in a CPFA world are refused as that, with or
// without a `controller:` key (defect 19).
TEST(InputCli, ParametersOfAnotherControllerAreNamed) {
  const fs::path dir = Scratch();
  const fs::path keyless = Write(dir / "walk.yaml", "search_give_up: 0.002\nturn_sigma: 0.3\n");
  for (const std::string& p : {kSrc + "/worlds/params/random-walk.yaml", keyless.string()}) {
    const Outcome o = RunFormica("evaluate --world " + kGrid + " --params " + p + " --replicates 2", dir);
    ExpectRefused(o, {p + ":", "controller 'formica.random_walk'", "the world uses 'formica.cpfa'"});
    EXPECT_EQ(o.err.find("unknown key"), std::string::npos) << o.err;
  }
}

// Tests that input files that are not regular or too large are refused as that, exit
// 2, whichever reader takes them (issue 14, defect 18).
TEST(InputCli, InputFilesMustBeRegularAndSmall) {
  const fs::path dir = Scratch();
  const fs::path big = Write(dir / "big.yaml", "engine: grid\n");
  fs::resize_file(big, (std::uintmax_t{16} << 20) + 1);
  for (const std::string& bad : {std::string("/dev/zero"), dir.string(), big.string()}) {
    const std::string words = bad == big.string() ? "larger than 16 MiB" : "not a regular file";
    SCOPED_TRACE(bad);
    ExpectRefused(RunFormica(Evaluate(bad), dir), {bad + ": ", words});
    ExpectRefused(RunFormica("evaluate --world " + kGrid + " --params " + bad, dir), {bad + ": ", words});
    ExpectRefused(RunFormica("validate " + bad, dir), {bad + ": ", words});
    ExpectRefused(RunFormica("experiment " + bad + " --out " + (dir / "x").string(), dir), {bad + ": ", words});
  }
  const fs::path urdf = dir / "big.urdf";
  fs::copy_file(big, urdf);
  ExpectRefused(RunFormica("validate " + urdf.string(), dir), {urdf.string() + ": ", "larger than 16 MiB"});
}

// Tests that an override of one sigma reading replaces the file's other, by --set and
// by an experiment's condition, and gives the result of the same sigma in the other
// reading; both in one file stays an error at its line (issue 14, defect 14).
TEST(InputCli, AnOverrideOfOneSigmaReadingReplacesTheOther) {
  const fs::path dir = Scratch();
  auto mean = [&](const std::string& set) {
    const Outcome o = RunFormica(Evaluate(kGrid, "--set evaluation.ticks=200 --format json --set " + set), dir);
    EXPECT_EQ(o.code, 0) << o.err;
    return o.out;
  };
  // 0.45 m is 4.05 cells of 10/90 m.
  const std::string metres = mean("errors.positional_sigma_m=0.45");
  EXPECT_FALSE(metres.empty());
  // The results (the JSON up to the file names and the wall time).
  const auto numbers = [](const std::string& json) { return json.substr(0, json.find(",\"params\"")); };
  EXPECT_EQ(numbers(metres), numbers(mean("errors.positional_sigma_cells=4.05")));
  EXPECT_NE(numbers(metres), numbers(mean("errors.positional_sigma_cells=0")));
  const fs::path both = Write(dir / "both.yaml", Slurp(kGrid) + "  positional_sigma_m: 0.1\n");
  ExpectRefused(RunFormica(Evaluate(both.string()), dir), {"both.yaml:", "errors.positional_sigma_m: set exactly one"});
  // An experiment's condition that sets metres on the grid world (which sets cells).
  const fs::path exp = Write(dir / "e.yaml", "world: " + kGrid + "\nconditions:\n  - name: metres\n    set: {errors.positional_sigma_m: 0.45}\n");
  const Outcome v = RunFormica("validate " + exp.string(), dir);
  EXPECT_EQ(v.code, 0) << v.err;
}

// Tests that validate refuses the grid's measured error model where it is bad, with
// exit 2 at the file:line of the bad value (issue 17): a negative slope, a list of the
// wrong length, a sigma above 0 beside a model, and any of its keys in a physics world.
TEST(InputCli, TheMeasuredErrorModelIsRefusedWhereBadAtItsLine) {
  const fs::path dir = Scratch();
  const std::string grid = Slurp(kGrid);  // its errors section is last
  const int after = static_cast<int>(std::count(grid.begin(), grid.end(), '\n'));
  struct Case {
    std::string name, text;
    int line;
    std::string words;
  };
  const std::vector<Case> cases = {
      {"slope", grid + "  localisation:\n    slope: [-0.1, 0.1]\n    intercept_m: [0, 0]\n", after + 2,
       "errors.localisation.slope[0]: must be >= 0"},
      {"length", grid + "  travel:\n    slope: [0.1, 0.1]\n    intercept_m: [0.05]\n", after + 3,
       "errors.travel.intercept_m: must be a list of two numbers"},
      {"sigma", "engine: grid\nerrors:\n  positional_sigma_cells: 2\n  travel: {slope: [0.1, 0.1], intercept_m: [0, 0]}\n", 3,
       "cannot be combined"},
      {"miss", grid + "  neighbour_miss_rate: 1.2\n", after + 1, "errors.neighbour_miss_rate: must be in [0, 1)"},
      {"bias-scale", grid + "  robot_bias:\n    scale_sd: -0.1\n", after + 2,
       "errors.robot_bias.scale_sd: must be >= 0 and <= 0.5"},
      {"bias-heading", grid + "  robot_bias: {heading_sd_deg: 60}\n", after + 1,
       "errors.robot_bias.heading_sd_deg: must be >= 0 and <= 45 deg"},
      {"bias-type", grid + "  robot_bias: {scale_sd: wide}\n", after + 1, "errors.robot_bias.scale_sd"},
      {"bias-key", grid + "  robot_bias: {scale: 0.1}\n", after + 1, "errors.robot_bias.scale: unknown key"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string file = Write(dir / (c.name + ".yaml"), c.text).string();
    formica::testing::ExpectValidateRefuses(dir, file, c.line, {c.words});
  }
  // The measured model is the grid's: the physics engine refuses it at its key.
  std::string physics = Slurp(kPhysics);
  const std::string at = "  detection_miss_rate: 0\n";
  const std::size_t pos = physics.find(at);
  ASSERT_NE(pos, std::string::npos);
  physics.insert(pos + at.size(), "  neighbour_miss_rate: 0.5\n");
  const int line = static_cast<int>(std::count(physics.begin(), physics.begin() + static_cast<long>(pos + at.size()), '\n')) + 1;
  const std::string file = Write(dir / "physics.yaml", formica::testing::WithAbsoluteModel(physics)).string();
  formica::testing::ExpectValidateRefuses(dir, file, line, {"errors.neighbour_miss_rate", "grid's measured error model"});
  // And so the robots' constant bias (the physics world's biases emerge from its mechanisms).
  std::string biased = Slurp(kPhysics);
  biased.insert(pos + at.size(), "  robot_bias: {scale_sd: 0.1}\n");
  const std::string file2 = Write(dir / "physics-bias.yaml", formica::testing::WithAbsoluteModel(biased)).string();
  formica::testing::ExpectValidateRefuses(dir, file2, line, {"errors.robot_bias.scale_sd", "grid's measured error model"});
}

// Tests that validate says which kind it took each file as and why, and refuses
// files it cannot tell (a misspelt engine, an empty file, keys of no kind) with the
// keys it saw (issue 14, defect 12).
TEST(InputCli, ValidateSaysWhichKindAndWhy) {
  const fs::path dir = Scratch();
  // (random-walk.yaml first: after the CPFA world it would be checked against the CPFA.)
  const Outcome ok = RunFormica("validate " + kSrc + "/worlds/params/random-walk.yaml " + kGrid + " " + kParams + " " + kSrc +
                                    "/worlds/experiments/paper.yaml " + kSrc + "/models/iant/iant.urdf",
                                dir);
  EXPECT_EQ(ok.code, 0) << ok.err;
  for (const char* w : {"paper-grid.yaml: ok, checked as a world file (it has an `engine` key)",
                        "example.yaml: ok, checked as a parameter file", "random-walk.yaml: ok, checked as a parameter file",
                        "paper.yaml: ok, checked as an experiment file", "iant.urdf: ok, checked as a URDF"}) {
    EXPECT_NE(ok.out.find(w), std::string::npos) << w << " not in\n" << ok.out;
  }
  std::string misspelt = Slurp(kGrid);
  misspelt.replace(misspelt.find("engine:"), 7, "engin:");
  const fs::path typo = Write(dir / "typo.yaml", misspelt);
  ExpectRefused(RunFormica("validate " + typo.string(), dir),
                {"typo.yaml: cannot tell what kind of file this is", "keys: name, engin, arena"});
  ExpectRefused(RunFormica("validate " + Write(dir / "empty.yaml", "# nothing\n").string(), dir),
                {"empty.yaml: cannot tell what kind of file this is: it is empty"});
  ExpectRefused(RunFormica("validate " + Write(dir / "list.yaml", "- 1\n").string(), dir),
                {"list.yaml: cannot tell", "not a mapping"});
  // An experiment without conditions is checked as one (and its problem named).
  const fs::path noconds = Write(dir / "noconds.yaml", "world: " + kGrid + "\n");
  ExpectRefused(RunFormica("validate " + noconds.string(), dir),
                {"noconds.yaml: checked as an experiment file (it has a `world` key)", "conditions: missing required field"});
}

// Tests that a parameter file for another controller than the world's is refused in
// evaluate, compare and render, and by validate after that world, at its `controller:`
// key's line and naming both controllers and the world's file, never as unknown keys;
// alone it validates against the controller it names (issue 19).
TEST(InputCli, ParametersForAnotherControllerNameBothAndTheWorld) {
  const fs::path dir = Scratch();
  const std::string walk = kSrc + "/worlds/params/random-walk.yaml";
  const std::vector<std::string> words = {
      "random-walk.yaml:2: controller: parameters are for controller 'formica.random_walk', the world uses "
      "'formica.cpfa' (" + kGrid + ")"};
  for (const std::string& args :
       {"evaluate --world " + kGrid + " --params " + walk + " --replicates 1 --threads 1",
        "validate " + kGrid + " " + walk}) {
    const Outcome o = RunFormica(args, dir);
    ExpectRefused(o, words);
    EXPECT_EQ(o.err.find("unknown key"), std::string::npos) << o.err;
  }
  const Outcome render = RunFormica("render --world " + kPhysics + " --params " + walk + " --out " + (dir / "r.png").string(), dir);
  ExpectRefused(render, {"random-walk.yaml:2: controller: parameters are for controller 'formica.random_walk'",
                         "(" + kPhysics + ")"});
  // compare is the exception: it runs each file with the controller the file is for
  // (CliTest.CompareCanPairControllers).
  const Outcome cmp = RunFormica("compare --worlds " + kGrid + "," + Write(dir / "grid2.yaml", Slurp(kGrid)).string() +
                                     " --params " + walk + " --replicates 2 --threads 1 --no-figures --out " + (dir / "c").string(),
                                 dir);
  EXPECT_EQ(cmp.code, 0) << cmp.err;
  EXPECT_NE(Slurp(dir / "c" / "report.md").find("controller formica.random_walk"), std::string::npos);
  // Naming a controller that is not registered says so (a plug-in not loaded).
  const fs::path other = Write(dir / "ddsa.yaml", "controller: x.ddsa\ngap: 1\n");
  ExpectRefused(RunFormica("validate " + kGrid + " " + other.string(), dir),
                {"ddsa.yaml:1: controller: parameters are for controller 'x.ddsa'", "no controller 'x.ddsa' is registered"});
  // Alone, or after a world of the random walk, it is fine.
  EXPECT_EQ(RunFormica("validate " + walk, dir).code, 0) << walk;
  std::string text = Slurp(kGrid);
  text.replace(text.find("formica.cpfa"), 12, "formica.random_walk");
  const fs::path walk_world = Write(dir / "walk-world.yaml", text);
  const Outcome after = RunFormica("validate " + walk_world.string() + " " + walk, dir);
  EXPECT_EQ(after.code, 0) << after.err;
  EXPECT_NE(after.out.find("random-walk.yaml: ok, checked as a parameter file for the controller of " +
                           walk_world.string() + " (formica.random_walk)"),
            std::string::npos)
      << after.out;
}

// Tests that validate lists every problem of parameter and experiment files, not the
// first (issue 14, defect 20).
TEST(InputCli, ValidateListsEveryProblemOfParameterAndExperimentFiles) {
  const fs::path dir = Scratch();
  std::string text = Slurp(kParams);
  text.replace(text.find("search_give_up:"), 15, "search_giveup:");
  const fs::path params = Write(dir / "p.yaml", text + "bogus: 1\n");
  const Outcome p = RunFormica("validate " + params.string(), dir);
  ExpectRefused(p, {"search_giveup: unknown key", "bogus: unknown key", "search_give_up: missing required field"});
  const fs::path exp = Write(dir / "e.yaml",
                             "world: " + kGrid + "\nseed: -1\nreplicates: 0\nga: {population: 0, mutation_rate: 2}\n"
                             "conditions:\n  - name: a\n    set: {errors.detection_miss_rate: 3}\n  - name: b\n"
                             "curves: [nope]\n");
  const Outcome e = RunFormica("validate " + exp.string(), dir);
  ExpectRefused(e, {"e.yaml:2: seed: must be in [0, ", "e.yaml:3: replicates", "e.yaml:4: ga.population",
                    "e.yaml:4: ga.mutation_rate", "e.yaml:6: conditions[0]", "e.yaml:9: curves[0]: no condition named 'nope'"});
}

// Tests that a physics world without a sensing section whose control rate does not
// divide into time steps is blamed on the rate, not on the missing section, and that
// the camera's rate does not bind the footprint detector (issue 14, defect 6).
TEST(InputCli, RatesThatDoNotDivideAreBlamedOnTheRate) {
  const fs::path dir = Scratch();
  std::string text = Slurp(kPhysics);
  text = text.substr(0, text.find("\nsensing:")) + "\n";  // sensing is the file's last section
  text = formica::testing::WithAbsoluteModel(text);
  auto with_rate = [&](const std::string& rate, const std::string& extra) {
    std::string t = text;
    t.replace(t.find("control_rate_hz: 10"), 19, "control_rate_hz: " + rate);
    return Write(dir / ("rate-" + rate + (extra.empty() ? "" : "-camera") + ".yaml"), t + extra).string();
  };
  const std::string seven = with_rate("7", "");
  const Outcome o7 = RunFormica("validate " + seven, dir);
  ExpectRefused(o7, {seven + ":", ": robot.control_rate_hz: the control period of robot.control_rate_hz (7 Hz)",
                     "whole number of physics.time_step_s"});
  EXPECT_EQ(o7.err.find("missing required field"), std::string::npos) << o7.err;
  const Outcome o15 = RunFormica("validate " + with_rate("15", ""), dir);
  EXPECT_EQ(o15.code, 0) << o15.err;
  const std::string camera = with_rate("15", "sensing: {detector: camera}\n");
  ExpectRefused(RunFormica("validate " + camera, dir),
                {camera + ":", ": robot.control_rate_hz: sensing.camera.rate_hz (10 Hz, the default) must divide"});
}


// Settings that cannot work are refused before any run (issue 33, class 7 and 10): a
// sweep's values equal as numbers however written, conditions that change the controller,
// a controller with nothing to evolve, and calibrate writing over one of its inputs.
TEST(InputCli, ImpossibleRunsAreRefusedBeforeTheyStart) {
  const fs::path dir = Scratch();
  const std::string head = "name: t\nworld: " + kGrid + "\nseed: 1\nreplicates: 1\nga: {population: 6, generations: 1, evaluations: 1}\n"
                           "validation_layouts: 2\nswap_layouts: 2\n";
  const fs::path equal = Write(dir / "equal.yaml", head + "conditions:\n  - sweep: errors.detection_miss_rate\n    values: [0.1, 0.10, 1e-1]\n");
  const Outcome e = RunFormica("experiment " + equal.string() + " --out " + (dir / "e").string(), dir);
  ExpectRefused(e, {"equal.yaml:10", "the value 0.10 equals 0.1, given before in this sweep"});
  EXPECT_FALSE(fs::exists(dir / "e"));
  const fs::path other = Write(dir / "other.yaml", head + "conditions:\n  - name: cpfa\n  - name: walk\n    set: {robots.controller: formica.random_walk}\n");
  const Outcome c = RunFormica("experiment " + other.string() + " --out " + (dir / "c").string(), dir);
  ExpectRefused(c, {"other.yaml:10", "this condition runs controller 'formica.random_walk', the first runs 'formica.cpfa'"});
  // calibrate's --out is one of its inputs: refused, the input untouched.
  const fs::path grid = Write(dir / "grid.yaml", Slurp(kGrid));
  const std::string before = Slurp(grid);
  const Outcome k = RunFormica("calibrate --world " + kPhysics + " --params " + kParams + " --grid " + grid.string() +
                                   " --replicates 1 --out " + grid.string(),
                               dir);
  ExpectRefused(k, {"--out", "is the --grid file", "calibrate would replace its own input"});
  EXPECT_EQ(Slurp(grid), before);
}

// calibrate --model distance keeps what it measured before it fits (a failed fit costs no
// rerun), and a measurement given back with --emergent is checked like any input
// (issue 33, classes 10 and 15).
TEST(InputCli, CalibrateKeepsItsMeasurementAndChecksOneGiven) {
  const fs::path dir = Scratch();
  const fs::path out = dir / "cal.yaml";
  const Outcome o = RunFormica("calibrate --model distance --world iant --params example --grid iant-grid --replicates 1 "
                               "--set evaluation.duration_s=60 --out " + out.string(),
                               dir);
  ExpectRefused(o, {"measure more evaluations", "the measurement is kept in " + out.string() + ".emergent.json"});
  EXPECT_FALSE(fs::exists(out));
  const std::string kept = Slurp(out.string() + ".emergent.json");
  ASSERT_NE(kept.find("\"emergent\""), std::string::npos) << kept;
  // Given back, edited to impossible values: refused naming the key.
  auto edited = [&](const std::string& from, const std::string& to, const std::string& name) {
    std::string text = kept;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return Write(dir / name, text);
  };
  const std::string p_key = "\"tag_detection_probability\": ";
  const std::size_t at = kept.find(p_key);
  ASSERT_NE(at, std::string::npos);
  const std::string p_value = kept.substr(at, kept.find_first_of(",\n", at) - at);
  const fs::path bad_p = edited(p_value, p_key + "1.5", "p.json");
  const std::string sd_key = "\"sd_x_m\": ";
  const std::size_t sd_at = kept.find(sd_key);
  ASSERT_NE(sd_at, std::string::npos);
  const fs::path bad_sd = edited(kept.substr(sd_at, kept.find_first_of(",\n", sd_at) - sd_at), sd_key + "-1", "sd.json");
  for (const auto& [file, words] : {std::pair<fs::path, std::vector<std::string>>{bad_sd, {"localisation_error bin 0", "sd -1 m is not a standard deviation"}},
                                    {bad_p, {"tag_detection_probability", "1.5 is not a probability"}}}) {
    SCOPED_TRACE(file.string());
    std::string text = Slurp(file);
    // Enough events in every bin for the fit, so that the check, not the fit, refuses it.
    for (std::size_t k = text.find("\"n\": "); k != std::string::npos; k = text.find("\"n\": ", k + 1)) {
      text.replace(k, text.find_first_of(",\n", k) - k, "\"n\": 1000");
    }
    Write(file, text);
    const Outcome g = RunFormica("calibrate --model distance --emergent " + file.string() + " --grid iant-grid --out " +
                                     (dir / "g.yaml").string(),
                                 dir);
    ExpectRefused(g, words);
  }
}
// Tests that a check joining two keys blames the --set that broke it, not the key that the
// file gives and the override made impossible (issue 33, class 15); with both in the file it
// stays at the file's line.
TEST(InputCli, CrossKeyChecksBlameTheSetThatBrokeThem) {
  const fs::path dir = Scratch();
  const std::string iant = kSrc + "/worlds/iant.yaml";
  auto run = [&](const std::string& world, const std::string& sets) {
    return RunFormica("evaluate --world " + world + " --params " + kParams + " --replicates 1 " + sets, dir);
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {kGrid + "|--set arena.cells=10", "--set arena.cells=10: arena.cells: 10 cells leave the nest cell [45, 45]"},
      {kGrid + "|--set arena.cells=12 --set nest.cell=[5,5]", "--set arena.cells=12: arena.cells: a layout of 256"},
      {iant + "|--set robot.search_speed_m_s=10", "--set robot.search_speed_m_s=10: robot.search_speed_m_s: 10 m/s"},
      {iant + "|--set robot.travel_speed_m_s=10", "--set robot.travel_speed_m_s=10: robot.travel_speed_m_s: 10 m/s"},
      {iant + "|--set sensing.range.max_m=0.1", "--set sensing.range.max_m=0.1: sensing.range.max_m:"},
      {iant + "|--set sensing.range.avoid_distance_m=5", "--set sensing.range.avoid_distance_m=5: sensing.range.avoid_distance_m:"},
  };
  for (const auto& [what, words] : cases) {
    SCOPED_TRACE(what);
    const std::size_t bar = what.find('|');
    ExpectRefused(run(what.substr(0, bar), what.substr(bar + 1)), {words});
  }
  // Both keys in the file: the file's line of the key the check reads.
  std::string text = Slurp(kGrid);
  text.replace(text.find("cells: 90"), 9, "cells: 10");
  const fs::path small = Write(dir / "small.yaml", text);
  ExpectRefused(RunFormica("evaluate --world " + small.string() + " --params " + kParams, dir),
                {"small.yaml:", "nest.cell: must lie on the arena's lattice 0..9"});
}

}  // namespace
