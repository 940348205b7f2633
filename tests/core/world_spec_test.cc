#include "core/world_spec.h"

#include <cmath>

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
  ExpectError("engine: grid\nevaluation: {duration_s: 100.1}\n", "w.yaml", "evaluation.duration_s",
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

}  // namespace
}  // namespace formica
