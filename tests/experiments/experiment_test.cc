#include "experiments/experiment.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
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

// Run options for a test: into `dir`, on 2 threads.
RunOptions Options(const fs::path& dir) {
  RunOptions o;
  o.out = dir.string();
  o.threads = 2;
  return o;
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

// Tests that the paper's experiment file loads with every condition of docs/model.md §5.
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

// The conditions every reading's file holds (docs/model.md §5), by the sweep key of its positional error.
std::vector<std::string> StudyConditions(const std::string& sigma_key, const std::vector<std::string>& sigmas) {
  std::vector<std::string> names{"no-error"};
  for (const std::string& v : sigmas) names.push_back(sigma_key + "=" + v);
  for (const char* d : {"0.2", "0.4", "0.6", "0.8"}) names.push_back(std::string("detection_miss_rate=") + d);
  names.push_back("combined");
  return names;
}

std::vector<std::string> Names(const ExperimentSpec& s) {
  std::vector<std::string> names;
  for (const Condition& c : s.conditions) names.push_back(c.name);
  return names;
}

// Tests that the three readings' experiment files (cells, metres, 8 cm cells)
// load with every condition of the study, 10 replicates and the quick budget,
// and that each condition's world has the sigma in cells its reading gives:
// the number as cells; metres over the 10/90 m cell (0.45 m is 4.05 cells);
// cm / 8 (45 cm is 5.625 cells).
TEST(ExperimentTest, EveryReadingsFileHasTheStudysConditionsAndSigmas) {
  const std::vector<double> cm{15, 30, 45, 60, 75, 90, 100};
  struct Reading {
    const char* file;
    std::vector<std::string> sigma_names;
    const char* sigma_key;
    double cells_per_cm;
    ErrorSpec::SigmaReading reading;
  };
  const double cell_m = 10.0 / 90;
  const Reading readings[] = {
      {"paper.yaml", {"15", "30", "45", "60", "75", "90", "100"}, "positional_sigma_cells", 1.0,
       ErrorSpec::SigmaReading::kCells},
      {"paper-metres.yaml", {"0.15", "0.3", "0.45", "0.6", "0.75", "0.9", "1"}, "positional_sigma_m", 0.01 / cell_m,
       ErrorSpec::SigmaReading::kMetres},
      {"paper-8cm.yaml", {"1.875", "3.75", "5.625", "7.5", "9.375", "11.25", "12.5"}, "positional_sigma_cells", 1.0 / 8,
       ErrorSpec::SigmaReading::kCells},
  };
  for (const Reading& r : readings) {
    SCOPED_TRACE(r.file);
    const std::string path = std::string(FORMICA_SOURCE_DIR) + "/worlds/experiments/" + r.file;
    const ExperimentSpec s = LoadExperiment(path, false, testing::TestRegistry());
    EXPECT_EQ(Names(s), StudyConditions(r.sigma_key, r.sigma_names));
    EXPECT_EQ(s.replicates, 10);
    EXPECT_EQ(s.settings.population, 100);
    EXPECT_EQ(s.generations, 100);
    EXPECT_EQ(s.evaluations, 8);
    EXPECT_EQ(s.validation_layouts, 100);
    EXPECT_EQ(s.swap_layouts, 100);
    EXPECT_EQ(s.baseline, "no-error");
    EXPECT_EQ(s.swap_worlds.size(), 12u);
    EXPECT_EQ(s.condition("no-error").world.errors.positional_sigma_cells, 0);
    EXPECT_EQ(s.condition("no-error").world.errors.detection_miss_rate, 0);
    for (std::size_t k = 0; k < cm.size(); ++k) {
      const Condition& c = s.condition(std::string(r.sigma_key) + "=" + r.sigma_names[k]);
      EXPECT_NEAR(c.world.errors.positional_sigma_cells, cm[k] * r.cells_per_cm, 1e-12) << c.name;
      EXPECT_EQ(c.world.errors.sigma_reading, r.reading) << c.name;
      EXPECT_EQ(c.world.errors.detection_miss_rate, 0) << c.name;
    }
    const Condition& combined = s.condition("combined");
    EXPECT_NEAR(combined.world.errors.positional_sigma_cells, 45 * r.cells_per_cm, 1e-12);
    EXPECT_EQ(combined.world.errors.sigma_reading, r.reading);
    EXPECT_EQ(combined.world.errors.detection_miss_rate, 0.4);
    EXPECT_EQ(s.condition("detection_miss_rate=0.8").world.errors.positional_sigma_cells, 0);
    const ExperimentSpec q = LoadExperiment(path, true, testing::TestRegistry());
    EXPECT_EQ(q.replicates, 2);
    EXPECT_EQ(q.generations, 6);
    EXPECT_EQ(q.swap_layouts, 10);
  }
  // The two figures the issue names, exactly as the world converts them.
  const ExperimentSpec m = LoadExperiment(FORMICA_SOURCE_DIR "/worlds/experiments/paper-metres.yaml", false, testing::TestRegistry());
  EXPECT_DOUBLE_EQ(m.condition("positional_sigma_m=0.45").world.errors.positional_sigma_cells, 0.45 / cell_m);
  const ExperimentSpec e = LoadExperiment(FORMICA_SOURCE_DIR "/worlds/experiments/paper-8cm.yaml", false, testing::TestRegistry());
  EXPECT_EQ(e.condition("positional_sigma_cells=5.625").world.errors.positional_sigma_cells, 5.625);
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
  RunOptions o = Options(dir);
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
                        "swap.csv", "swap_layouts.csv", "swap_all.csv", "swap_pairs.csv", "swap_all_layouts.csv",
                        "experiment.json"}) {
    EXPECT_GT(fs::file_size(dir / "tables" / t), 20u) << t;
  }
  std::map<std::string, std::string> before;
  for (const auto& e : fs::directory_iterator(dir / "tables")) before[e.path().filename()] = ReadFile(e.path().string());
  EXPECT_THROW(RunExperiment(s, o, log), ConfigError);  // a second run needs --resume
  o.resume = true;
  RunExperiment(s, o, log);
  for (const auto& [name, text] : before) EXPECT_EQ(ReadFile((dir / "tables" / name).string()), text) << name;
}

