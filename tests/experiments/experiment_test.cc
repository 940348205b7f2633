#include "experiments/experiment.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "core/io.h"
#include "experiments/runner.h"
#include "tests/test_worlds.h"

namespace formica::experiments {
namespace {

namespace fs = std::filesystem;
const std::string kTiny = std::string(FORMICA_SOURCE_DIR) + "/tests/testdata/tiny-experiment.yaml";

fs::path Scratch(const std::string& name) {
  fs::path d = fs::path(FORMICA_BINARY_DIR) / "test-out" / "experiments" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Writes an experiment file next to the paper world's folder layout and loads it.
ExperimentSpec LoadText(const std::string& name, const std::string& body) {
  const fs::path p = Scratch("files") / name;
  std::ofstream(p) << "world: " << FORMICA_SOURCE_DIR << "/worlds/paper-grid.yaml\n" << body;
  return LoadExperiment(p.string(), false, testing::TestRegistry());
}

void ExpectError(const std::string& body, int line, const std::string& field, const std::string& words) {
  try {
    LoadText("bad.yaml", body);
    FAIL() << "accepted: " << body;
  } catch (const ConfigError& e) {
    EXPECT_NE(e.location().find("bad.yaml:" + std::to_string(line)), std::string::npos) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

// Tests that the paper's experiment file loads with every condition of SPEC §5.
TEST(ExperimentTest, PaperFileHasTheStudysConditions) {
  const ExperimentSpec s = LoadExperiment(FORMICA_SOURCE_DIR "/worlds/experiments/paper.yaml", false, testing::TestRegistry());
  EXPECT_EQ(s.conditions.size(), 13u);
  EXPECT_EQ(s.replicates, 10);
  EXPECT_EQ(s.settings.population, 100);
  EXPECT_EQ(s.baseline, "no-error");
  EXPECT_EQ(s.swap_worlds.size(), 12u);
  const Condition& combined = s.condition("combined");
  EXPECT_EQ(combined.world.errors.positional_sigma_cells, 45);
  EXPECT_EQ(combined.world.errors.detection_miss_rate, 0.4);
  EXPECT_EQ(s.condition("positional_sigma_cells=100").world.errors.positional_sigma_cells, 100);
  const ExperimentSpec q = LoadExperiment(FORMICA_SOURCE_DIR "/worlds/experiments/paper.yaml", true, testing::TestRegistry());
  EXPECT_EQ(q.replicates, 2);
  EXPECT_EQ(q.generations, 6);
}

// Tests bad experiment files: unknown keys, empty sweeps, both sigma readings in one condition.
TEST(ExperimentTest, BadFilesNameLineAndField) {
  ExpectError("conditions:\n  - name: a\n    sett: {}\n", 4, "conditions[0].sett", "unknown key");
  ExpectError("conditions:\n  - sweep: errors.detection_miss_rate\n    values: []\n", 4, "conditions[0].values", "empty sweep");
  ExpectError("conditions:\n  - name: both\n    set: {errors.positional_sigma_cells: 4, errors.positional_sigma_m: 0.4}\n", 3,
              "conditions[0]", "both");
  ExpectError("conditions:\n  - name: bad\n    set: {errors.detection_miss_rate: 1.5}\n", 3, "conditions[0]", "[0, 1)");
  ExpectError("conditions: []\n", 2, "conditions", "at least one");
  ExpectError("replicates: 0\nconditions:\n  - name: a\n", 2, "replicates", "must be in");
  ExpectError("baseline: nope\nconditions:\n  - name: a\n", 2, "baseline", "no condition");
  ExpectError("cnoditions: []\n", 2, "cnoditions", "unknown key");
}

// Tests that replicate seeds depend on the condition's name and index only.
TEST(ExperimentTest, ReplicateSeedsByName) {
  const ExperimentSpec s = LoadExperiment(kTiny, false, testing::TestRegistry());
  EXPECT_NE(ReplicateSeed(s, "no-error", 0), ReplicateSeed(s, "no-error", 1));
  EXPECT_NE(ReplicateSeed(s, "no-error", 0), ReplicateSeed(s, "detection_miss_rate=0.5", 0));
}

// Tests the pipeline on a tiny experiment: the swap runs both genomes on the
// very same layouts (the stored per-layout results equal direct evaluations with
// the swap seeds), and a second invocation with --resume rewrites identical tables.
TEST(ExperimentTest, SwapIsPairedAndRerunIsIdentical) {
  const ExperimentSpec s = LoadExperiment(kTiny, false, testing::TestRegistry());
  const fs::path dir = Scratch("tiny");
  RunOptions o;
  o.out = dir.string();
  o.threads = 2;
  std::ostringstream log;
  RunExperiment(s, o, log);
  const std::string swap = ReadFile((dir / "tables" / "swap_layouts.csv").string());
  const Condition& w = s.condition("detection_miss_rate=0.5");
  const Genome base = LoadGenomeFile((dir / "genomes" / "no-error.yaml").string(), w.world.controller->parameters(), "formica.cpfa");
  const Genome own = LoadGenomeFile((dir / "genomes" / "detection_miss_rate=0.5.yaml").string(), w.world.controller->parameters(), "formica.cpfa");
  std::ostringstream expect;
  expect << "world,layout,baseline_genome,evolved_genome\n";
  for (int i = 0; i < s.swap_layouts; ++i) {
    expect << w.name << "," << i << "," << Evaluate(w.world, base, SwapSeeds(s, i)).collected << ","
           << Evaluate(w.world, own, SwapSeeds(s, i)).collected << "\n";
  }
  EXPECT_EQ(swap, expect.str());
  // Every table exists and is not empty.
  for (const char* t : {"conditions.csv", "validation.csv", "resources_vs_error.csv", "parameters.csv", "generations.csv",
                        "swap.csv", "swap_layouts.csv", "experiment.json"}) {
    EXPECT_GT(fs::file_size(dir / "tables" / t), 20u) << t;
  }
  std::map<std::string, std::string> before;
  for (const auto& e : fs::directory_iterator(dir / "tables")) before[e.path().filename()] = ReadFile(e.path().string());
  EXPECT_THROW(RunExperiment(s, o, log), ConfigError);  // a second run needs --resume
  o.resume = true;
  RunExperiment(s, o, log);
  for (const auto& [name, text] : before) EXPECT_EQ(ReadFile((dir / "tables" / name).string()), text) << name;
}

}  // namespace
}  // namespace formica::experiments
