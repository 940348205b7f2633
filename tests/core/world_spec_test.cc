#include "core/world_spec.h"

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/test_worlds.h"

namespace formica {
namespace {

using testing::DefaultGridWorld;
using testing::kPaperGridYaml;
using testing::TestRegistry;

WorldSpec Read(const std::string& yaml) {
  return ReadWorldSpec(ConfigNode::LoadString(yaml, "w.yaml"), TestRegistry());
}

// Expects reading `yaml` to fail with one error at `location` on `field`.
void ExpectError(const std::string& yaml, const std::string& location, const std::string& field,
                 const std::string& words) {
  try {
    Read(yaml);
    FAIL() << "no error for " << field;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.location(), location) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

// Tests that an unknown engine is the one problem of a world whose keys are otherwise fine:
// a grid-only key is not judged against an engine the file does not have.
TEST(WorldSpecTest, AnUnknownEngineJudgesNoKeysEngine) {
  try {
    Read("engine: warp\nerrors:\n  localisation: {slope: [0.1, 0.1], intercept_m: [0, 0]}\n");
    FAIL() << "an unknown engine was accepted";
  } catch (const ConfigErrors& e) {
    FAIL() << "more than the engine refused: " << e.what();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "engine") << e.what();
    EXPECT_NE(std::string(e.what()).find("unknown engine 'warp'"), std::string::npos) << e.what();
  }
}

// Tests that the paper's world reads with the study's values.
TEST(WorldSpecTest, PaperWorldDefaults) {
  const WorldSpec w = DefaultGridWorld();
  EXPECT_EQ(w.engine_id, "grid");
  EXPECT_EQ(w.arena.cells, 90);
  EXPECT_EQ(w.arena.nest, (Cell{45, 45}));
  EXPECT_EQ(w.robots, 6);
  EXPECT_NEAR(w.duration_s, 1800.0, 1e-9);
  EXPECT_EQ(w.layout->resource_count(), 256);
  EXPECT_NEAR(w.arena.cell_m(), 10.0 / 90.0, 1e-15);
}

// Tests both readings of positional sigma: cells directly, metres converted by the cell size.
TEST(WorldSpecTest, SigmaReadings) {
  const WorldSpec cells = DefaultGridWorld({"errors.positional_sigma_cells=4.5"});
  EXPECT_DOUBLE_EQ(cells.errors.positional_sigma_cells, 4.5);
  EXPECT_EQ(cells.errors.sigma_reading, ErrorSpec::SigmaReading::kCells);
  const WorldSpec metres = Read(R"(
engine: grid
errors: {positional_sigma_m: 0.45}
)");
  EXPECT_NEAR(metres.errors.positional_sigma_cells, 0.45 / (10.0 / 90.0), 1e-12);
  EXPECT_EQ(metres.errors.sigma_reading, ErrorSpec::SigmaReading::kMetres);
}

// Tests that setting both sigma keys is an error naming the second.
TEST(WorldSpecTest, BothSigmaKeysRefused) {
  ExpectError("engine: grid\nerrors:\n  positional_sigma_cells: 1\n  positional_sigma_m: 0.1\n",
              "w.yaml:4", "errors.positional_sigma_m", "exactly one");
}

// Tests the bad values: negative, NaN, out of range, wrong type, unknown key.
TEST(WorldSpecTest, BadValuesNameLineAndField) {
  ExpectError("engine: grid\nerrors:\n  positional_sigma_cells: -1\n", "w.yaml:3",
              "errors.positional_sigma_cells", ">= 0");
  ExpectError("engine: grid\nerrors:\n  detection_miss_rate: .nan\n", "w.yaml:3",
              "errors.detection_miss_rate", "finite");
  ExpectError("engine: grid\nerrors:\n  detection_miss_rate: 1.0\n", "w.yaml:3",
              "errors.detection_miss_rate", "[0, 1)");
  ExpectError("engine: grid\nrobots:\n  count: six\n", "w.yaml:3", "robots.count", "integer");
  ExpectError("engine: grid\narena:\n  cells: 90\n  sise_m: 10\n", "w.yaml:4", "arena.sise_m",
              "unknown key");
  ExpectError("engine: grid\nlayout: {type: spiral}\n", "w.yaml:2", "layout.type", "unknown layout");
  ExpectError("engine: warp\n", "w.yaml:1", "engine", "unknown engine");
  ExpectError("arena: {cells: 90}\n", "w.yaml:1", "engine", "missing required field");
  ExpectError("engine: grid\nnest: {cell: [45, 95]}\n", "w.yaml:2", "nest.cell", "lattice");
}

// Tests that a file with several problems reports every one of them.
TEST(WorldSpecTest, EveryProblemReported) {
  try {
    Read("engine: grid\nrobots: {count: -2}\nerrors: {detection_miss_rate: 3, positional_sigma_cells: -1}\nextra: 1\n");
    FAIL();
  } catch (const ConfigErrors& e) {
    EXPECT_EQ(e.errors().size(), 4u) << e.what();
  }
}

// Tests that a duration that is not a whole number of ticks is refused by the grid.
TEST(WorldSpecTest, GridNeedsWholeTicks) {
  ExpectError("engine: grid\nevaluation: {duration_s: 100.1}\n", "w.yaml:2", "evaluation.duration_s",
              "whole ticks");
  const WorldSpec w = Read("engine: grid\nevaluation: {duration_s: 1800}\n");
  EXPECT_NEAR(w.duration_s, 1800, 1e-9);
}

// Tests that a missing world file is a clear error naming it.
TEST(WorldSpecTest, MissingFile) {
  try {
    LoadWorldFile("/no/such/world.yaml", {}, TestRegistry());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.location(), "/no/such/world.yaml");
  }
}

// Tests that the shipped paper world loads and matches the inline default.
TEST(WorldSpecTest, ShippedPaperWorld) {
  const WorldSpec w = LoadWorldFile(FORMICA_SOURCE_DIR "/worlds/paper-grid.yaml", {}, TestRegistry());
  EXPECT_EQ(w.robots, 6);
  EXPECT_EQ(w.layout->resource_count(), 256);
  EXPECT_NEAR(w.duration_s, 1800, 1e-9);
  EXPECT_NE(w.hash, 0u);
}

// Tests that --set of the evaluation's length replaces the file's other way of writing
// it (the grid world says ticks; compare sets duration_s on every world).
TEST(WorldSpecTest, AnOverriddenLengthReplacesTheFilesOther) {
  const WorldSpec w = LoadWorldFile(FORMICA_SOURCE_DIR "/worlds/paper-grid.yaml",
                                    {ConfigOverride::Parse("evaluation.duration_s=60")}, TestRegistry());
  EXPECT_NEAR(w.duration_s, 60, 1e-9);
  EXPECT_THROW(LoadWorldFile(FORMICA_SOURCE_DIR "/worlds/paper-grid.yaml",
                             {ConfigOverride::Parse("evaluation.duration_s=60"), ConfigOverride::Parse("evaluation.ticks=10")},
                             TestRegistry()),
               ConfigError);
}


// ---- issue 14: every world that loads can run ----

// The one problem a --set (or the file) gives the world at `file`, or a failure.
ConfigError LoadError(const std::string& file, const std::vector<std::string>& sets) {
  std::vector<ConfigOverride> o;
  for (const std::string& s : sets) o.push_back(ConfigOverride::Parse(s));
  try {
    LoadWorldFile(file, o, TestRegistry());
  } catch (const ConfigError& e) {
    return e.problems().front();  // the first of several, or the one
  }
  ADD_FAILURE() << "no error for " << (sets.empty() ? file : sets.front());
  return ConfigError("", "", "");
}

const std::string kGrid = FORMICA_SOURCE_DIR "/worlds/paper-grid.yaml";
const std::string kPhysics = FORMICA_SOURCE_DIR "/worlds/paper-physics.yaml";

// Expects the world at `file` with `sets` refused on `field`, located at the first
// override (or at `location` when given), the message holding `words`.
void ExpectRefused(const std::string& file, const std::vector<std::string>& sets, const std::string& field,
                   const std::string& words, const std::string& location = "") {
  const ConfigError e = LoadError(file, sets);
  EXPECT_EQ(e.field(), field) << e.what();
  EXPECT_EQ(e.location(), location.empty() ? "--set " + sets.front() : location) << e.what();
  EXPECT_NE(e.message().find(words), std::string::npos) << e.what();
}

// Tests that evaluation lengths that round to no tick or step, or overflow the tick
// counters, are refused at load naming the key and the bound (issue 14, defect 1).
TEST(WorldBounds, LengthsThatRoundToNothingOrOverflowAreRefused) {
  ExpectRefused(kGrid, {"evaluation.duration_s=1e300"}, "evaluation.duration_s", "<= 1e+07 s");
  ExpectRefused(kGrid, {"evaluation.duration_s=1e-7"}, "evaluation.duration_s", "at least one tick");
  ExpectRefused(kGrid, {"evaluation.ticks=9223372036854775807"}, "evaluation.ticks", "[1, 37500000]");
  ExpectRefused(kGrid, {"evaluation.ticks=37500001"}, "evaluation.ticks", "[1, 37500000]");
  ExpectRefused(kPhysics, {"evaluation.duration_s=1e300"}, "evaluation.duration_s", "<= 1e+07 s");
  ExpectRefused(kPhysics, {"evaluation.duration_s=1e-8"}, "evaluation.duration_s", "at least one control period");
  // A file's own value is located at its line.
  ExpectError("engine: grid\nevaluation:\n  ticks: 0\n", "w.yaml:3", "evaluation.ticks", "[1, 37500000]");
  // The longest grid evaluation still loads.
  EXPECT_NO_THROW(LoadWorldFile(kGrid, {ConfigOverride::Parse("evaluation.ticks=37500000")}, TestRegistry()));
}

// Tests that the physics time step and the steps of an evaluation are bounded, each
// error giving the bound (issue 14, defect 16).
TEST(WorldBounds, PhysicsTimeStepAndStepCountAreBounded) {
  ExpectRefused(kPhysics, {"physics.time_step_s=1e-7"}, "physics.time_step_s", ">= 1e-04 and <= 0.1");
  ExpectRefused(kPhysics, {"physics.time_step_s=0.5"}, "physics.time_step_s", ">= 1e-04 and <= 0.1");
  ExpectRefused(kPhysics, {"robot.control_rate_hz=1e-9"}, "robot.control_rate_hz", ">= 0.1");
  // 1e7 s at 60 steps a second: 6e8 steps.
  ExpectRefused(kPhysics, {"evaluation.duration_s=1e7"}, "evaluation.duration_s", "at most 1e+08 steps");
  ExpectRefused(kPhysics, {"evaluation.duration_s=1e12"}, "evaluation.duration_s", "<= 1e+07 s");
}

// Tests that a camera rate is only checked against the control rate where the camera
// detector runs, and that its error names the rates, not a missing section (defect 6).
TEST(WorldBounds, RatesThatDoNotDivideAreBlamedOnTheRates) {
  // No sensing section in play: the footprint detector never uses the camera rate.
  EXPECT_NO_THROW(LoadWorldFile(kPhysics, {ConfigOverride::Parse("robot.control_rate_hz=15"),
                                           ConfigOverride::Parse("physics.time_step_s=0.022222222222222223")},
                                TestRegistry()));
  const ConfigError e = LoadError(kPhysics, {"sensing.detector=camera", "robot.control_rate_hz=15",
                                             "physics.time_step_s=0.022222222222222223"});
  // The camera rate is the default, so the rate the file sets is blamed.
  EXPECT_EQ(e.field(), "robot.control_rate_hz") << e.what();
  EXPECT_NE(e.message().find("must divide robot.control_rate_hz (15 Hz)"), std::string::npos) << e.what();
}

// Tests that layouts whose sizes overflow, or that hold more resources than the
// lattice can take, are refused at load with the count and the capacity (defects 4, 5).
TEST(WorldBounds, LayoutsThatCannotBePlacedAreRefusedAtLoad) {
  ExpectError("engine: grid\nlayout:\n  piles: [{count: 30000, size: 100000}]\n", "w.yaml:3", "layout.piles[0]",
              "3000000064 resources so far; at most 50000000");
  ExpectError("engine: grid\nlayout:\n  piles: [{count: 100000, size: 100000}]\n", "w.yaml:3", "layout.piles[0]",
              "10000000064 resources");
  ExpectError("engine: grid\nlayout:\n  singles: 5000\n", "w.yaml:3", "layout",
              "5192 resources does not fit a 90x90 lattice: at most 4050");
  ExpectError("engine: grid\narena: {cells: 5}\nlayout:\n  singles: 0\n  piles: [{count: 1, size: 1}]\n", "w.yaml:4", "layout",
              "piles need arena.cells >= 7 (got 5)");
  ExpectError("engine: grid\narena: {cells: 20}\nlayout:\n  piles: [{count: 20, size: 1}]\n", "w.yaml:4", "layout",
              "20 piles cannot be kept 2 cells apart");
  // Small lattices without piles still load (and draw their layout).
  const WorldSpec w = Read("engine: grid\narena: {cells: 5}\nlayout: {type: random, singles: 12}\n");
  Rng rng(1);
  EXPECT_EQ(w.layout->Generate(w.arena, rng).resources.size(), 12u);
}

// Tests that a physics arena is bounded (a 1e6 m arena allocated its tag buckets per
// evaluation: bad_alloc), with the bound in the error (defect 5).
TEST(WorldBounds, PhysicsArenaAndTeamAreBounded) {
  ExpectRefused(kPhysics, {"arena.size_m=1e6"}, "arena.size_m", ">= 0.01 and <= 10000 m");
  ExpectRefused(kPhysics, {"arena.size_m=1000"}, "arena.size_m", "at most 200 m a side");
  ExpectRefused(kPhysics, {"robots.count=5000", "arena.size_m=200"}, "robots.count", "at most 1000 robots");
}

// Tests that the nest disc and every robot's start lie inside the fence and clear of
// each other where the engine places them (defect 7).
TEST(WorldBounds, StartPositionsOutsideTheFenceAreRefused) {
  ExpectRefused(kPhysics, {"nest.cell=[0, 0]"}, "nest.cell", "beyond the fence at 5 m");
  ExpectRefused(kPhysics, {"physics.nest_radius_m=1e300"}, "physics.nest_radius_m", "<= 100");
  ExpectRefused(kPhysics, {"physics.nest_radius_m=6"}, "physics.nest_radius_m", "beyond the fence");
  ExpectRefused(kPhysics, {"robots.count=200", "arena.size_m=1"}, "robots.count", "do not fit around the nest");
  // The same team in a large enough arena loads, and the engine puts each robot where the check did.
  const WorldSpec w = LoadWorldFile(kPhysics, {ConfigOverride::Parse("robots.count=200")}, TestRegistry());
  EXPECT_EQ(w.robots, 200);
}

// Tests that every section of every shipped world, given a scalar, a list or nothing in place
// of its keys, is refused at that key (issue 33, class 6: a physics sub-section written so was
// ignored and its defaults used). Every mapping of every world file in worlds/ is tried.
TEST(WorldSpecTest, EverySectionOfEveryShippedWorldMustBeWhatItIs) {
  namespace fs = std::filesystem;
  int sections = 0;
  for (const auto& e : fs::directory_iterator(std::string(FORMICA_SOURCE_DIR) + "/worlds")) {
    if (e.path().extension() != ".yaml") continue;
    std::vector<std::string> paths;
    testing::MappingPaths(YAML::LoadFile(e.path().string()), "", paths);
    for (const std::string& p : paths) {
      if (p.empty()) continue;
      ++sections;
      for (const char* value : {"5", "[1, 2]", "~"}) {
        const std::string set = p + "=" + value;
        SCOPED_TRACE(e.path().filename().string() + " --set " + set);
        try {
          LoadWorldFile(e.path().string(), {ConfigOverride::Parse(set)}, TestRegistry());
          ADD_FAILURE() << "accepted";
        } catch (const ConfigError& err) {
          bool at_key = false;
          for (const ConfigError& q : err.problems()) {
            at_key = at_key || (q.location() == "--set " + set && q.field().rfind(p, 0) == 0);
          }
          EXPECT_TRUE(at_key) << err.what();
        }
      }
    }
  }
  EXPECT_GE(sections, 40);
}

// Tests that a world naming no controller or layout runs the registry's declared defaults
// (formica's built-ins declare the study's: the CPFA, the power-law layout), and that with none
// declared it is refused at the key, so that no id is hard-wired in the world reader.
TEST(WorldSpecTest, DefaultsAreTheRegistrysDeclaredOnes) {
  const std::string bare = "engine: grid\nrobots: {count: 2}\n";
  Registry r = BuiltinRegistry();
  EXPECT_EQ(ReadWorldSpec(ConfigNode::LoadString(bare, "w.yaml"), r).controller_id, "formica.cpfa");
  EXPECT_EQ(ReadWorldSpec(ConfigNode::LoadString(bare, "w.yaml"), r).layout_id, "power_law");
  r.SetDefaults("formica.random_walk", "random");
  const WorldSpec w = ReadWorldSpec(ConfigNode::LoadString(bare + "layout: {singles: 10}\n", "w.yaml"), r);
  EXPECT_EQ(w.controller_id, "formica.random_walk");
  EXPECT_EQ(w.layout_id, "random");
  r.SetDefaults("", "");
  try {
    ReadWorldSpec(ConfigNode::LoadString(bare, "w.yaml"), r);
    ADD_FAILURE() << "a world with no controller and no default was accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("robots.controller: missing, and no default controller is declared"), std::string::npos) << what;
    EXPECT_NE(what.find("layout.type: missing, and no default layout is declared"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace formica