// The rows of a CSV text (no quoted commas in these tables), header first.
std::vector<std::vector<std::string>> CsvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream is(text);
  for (std::string line; std::getline(is, line);) {
    std::vector<std::string> cells;
    std::istringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

// Tests the swap over all replicates on a tiny experiment whose swap worlds are
// the baseline itself and an error world: one row per world with every
// replicate; in the baseline world (the same genomes on both sides) the
// difference is exactly 0, as is each genome's against itself; in the error world each
// pair's means equal direct evaluations of the replicates' final mean genomes
// on the swap layouts, and the world's difference is their mean; the study's
// one-genome swap is unchanged beside it.
TEST(ExperimentTest, SwapOverAllReplicates) {
  const ExperimentSpec s = LoadText("all.yaml",
                                    "name: tiny-all\nseed: 4\nreplicates: 2\n"
                                    "ga: {population: 6, generations: 3, evaluations: 1}\n"
                                    "validation_layouts: 4\nswap_layouts: 5\nbaseline: no-error\n"
                                    "swap_worlds: [no-error, detection_miss_rate=0.5]\n"
                                    "conditions:\n  - name: no-error\n"
                                    "  - sweep: errors.detection_miss_rate\n    values: [0.5]\n");
  const fs::path dir = Scratch("tiny-all");
  std::ostringstream log;
  RunExperiment(s, Options(dir), log);
  const auto all = CsvRows(ReadFile((dir / "tables" / "swap_all.csv").string()));
  ASSERT_EQ(all.size(), 3u);
  const std::vector<std::string>& h = all[0];
  auto col = [&](const std::vector<std::string>& row, const std::string& name) {
    const auto it = std::find(h.begin(), h.end(), name);
    EXPECT_NE(it, h.end()) << name;
    return it == h.end() ? std::string() : row[static_cast<std::size_t>(it - h.begin())];
  };
  EXPECT_EQ(col(all[1], "world"), "no-error");
  EXPECT_EQ(col(all[2], "world"), "detection_miss_rate=0.5");
  for (int k : {1, 2}) {
    EXPECT_EQ(col(all[k], "replicates"), "2");
    EXPECT_EQ(col(all[k], "baseline_replicates"), "2");
    EXPECT_EQ(col(all[k], "layouts"), "5");
    EXPECT_EQ(col(all[k], "pairs"), "4");
  }
  // The same genomes on both sides: exactly no difference, and an interval around it.
  EXPECT_EQ(col(all[1], "difference"), "0");
  EXPECT_EQ(col(all[1], "pct_difference"), "0");
  EXPECT_EQ(col(all[1], "welch_p"), "1");
  EXPECT_LE(std::stod(col(all[1], "difference_ci95_low")), 0);
  EXPECT_GE(std::stod(col(all[1], "difference_ci95_high")), 0);
  // The error world, against direct evaluations.
  const Condition& w = s.condition("detection_miss_rate=0.5");
  const auto& specs = w.world.controller->parameters();
  auto mean_on_swap_layouts = [&](const std::string& cond, int r) {
    const Genome g = LoadGenomeFile((dir / "runs" / cond / ("rep" + std::to_string(r)) / "mean.yaml").string(), specs,
                                    "formica.cpfa");
    double sum = 0;
    for (int i = 0; i < s.swap_layouts; ++i) sum += Evaluate(w.world, g, SwapSeeds(s, i)).collected;
    return sum / s.swap_layouts;
  };
  const double own[2] = {mean_on_swap_layouts(w.name, 0), mean_on_swap_layouts(w.name, 1)};
  const double base[2] = {mean_on_swap_layouts("no-error", 0), mean_on_swap_layouts("no-error", 1)};
  const auto pairs = CsvRows(ReadFile((dir / "tables" / "swap_pairs.csv").string()));
  ASSERT_EQ(pairs.size(), 9u);  // header, 4 pairs in each of 2 worlds
  // In the baseline world a pair (i, i) is one genome against itself, and (i, j) is (j, i) negated.
  std::map<std::pair<int, int>, std::string> same;
  for (const auto& row : pairs) {
    if (row[0] == "no-error") same[{std::stoi(row[1]), std::stoi(row[2])}] = row[6];
  }
  ASSERT_EQ(same.size(), 4u);
  EXPECT_EQ(same[std::pair(0, 0)], "0");
  EXPECT_EQ(same[std::pair(1, 1)], "0");
  EXPECT_EQ(std::stod(same[std::pair(0, 1)]), -std::stod(same[std::pair(1, 0)]));
  int checked = 0;
  for (const auto& row : pairs) {
    if (row[0] != w.name) continue;
    const int i = std::stoi(row[1]), j = std::stoi(row[2]);
    EXPECT_DOUBLE_EQ(std::stod(row[4]), base[j]);
    EXPECT_DOUBLE_EQ(std::stod(row[5]), own[i]);
    EXPECT_DOUBLE_EQ(std::stod(row[6]), own[i] - base[j]);
    ++checked;
  }
  EXPECT_EQ(checked, 4);
  EXPECT_DOUBLE_EQ(std::stod(col(all[2], "difference")), (own[0] + own[1]) / 2 - (base[0] + base[1]) / 2);
  const double lo = std::stod(col(all[2], "difference_ci95_low")), hi = std::stod(col(all[2], "difference_ci95_high"));
  EXPECT_NEAR((lo + hi) / 2, std::stod(col(all[2], "difference")), 1e-9);
  EXPECT_EQ(CsvRows(ReadFile((dir / "tables" / "swap.csv").string())).size(), 3u);
  EXPECT_EQ(CsvRows(ReadFile((dir / "tables" / "swap_all_layouts.csv").string())).size(), 1u + 2 * 2 * 2 * 5);
}

}  // namespace
}  // namespace formica::experiments
