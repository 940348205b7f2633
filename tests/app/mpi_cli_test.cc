// `mpirun -np N formica evolve --mpi`: the same files as a threaded run, for any
// N; a killed worker ends the job promptly and --resume finishes it identically.
#include <fcntl.h>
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

// Starts `command` (no shell) with stdout and stderr into `dir`; returns its pid.
pid_t Spawn(const std::vector<std::string>& command, const fs::path& dir) {
  const std::string out = (dir / "stdout.txt").string(), err = (dir / "stderr.txt").string();
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), 1);
    dup2(open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), 2);
    std::vector<char*> argv;
    for (const std::string& a : command) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int ExitCode(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// `formica evolve` on `ranks` MPI ranks (0: threaded, two threads).
std::vector<std::string> Command(int ranks, std::vector<std::string> evolve, const fs::path& out) {
  std::vector<std::string> c;
  if (ranks > 0) c = {FORMICA_MPIEXEC, "-np", std::to_string(ranks), "--oversubscribe"};
  c.push_back(FORMICA_BIN);
  c.push_back("evolve");
  c.insert(c.end(), evolve.begin(), evolve.end());
  if (ranks > 0) c.push_back("--mpi");
  else c.insert(c.end(), {"--threads", "2"});
  c.insert(c.end(), {"--out", out.string()});
  return c;
}

int Evolve(int ranks, const std::vector<std::string>& evolve, const fs::path& out) {
  fs::create_directories(out);
  return ExitCode(Spawn(Command(ranks, evolve, out), out));
}

int Lines(const fs::path& p) {
  const std::string s = Slurp(p);
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

void ExpectSameRun(const fs::path& a, const fs::path& b) {
  for (const char* f : {"generations.csv", "best.yaml", "mean.yaml"}) {
    const std::string want = Slurp(a / f);
    EXPECT_FALSE(want.empty()) << a / f;
    EXPECT_EQ(Slurp(b / f), want) << b / f << " differs from " << a / f;
  }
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
  const pid_t mpirun = Spawn(Command(3, evolve, out), out);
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
