// The camera's exposure keys as a user meets them (issue 15): `formica validate`
// refuses each new sensing.camera key's bad values at file:line, exit 2, and accepts
// the iAnt's settings.
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/app/cli_support.h"

namespace {

using formica::testing::Outcome;
using formica::testing::RunFormica;
using formica::testing::Slurp;
using formica::testing::Write;

const std::string kSrc = FORMICA_SOURCE_DIR;

// Tests that validate refuses a bad value of each camera exposure key at its file:line
// with exit 2, and that good values validate.
TEST(CameraCli, ValidateRefusesBadCameraKeysAtTheirLine) {
  const auto dir = formica::testing::Scratch("camera");
  // paper-physics-camera with the model's path made absolute and the keys after `sensing:`.
  std::istringstream in(Slurp(kSrc + "/worlds/paper-physics-camera.yaml"));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) {
    l = formica::testing::WithAbsoluteModel(l);
    if (l.find("  camera: {") == 0) continue;  // the world's own camera line: the cases give theirs
    lines.push_back(l);
  }
  std::size_t sensing = 0;
  while (sensing < lines.size() && lines[sensing] != "sensing:") ++sensing;
  ASSERT_LT(sensing, lines.size());
  struct Case {
    std::string keys;   // inserted after `sensing:`
    int line;           // the bad line, counted from `sensing:`
    std::string words;  // in the message
  };
  const std::vector<Case> cases = {
      {"  camera:\n    exposure_s: -0.01\n", 2, "must be >= 0"},
      {"  camera:\n    exposure_s: 0.6\n", 2, "<= 0.5"},
      {"  camera:\n    exposure_s: fast\n", 2, "exposure_s"},
      {"  camera:\n    shot_sigma: -1\n", 2, "must be >= 0"},
      {"  camera:\n    light_amplitude: 1.5\n", 2, "<= 1"},
      {"  camera:\n    light_scale_m: 0\n", 2, "must be >= 0.01"},
      {"  camera:\n    light_seed: -4\n", 2, "must be >= 0"},
      {"  camera:\n    light_seed: 1.5\n", 2, "light_seed"},
      {"  camera:\n    exposure: 0.03\n", 2, "exposure"},
  };
  int n = 0;
  for (const Case& c : cases) {
    std::string text;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      text += lines[k] + "\n";
      if (k == sensing) text += c.keys;
    }
    const auto world = Write(dir, "bad-" + std::to_string(n++) + ".yaml", text);
    const Outcome o = RunFormica("validate " + world.string(), dir);
    SCOPED_TRACE(c.keys);
    EXPECT_EQ(o.code, 2) << o.out << o.err;
    const std::string at = world.string() + ":" + std::to_string(sensing + 1 + static_cast<std::size_t>(c.line)) + ":";
    EXPECT_NE(o.err.find(at), std::string::npos) << "expected " << at << " in: " << o.err;
    EXPECT_NE(o.err.find(c.words), std::string::npos) << o.err;
  }
  std::string good;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    good += lines[k] + "\n";
    if (k == sensing) {
      good += "  camera: {width: 352, height: 288, hfov_deg: 60, exposure_s: 0.033, shot_sigma: 6, noise_sigma: 2,"
              " light_amplitude: 0.25, light_scale_m: 2.5, light_seed: 3}\n";
    }
  }
  const Outcome ok = RunFormica("validate " + Write(dir, "good.yaml", good).string(), dir);
  EXPECT_EQ(ok.code, 0) << ok.err;
}

}  // namespace
