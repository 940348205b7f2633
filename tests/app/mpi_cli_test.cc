// `mpirun -np N formica CMD --mpi`: the same files as a threaded run, for any N
// and every command that evaluates; a killed worker ends the job promptly and
// --resume finishes it identically; ranks with other files are refused.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/app/cli_support.h"
#include "tests/render/offscreen.h"

namespace formica::testing {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kGrid = std::string(FORMICA_SOURCE_DIR) + "/worlds/paper-grid.yaml";
const std::string kCamera = std::string(FORMICA_SOURCE_DIR) + "/worlds/paper-physics-camera.yaml";

class MpiCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Test machines often run as root; OpenMPI refuses that unless told.
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  }
};

// `formica ARGS` on `ranks` MPI ranks with --mpi (0: threaded, --threads 2).
std::vector<std::string> Command(int ranks, const std::vector<std::string>& args) {
  std::vector<std::string> c;
  if (ranks > 0) c = {FORMICA_MPIEXEC, "-np", std::to_string(ranks), "--oversubscribe"};
  c.push_back(FORMICA_BIN);
  c.insert(c.end(), args.begin(), args.end());
  if (ranks > 0) c.push_back("--mpi");
  else c.insert(c.end(), {"--threads", "2"});
  return c;
}

// Runs it with its output in `log_dir`; returns the exit code.
int Formica(int ranks, const std::vector<std::string>& args, const fs::path& log_dir) {
  fs::create_directories(log_dir);
  return ExitCode(Spawn(Command(ranks, args), log_dir));
}

std::vector<std::string> EvolveArgs(std::vector<std::string> evolve, const fs::path& out) {
  evolve.insert(evolve.begin(), "evolve");
  evolve.insert(evolve.end(), {"--out", out.string()});
  return evolve;
}

int Evolve(int ranks, const std::vector<std::string>& evolve, const fs::path& out) {
  return Formica(ranks, EvolveArgs(evolve, out), out);
}

void ExpectSameFiles(const fs::path& a, const fs::path& b, const std::vector<std::string>& files) {
  for (const std::string& f : files) {
    const std::string want = Slurp(a / f);
    EXPECT_FALSE(want.empty()) << a / f;
    EXPECT_EQ(Slurp(b / f), want) << b / f << " differs from " << a / f;
  }
}

void ExpectSameRun(const fs::path& a, const fs::path& b) {
  ExpectSameFiles(a, b, {"generations.csv", "best.yaml", "mean.yaml"});
}

// Tests that 1, 2 and 3 ranks (3 on 2 cores: oversubscribed) write the same
// generations.csv, best.yaml and mean.yaml as a threaded run, with the study's
// GA and with CMA-ES.
TEST_F(MpiCliTest, EveryRankCountMatchesTheThreadedRun) {
  const fs::path dir = Scratch("mpi");
  for (const std::string optimizer : {"ga", "cmaes"}) {
    const std::vector<std::string> evolve = {"--world", kGrid, "--population", "20", "--generations", "6",
                                             "--evaluations", "2", "--seed", "3", "--optimizer", optimizer};
    ASSERT_EQ(Evolve(0, evolve, dir / (optimizer + "-threads")), 0);
    for (int ranks = 1; ranks <= 3; ++ranks) {
      const fs::path out = dir / (optimizer + "-np" + std::to_string(ranks));
      ASSERT_EQ(Evolve(ranks, evolve, out), 0) << Slurp(out / "stderr.txt");
      ExpectSameRun(dir / (optimizer + "-threads"), out);
    }
  }
}

// Tests the same in the physics world with cameras: every rank renders and
// detects with its own off-screen context.
TEST_F(MpiCliTest, CameraWorldMatchesTheThreadedRun) {
  REQUIRE_OFFSCREEN();
  const fs::path dir = Scratch("mpi");
  const std::vector<std::string> evolve = {"--world", kCamera, "--set", "evaluation.duration_s=40", "--population",
                                           "4", "--generations", "2", "--evaluations", "1", "--seed", "5"};
  ASSERT_EQ(Evolve(0, evolve, dir / "threads"), 0);
  ASSERT_EQ(Evolve(3, evolve, dir / "np3"), 0) << Slurp(dir / "np3" / "stderr.txt");
  ExpectSameRun(dir / "threads", dir / "np3");
}

