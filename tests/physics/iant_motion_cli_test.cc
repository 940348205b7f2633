// The iAnt's motion and localisation keys (issue 15) as `formica validate` reads them:
// worlds/iant.yaml passes, and a bad value of each new key is refused with exit code 2
// naming file:line and the key.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "tests/app/cli_support.h"

namespace {

using formica::testing::Outcome;
using formica::testing::RunFormica;
using formica::testing::Slurp;
using formica::testing::Write;

const std::string kSrc = FORMICA_SOURCE_DIR;

// worlds/iant.yaml with `key: value` on the line that starts (after spaces) with
// `key:` replaced; the robot model made absolute so the copy may live elsewhere.
// Returns the text and the line number (1-based) of the replaced line.
std::pair<std::string, int> WithValue(const std::string& key, const std::string& value) {
  std::istringstream in(Slurp(kSrc + "/worlds/iant.yaml"));
  std::string out, line;
  int n = 0, at = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto start = line.find_first_not_of(' ');
    if (start != std::string::npos && line.compare(start, key.size() + 1, key + ":") == 0) {
      line = line.substr(0, start) + key + ": " + value;
      at = n;
    }
    out += formica::testing::WithAbsoluteModel(line) + "\n";
  }
  return {out, at};
}

// Tests that worlds/iant.yaml is a valid world.
TEST(IantMotionCli, TheIantWorldIsValid) {
  const auto dir = formica::testing::Scratch("iant-motion-cli");
  const Outcome o = RunFormica("validate " + kSrc + "/worlds/iant.yaml", dir);
  EXPECT_EQ(o.code, 0) << o.err;
}

// Tests that a bad value of each new key is refused with exit 2 at its file:line.
TEST(IantMotionCli, BadValuesOfEachNewKeyAreRefusedAtTheirLine) {
  const auto dir = formica::testing::Scratch("iant-motion-cli");
  struct Case {
    std::string key, value, field, words;
  };
  const std::vector<Case> cases = {
      {"localisation", "dead_reckon", "sensing.localisation", "unknown localisation"},
      {"turn_tolerance_deg", "0", "robot.turn_tolerance_deg", "must be >= 0.01"},
      {"search_step_m", "-0.08", "robot.search_step_m", "must be >= 0.005"},
      {"speed_sd", "-0.1", "robot.motor.speed_sd", "must be >="},
      {"imbalance_sd", "0.9", "robot.motor.imbalance_sd", "<= 0.5"},
      {"sag_per_h", "1.5", "robot.motor.sag_per_h", "<= 0.9"},
      {"turn_efficiency", "0", "robot.motor.turn_efficiency", "must be >= 0.05"},
      {"turn_sd", "fast", "robot.motor.turn_sd", ""},
      {"deviation1_sd_deg", "-2", "sensing.compass.deviation1_sd_deg", "must be >="},
      {"deviation2_sd_deg", "90", "sensing.compass.deviation2_sd_deg", "<= 45"},
      {"resolution_deg", "-0.1", "sensing.compass.resolution_deg", "must be >="},
      {"method", "sonar", "sensing.nest_fix.method", "unknown nest fix method"},
      {"range_sigma_m", "-0.02", "sensing.nest_fix.range_sigma_m", "must be >="},
      {"range_max_m", "0", "sensing.nest_fix.range_max_m", "must be >"},
      {"bearing_sigma_deg", "50", "sensing.nest_fix.bearing_sigma_deg", "<= 45"},
      {"search_after_avoid", "turn", "robot.search_after_avoid", "unknown search_after_avoid 'turn' (known: resume, adopt)"},
      {"obstacles_past_goal", "true", "robot.obstacles_past_goal", "unknown obstacles_past_goal 'true' (known: avoid, ignore)"},
  };
  for (const Case& c : cases) {
    const auto [text, line] = WithValue(c.key, c.value);
    ASSERT_GT(line, 0) << c.key << " not in worlds/iant.yaml";
    const std::string file = Write(dir, "bad-" + c.key + ".yaml", text).string();
    SCOPED_TRACE(c.key);
    formica::testing::ExpectValidateRefuses(dir, file, line, {c.field, c.words});
  }
}

}  // namespace
