// Output files: atomic writes that leave nothing behind on failure, the signal
// cleanup's table, and the removal of a killed process's temporary files.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/csv.h"
#include "core/io.h"

namespace formica {
namespace {

namespace fs = std::filesystem;

fs::path Scratch(const std::string& name) {
  fs::path d = fs::path(FORMICA_BINARY_DIR) / "test-out" / "io" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

int OpenDescriptors() {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

// Tests that a write that fails part-way (the file size limit, EFBIG) throws naming
// the file, closes its descriptor and leaves no temporary file and no target.
TEST(IoTest, FailedWriteLeavesNothing) {
  const fs::path dir = Scratch("failed");
  const pid_t pid = fork();
  if (pid == 0) {
    // In a child: the size limit would hold for every later test.
    ::signal(SIGXFSZ, SIG_IGN);
    rlimit limit{16, 16};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    const int before = OpenDescriptors();
    bool threw = false;
    try {
      WriteFileAtomic((dir / "big.txt").string(), std::string(4096, 'x'));
    } catch (const std::runtime_error& e) {
      threw = std::string(e.what()).find("big.txt.tmp.") != std::string::npos;
    }
    _exit(threw && OpenDescriptors() == before ? 0 : 1);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_TRUE(fs::is_empty(dir));
}

// Tests that a write into a folder that does not exist throws and leaves nothing.
TEST(IoTest, NoFolderThrows) {
  const fs::path dir = Scratch("nofolder");
  EXPECT_THROW(WriteFileAtomic((dir / "no" / "x.txt").string(), "x"), std::runtime_error);
  EXPECT_TRUE(fs::is_empty(dir));
}

// Tests that SIGINT in a process writing registered temporary files removes them,
// and ends the process by SIGINT.
TEST(IoTest, SignalRemovesRegisteredTempFiles) {
  const fs::path dir = Scratch("signal");
  const fs::path tmp = dir / "video.mp4.tmp-1.mp4";
  const pid_t pid = fork();
  if (pid == 0) {
    InstallSignalCleanup();
    std::ofstream(tmp) << "half";
    RegisterTempFile(tmp.string());
    ::raise(SIGINT);
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  EXPECT_FALSE(fs::exists(tmp));
}

// Tests that stale temporary files of formica's naming are removed (a process that no
// longer runs), while other files, and a running process's, stay.
TEST(IoTest, RemoveStaleTempFiles) {
  const fs::path dir = Scratch("stale");
  const std::string running = std::to_string(::getppid());
  for (const std::string& name : std::vector<std::string>{"checkpoint.tmp.999999999", "v.mp4.tmp-999999999.mp4", "keep.txt", "a.tmp.x",
                                 "checkpoint.tmp." + running, "notes.tmp-999999999"}) {
    std::ofstream(dir / name) << "x";
  }
  EXPECT_EQ(RemoveStaleTempFiles(dir.string(), "v.mp4"), 1);
  EXPECT_FALSE(fs::exists(dir / "v.mp4.tmp-999999999.mp4"));
  EXPECT_TRUE(fs::exists(dir / "checkpoint.tmp.999999999"));
  EXPECT_EQ(RemoveStaleTempFiles(dir.string()), 1);
  EXPECT_FALSE(fs::exists(dir / "checkpoint.tmp.999999999"));
  for (const std::string& name : std::vector<std::string>{"keep.txt", "a.tmp.x", "checkpoint.tmp." + running, "notes.tmp-999999999"}) {
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  }
}

// Tests RFC 4180 cells: plain text as it is; commas, quotes and line breaks quoted,
// quotes doubled; CsvSplit reads back what CsvRow wrote.
TEST(CsvTest, QuotesWhereNeeded) {
  EXPECT_EQ(CsvCell("plain"), "plain");
  EXPECT_EQ(CsvCell("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvCell("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvCell("two\nlines"), "\"two\nlines\"");
  const std::vector<std::string> cells{"a,\"b", "", "x", "c,,d"};
  const std::string row = CsvRow(cells);
  EXPECT_EQ(row, "\"a,\"\"b\",,x,\"c,,d\"\n");
  EXPECT_EQ(CsvSplit(row.substr(0, row.size() - 1)), cells);
}

}  // namespace
}  // namespace formica
