// The collection keys and the lab's error profiles as a user meets them (issue 15):
// `formica evaluate --format json` reports the profiles in `emergent` for a grip and a
// read world; `formica validate` refuses each new key's bad values at file:line, exit 2.
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/cli_support.h"

namespace {

namespace fs = std::filesystem;
using formica::testing::Outcome;
using formica::testing::RunFormica;
using formica::testing::Slurp;
using formica::testing::Write;

const std::string kSrc = FORMICA_SOURCE_DIR;

// Evaluates paper-physics for 60 s (3 robots, 2 replicates) with `sets` and returns `emergent`.
nlohmann::json Emergent(const fs::path& dir, const std::string& sets) {
  const Outcome o = RunFormica("evaluate --world " + kSrc + "/worlds/paper-physics.yaml --params " + kSrc +
                                   "/worlds/params/paper-evolved.yaml --replicates 2 --threads 2 --format json"
                                   " --set evaluation.duration_s=60 --set robots.count=3 " + sets,
                               dir);
  EXPECT_EQ(o.code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  EXPECT_TRUE(j.contains("emergent")) << o.out;
  return j["emergent"];
}

void ExpectProfile(const nlohmann::json& p, const std::string& what) {
  ASSERT_TRUE(p.is_array()) << what;
  ASSERT_EQ(p.size(), 8u) << what;  // 1 m bins to the farthest corner, 7.15 m from the nest
  for (std::size_t k = 0; k < p.size(); ++k) {
    for (const char* key : {"from_m", "to_m", "n", "mean_x_m", "mean_y_m", "sd_x_m", "sd_y_m"}) {
      EXPECT_TRUE(p[k].contains(key)) << what << " bin " << k << " " << key;
    }
    EXPECT_EQ(p[k]["from_m"].get<double>(), static_cast<double>(k));
    EXPECT_EQ(p[k]["to_m"].get<double>(), static_cast<double>(k + 1));
  }
}

double Events(const nlohmann::json& p) {
  double n = 0;
  for (const auto& b : p) n += b["n"].get<double>();
  return n;
}

// Tests that evaluate's JSON carries the localisation and travel profiles and the two
// detection probabilities for today's grip world and for a read world with a sweep and
// a drop point, with finds in the localisation profile and probabilities in [0, 1].
TEST(CollectionCli, EvaluateReportsTheLabsErrorProfiles) {
  const fs::path dir = formica::testing::Scratch("collection");
  for (const std::string& sets :
       {std::string(), std::string("--set robot.collection=read --set robot.sweep.steps=36 --set robot.sweep.step_deg=10"
                                   " --set robot.drop_radius_m=0.68")}) {
    SCOPED_TRACE(sets);
    const nlohmann::json e = Emergent(dir, sets);
    ExpectProfile(e["localisation_error"], "localisation_error");
    ExpectProfile(e["travel_error"], "travel_error");
    EXPECT_GT(Events(e["localisation_error"]), 0);
    for (const char* k : {"tag_detection_probability", "neighbour_detection_probability"}) {
      ASSERT_TRUE(e.contains(k)) << k;
      if (e[k].is_null()) continue;
      EXPECT_GE(e[k].get<double>(), 0) << k;
      EXPECT_LE(e[k].get<double>(), 1) << k;
    }
    EXPECT_TRUE(e["tag_detection_probability"].is_number());
    EXPECT_TRUE(e.contains("pickup_error"));  // the existing fields stay
    EXPECT_TRUE(e.contains("detection_miss_rate"));
  }
}

// Tests that validate refuses a world with a bad value of each new key at its file:line, exit 2.
TEST(CollectionCli, ValidateRefusesBadCollectionKeysAtTheirLine) {
  const fs::path dir = formica::testing::Scratch("collection");
  // paper-physics, keys under `robot:`.
  const formica::testing::WorldLines w = formica::testing::ReadWorldLines("paper-physics.yaml", "robot:");
  struct Case {
    std::string keys;   // inserted after `robot:`
    int line;           // the bad line among them (1: the first)
    std::string words;  // in the message
  };
  const std::vector<Case> cases = {
      {"  collection: pick\n", 1, "unknown collection 'pick'"},
      {"  sweep: {steps: -3, step_deg: 10}\n", 1, "robot.sweep.steps"},
      {"  sweep:\n    steps: 36\n    step_deg: 0\n", 3, "must be > 0"},
      {"  sweep:\n    steps: 36\n    stride_deg: 10\n", 3, "stride_deg"},
      {"  sweep: 36\n", 1, "robot.sweep"},
      {"  drop_radius_m: -0.5\n", 1, "must be >= 0"},
      {"  drop_radius_m: 0.68\n", 1, "needs robot.collection: read"},
  };
  int n = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.keys);
    const fs::path world = Write(dir, "bad-" + std::to_string(n++) + ".yaml", w.With(c.keys));
    formica::testing::ExpectValidateRefuses(dir, world.string(), w.LineOf(c.line), {c.words});
  }
  // The good values validate.
  const std::string good = w.With("  collection: read\n  sweep: {steps: 36, step_deg: 10}\n  drop_radius_m: 0.68\n");
  const Outcome ok = RunFormica("validate " + Write(dir, "good.yaml", good).string(), dir);
  EXPECT_EQ(ok.code, 0) << ok.err;
}

}  // namespace