// Tests that the other commands that evaluate take --mpi too, and that 3 ranks
// write what --threads 2 writes: evaluate (grid), compare (grid vs physics, so
// a rank is sent two worlds), calibrate (physics, injected errors) and a tiny
// experiment (two conditions: worlds with sweep overrides, GA runs and
// re-evaluations). Files holding wall times (compare's summary and report,
// manifests) are left out.
TEST_F(MpiCliTest, OtherCommandsMatchTheirThreadedRuns) {
  const fs::path dir = Scratch("mpi");
  const std::string src = FORMICA_SOURCE_DIR;
  const std::string params = src + "/worlds/params/paper-evolved.yaml";
  const std::string physics = src + "/worlds/paper-physics.yaml";
  for (int ranks : {0, 3}) {
    const fs::path out = dir / (ranks ? "np3" : "threads");
    ASSERT_EQ(Formica(ranks, {"evaluate", "--world", kGrid, "--params", params, "--replicates", "40", "--seed", "2",
                              "--out", (out / "evaluate").string()}, out / "evaluate"), 0);
    ASSERT_EQ(Formica(ranks, {"compare", "--params", params, "--worlds", kGrid + "," + physics, "--replicates", "4",
                              "--set", "evaluation.duration_s=120", "--no-figures", "--out",
                              (out / "compare").string()}, out / "compare"), 0)
        << Slurp(out / "compare" / "stderr.txt");
    ASSERT_EQ(Formica(ranks, {"calibrate", "--world", physics, "--params", params, "--grid", kGrid, "--replicates",
                              "3", "--set", "evaluation.duration_s=300", "--set", "sensing.localisation=perfect",
                              "--set", "errors.positional_sigma_cells=4.5", "--set", "sensing.footprint.miss_rate=0.3",
                              "--out", (out / "calibrate" / "grid.yaml").string()}, out / "calibrate"), 0)
        << Slurp(out / "calibrate" / "stderr.txt");
    ASSERT_EQ(Formica(ranks, {"experiment", src + "/tests/testdata/tiny-experiment.yaml", "--no-figures", "--out",
                              (out / "experiment").string()}, out / "experiment"), 0)
        << Slurp(out / "experiment" / "stderr.txt");
  }
  ExpectSameFiles(dir / "threads", dir / "np3",
                  {"evaluate/evaluations.csv", "compare/results.csv", "compare/paired.csv", "compare/emergent.json",
                   "experiment/tables/validation.csv", "experiment/tables/resources_vs_error.csv",
                   "experiment/tables/parameters.csv", "experiment/tables/generations.csv",
                   "experiment/tables/swap.csv", "experiment/tables/swap_layouts.csv",
                   "experiment/runs/no-error/rep1/generations.csv"});
  // The calibrated world, but for the comment line that quotes each command.
  auto without_command = [](std::string text) {
    const auto at = text.find("# Command: ");
    if (at != std::string::npos) text.erase(at, text.find('\n', at) - at);
    return text;
  };
  const std::string calibrated = without_command(Slurp(dir / "threads" / "calibrate" / "grid.yaml"));
  EXPECT_NE(calibrated.find("detection_miss_rate"), std::string::npos) << calibrated;
  EXPECT_EQ(without_command(Slurp(dir / "np3" / "calibrate" / "grid.yaml")), calibrated);
}

// Tests that a rank whose files differ from rank 0's is found out: the job
// exits 2 naming the rank, whether its copy of the world differs (hash) or is
// missing. (One machine, so mpirun's -wdir gives the workers another folder.)
TEST_F(MpiCliTest, RanksWithOtherFilesAreRefused) {
  const fs::path dir = Scratch("mpi");
  const std::string grid = Slurp(kGrid);
  ASSERT_FALSE(grid.empty());
  for (const char* d : {"rank0", "other", "none"}) fs::create_directories(dir / d);
  std::ofstream(dir / "rank0" / "world.yaml") << grid;
  std::ofstream(dir / "other" / "world.yaml") << grid << "\n# this copy was edited\n";
  for (const std::string workers : {"other", "none"}) {
    const fs::path log = dir / ("log-" + workers);
    fs::create_directories(log);
    const std::vector<std::string> evolve = {FORMICA_BIN, "evolve", "--world", "world.yaml", "--population", "4",
                                             "--generations", "2", "--evaluations", "1", "--mpi", "--out", "run"};
    std::vector<std::string> c = {FORMICA_MPIEXEC, "--oversubscribe", "-np", "1", "-wdir", (dir / "rank0").string()};
    c.insert(c.end(), evolve.begin(), evolve.end());
    c.insert(c.end(), {":", "-np", "2", "-wdir", (dir / workers).string()});
    c.insert(c.end(), evolve.begin(), evolve.end());
    EXPECT_EQ(ExitCode(Spawn(c, log)), 2) << workers;
    const std::string err = Slurp(log / "stderr.txt");
    EXPECT_NE(err.find("world.yaml: world: rank "), std::string::npos) << err;
    EXPECT_NE(err.find(workers == "other" ? "differs from rank 0's" : "cannot open"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir / "rank0" / "run" / "generations.csv"));
  }
}

