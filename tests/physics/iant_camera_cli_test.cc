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
  // paper-physics-camera (its own camera line left out: the cases give theirs), keys after `sensing:`.
  const formica::testing::WorldLines w = formica::testing::ReadWorldLines("paper-physics-camera.yaml", "sensing:", "  camera: {");
  struct Case {
    std::string keys;   // inserted after `sensing:`
    int line;           // the bad line among them (1: the first)
    std::string words;  // in the message
  };
  const std::vector<Case> cases = {
      {"  camera:\n    exposure_s: -0.01\n", 2, "must be >= 0"},
      {"  camera:\n    exposure_s: 0.6\n", 2, "<= 0.5"},
      {"  camera:\n    exposure_s: fast\n", 2, "exposure_s"},
      {"  camera:\n    shot_sigma: -1\n", 2, "must be >= 0"},
      {"  camera:\n    defocus_px: -0.5\n", 2, "must be >= 0"},
      {"  camera:\n    defocus_px: 25\n", 2, "<= 20"},
      {"  camera:\n    light_amplitude: 1.5\n", 2, "<= 1"},
      {"  camera:\n    light_scale_m: 0\n", 2, "must be >= 0.01"},
      {"  camera:\n    light_seed: -4\n", 2, "must be >= 0"},
      {"  camera:\n    light_seed: 1.5\n", 2, "light_seed"},
      {"  camera:\n    exposure: 0.03\n", 2, "exposure"},
  };
  int n = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.keys);
    const auto world = Write(dir, "bad-" + std::to_string(n++) + ".yaml", w.With(c.keys));
    formica::testing::ExpectValidateRefuses(dir, world.string(), w.LineOf(c.line), {c.words});
  }
  const std::string good = w.With(
      "  camera: {width: 352, height: 288, hfov_deg: 60, exposure_s: 0.033, shot_sigma: 6, noise_sigma: 2,"
      " light_amplitude: 0.25, light_scale_m: 2.5, light_seed: 3}\n");
  const Outcome ok = RunFormica("validate " + Write(dir, "good.yaml", good).string(), dir);
  EXPECT_EQ(ok.code, 0) << ok.err;
}

}  // namespace
