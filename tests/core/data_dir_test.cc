// Shipped worlds and parameter files by name (core/data_dir.h), against a data folder of
// the test's own ($FORMICA_DATA_DIR).
#include "core/data_dir.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/error.h"

namespace formica {
namespace {

namespace fs = std::filesystem;

class DataDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("formica-data-" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "worlds" / "params");
    for (const char* n : {"worlds/alpha-grid.yaml", "worlds/alpha-physics.yaml", "worlds/beta.yaml",
                          "worlds/params/example.yaml"}) {
      std::ofstream(dir_ / n) << "x: 1\n";
    }
    ::setenv("FORMICA_DATA_DIR", dir_.c_str(), 1);
  }
  void TearDown() override {
    ::unsetenv("FORMICA_DATA_DIR");
    fs::remove_all(dir_);
  }
  fs::path dir_;
};

std::string ErrorOf(const std::string& arg) {
  try {
    ResolveWorldArgument(arg);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST_F(DataDirTest, ABareNameIsAShippedFileAndAPathIsItself) {
  EXPECT_EQ(DataDir(), dir_.string());
  EXPECT_EQ(ResolveWorldArgument("beta"), (dir_ / "worlds" / "beta.yaml").string());
  EXPECT_EQ(ResolveParamsArgument("example"), (dir_ / "worlds" / "params" / "example.yaml").string());
  // Anything with a '/' or a .yaml ending is a path, found or not.
  EXPECT_EQ(ResolveWorldArgument("./beta"), "./beta");
  EXPECT_EQ(ResolveWorldArgument("beta.yaml"), "beta.yaml");
  EXPECT_EQ(ResolveWorldArgument("some/where.yaml"), "some/where.yaml");
}

TEST_F(DataDirTest, AnUnknownOrAmbiguousNameSaysWhatWouldWork) {
  const std::string ambiguous = ErrorOf("alpha");
  EXPECT_NE(ambiguous.find("--world: 'alpha' is ambiguous: 2 shipped worlds begin with it (alpha-grid, alpha-physics)"),
            std::string::npos)
      << ambiguous;
  const std::string unknown = ErrorOf("gamma");
  EXPECT_NE(unknown.find("'gamma' is neither a file nor a shipped world"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("alpha-grid, alpha-physics, beta"), std::string::npos) << unknown;
  try {
    ResolveParamsArgument("nothing", "--initial");
    ADD_FAILURE() << "an unknown parameter file was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--initial: 'nothing' is neither a file nor a shipped parameter file"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(DataDirTest, ModelsAreLookedForInTheModelPathThenTheShippedModels) {
  ::setenv("FORMICA_MODEL_PATH", "/a:/b::/c", 1);
  const std::vector<std::string> path = ModelSearchPath();
  ::unsetenv("FORMICA_MODEL_PATH");
  EXPECT_EQ(path, (std::vector<std::string>{"/a", "/b", "/c", (dir_ / "models").string()}));
}

}  // namespace
}  // namespace formica