// The pid of rank `rank` among mpirun's children (-1 if none): the rank is in
// the environment OpenMPI gives each process.
pid_t RankPid(pid_t mpirun, int rank) {
  const std::string want = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream status(entry.path() / "status");
    std::string line;
    pid_t ppid = -1;
    while (std::getline(status, line)) {
      if (line.rfind("PPid:", 0) == 0) ppid = std::stoi(line.substr(5));
    }
    if (ppid != mpirun) continue;
    std::ifstream env(entry.path() / "environ", std::ios::binary);
    while (std::getline(env, line, '\0')) {
      if (line == want) return std::stoi(name);
    }
  }
  return -1;
}

// Tests that killing a worker (SIGKILL) mid-run ends the whole job within 10 s
// with a non-zero exit, and that `--resume` (on the same ranks, or threaded)
// then writes the threaded run's files exactly.
TEST_F(MpiCliTest, KilledWorkerEndsTheJobAndResumeIsIdentical) {
  const fs::path dir = Scratch("mpi");
  const std::vector<std::string> evolve = {"--world", kGrid, "--population", "50", "--generations", "40",
                                           "--evaluations", "4", "--seed", "11"};
  ASSERT_EQ(Evolve(0, evolve, dir / "threads"), 0);
  ASSERT_EQ(Lines(dir / "threads" / "generations.csv"), 41);

  const fs::path out = dir / "killed";
  fs::create_directories(out);
  const pid_t mpirun = Spawn(Command(3, EvolveArgs(evolve, out)), out);
  // Wait for two generations, so the kill lands mid-run with a checkpoint on disk.
  const auto give_up = Clock::now() + std::chrono::seconds(120);
  while (Lines(out / "generations.csv") < 3 && Clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const pid_t worker = RankPid(mpirun, 1);
  ASSERT_GT(worker, 0) << "rank 1 not found among mpirun's children";
  ASSERT_EQ(kill(worker, SIGKILL), 0);
  const auto killed_at = Clock::now();
  int status = 0;
  pid_t done = 0;
  while ((done = waitpid(mpirun, &status, WNOHANG)) == 0 && Clock::now() - killed_at < std::chrono::seconds(10)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (done == 0) {
    kill(mpirun, SIGKILL);
    waitpid(mpirun, &status, 0);
    FAIL() << "the job was still running 10 s after its worker was killed";
  }
  const double took = std::chrono::duration<double>(Clock::now() - killed_at).count();
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "a job that lost a worker exited 0";
  const int generations_done = Lines(out / "generations.csv") - 1;
  EXPECT_LT(generations_done, 40) << "the kill landed after the run had finished";
  std::cout << "job ended " << took << " s after the kill, " << generations_done << " generations on disk\n";

  // The checkpoint is the same whoever resumes it: also finish a copy threaded.
  fs::copy(out, dir / "killed-then-threads", fs::copy_options::recursive);
  std::vector<std::string> resume = evolve;
  resume.push_back("--resume");
  ASSERT_EQ(Evolve(3, resume, out), 0) << Slurp(out / "stderr.txt");
  ExpectSameRun(dir / "threads", out);
  ASSERT_EQ(Evolve(0, resume, dir / "killed-then-threads"), 0);
  ExpectSameRun(dir / "threads", dir / "killed-then-threads");
}

// Tests that bad input under MPI exits 2 with the error said once (by rank 0,
// not by every rank), also when rank 0 meets it after the workers started,
// and that --threads with --mpi is refused.
TEST_F(MpiCliTest, BadInputExitsTwoAndIsReportedOnce) {
  const fs::path dir = Scratch("mpi");
  const std::string missing = (dir / "no-such-world.yaml").string();
  ASSERT_EQ(Evolve(3, {"--world", missing}, dir / "bad"), 2);
  const std::string err = Slurp(dir / "bad" / "stderr.txt");
  const auto first = err.find(missing);
  ASSERT_NE(first, std::string::npos) << err;
  EXPECT_EQ(err.find(missing + ":", first + 1), std::string::npos) << "reported more than once:\n" << err;
  EXPECT_FALSE(fs::exists(dir / "bad" / "generations.csv"));

  // An error rank 0 meets after the workers have started (a folder that holds
  // a run already) also ends the job with 2, the workers told to stop.
  const std::vector<std::string> tiny = {"--world", kGrid, "--population", "6", "--generations", "2",
                                         "--evaluations", "1"};
  ASSERT_EQ(Evolve(3, tiny, dir / "twice"), 0);
  EXPECT_EQ(Evolve(3, tiny, dir / "twice"), 2);
  EXPECT_NE(Slurp(dir / "twice" / "stderr.txt").find("holds a run already"), std::string::npos);

  fs::create_directories(dir / "both");
  const pid_t pid = Spawn({FORMICA_BIN, "evolve", "--world", kGrid, "--mpi", "--threads", "2", "--out",
                           (dir / "both" / "run").string()}, dir / "both");
  EXPECT_EQ(ExitCode(pid), 2);
  EXPECT_NE(Slurp(dir / "both" / "stderr.txt").find("--threads excludes --mpi"), std::string::npos);
}

}  // namespace
}  // namespace formica::testing
