// `formica experiment` as a user runs it: bad files, kill and resume, the quick pipeline.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <fcntl.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/app/cli_support.h"

namespace {

namespace fs = std::filesystem;


fs::path Scratch() { return formica::testing::Scratch("experiment-cli"); }
using formica::testing::Slurp;

// Runs formica with `args`; returns the exit code (-1 if killed), stderr in `err`.
int RunFormica(const std::vector<std::string>& args, std::string* err = nullptr, int kill_after_ms = -1) {
  const fs::path errfile = fs::temp_directory_path() / ("formica-exp-err-" + std::to_string(getpid()));
  const pid_t pid = fork();
  if (pid == 0) {
    const int devnull = open("/dev/null", O_WRONLY);
    const int e = open(errfile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(devnull, 1);
    dup2(e, 2);
    std::vector<char*> argv{const_cast<char*>(FORMICA_BIN)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(FORMICA_BIN, argv.data());
    _exit(127);
  }
  if (kill_after_ms >= 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(kill_after_ms));
    kill(pid, SIGKILL);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (err) *err = Slurp(errfile);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const std::string kTiny = std::string(FORMICA_SOURCE_DIR) + "/tests/testdata/tiny-experiment.yaml";
const std::string kPaper = std::string(FORMICA_SOURCE_DIR) + "/worlds/experiments/paper.yaml";

#ifndef FORMICA_SLOW_TESTS
// Tests that a bad experiment file exits 2 naming file, line and field.
TEST(ExperimentCliTest, BadFileExitsTwo) {
  const fs::path dir = Scratch();
  std::ofstream(dir / "bad.yaml") << "world: " << FORMICA_SOURCE_DIR << "/worlds/paper-grid.yaml\nconditions:\n"
                                  << "  - sweep: errors.detection_miss_rate\n    values: []\n";
  std::string err;
  EXPECT_EQ(RunFormica({"experiment", (dir / "bad.yaml").string(), "--out", (dir / "out").string()}, &err), 2);
  EXPECT_NE(err.find("bad.yaml:4: conditions[0].values: an empty sweep"), std::string::npos) << err;
}

// Tests that an experiment killed with SIGKILL part-way and resumed writes the
// same tables as one run straight through.
TEST(ExperimentCliTest, KillAndResumeGivesIdenticalTables) {
  const fs::path dir = Scratch();
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(RunFormica({"experiment", kTiny, "--no-figures", "--threads", "1", "--out", (dir / "whole").string()}), 0);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0).count();
  for (int part : {1, 2}) {
    const fs::path out = dir / ("killed" + std::to_string(part));
    const std::vector<std::string> args{"experiment", kTiny, "--no-figures", "--threads", "1", "--out", out.string()};
    RunFormica(args, nullptr, static_cast<int>(ms * part / 3));
    std::vector<std::string> resume = args;
    resume.push_back("--resume");
    std::string err;
    ASSERT_EQ(RunFormica(resume, &err), 0) << err;
    for (const auto& e : fs::directory_iterator(dir / "whole" / "tables")) {
      EXPECT_EQ(Slurp(out / "tables" / e.path().filename()), Slurp(e.path())) << e.path().filename();
    }
  }
}

#else
// Tests that the paper experiment's quick budget produces every table and
// figure file, not empty, and the report (label slow: about 15 s).
TEST(ExperimentCliTest, QuickPaperProducesEverything) {
  const fs::path dir = Scratch();
  std::string err;
  ASSERT_EQ(RunFormica({"experiment", kPaper, "--quick", "--out", (dir / "q").string()}, &err), 0) << err;
  for (const char* t : {"conditions.csv", "validation.csv", "resources_vs_error.csv", "parameters.csv", "generations.csv",
                        "swap.csv", "swap_layouts.csv"}) {
    EXPECT_GT(fs::file_size(dir / "q" / "tables" / t), 20u) << t;
  }
  for (const char* f : {"resources_vs_positional_error.png", "resources_vs_detection_error.png", "fc_curves.png", "swap.png",
                        "fitness_no-error.png", "fitness_combined.png"}) {
    EXPECT_GT(fs::file_size(dir / "q" / "figures" / f), 5000u) << f;
  }
  const std::string report = Slurp(dir / "q" / "report.md");
  EXPECT_NE(report.find("## Parameter swapping"), std::string::npos);
  EXPECT_NE(report.find("figures/swap.png"), std::string::npos);
  EXPECT_NE(report.find("## Parameter swapping over all replicates"), std::string::npos);
}
#endif

}  // namespace
