// The camera detector in the loop: a camera-mode evaluation collects resources, is
// bit-identical when repeated, and gating frames with no tag or no new tag changes nothing.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/builtins.h"
#include "core/params.h"
#include "core/world_spec.h"
#include "physics/physics_sim.h"
#include "render/gl.h"
#include "tests/render/offscreen.h"

namespace formica::physics {
namespace {


const std::string kSrc = FORMICA_SOURCE_DIR;

struct CameraRun {
  EvaluationResult result;
  long frames = 0, gated = 0;
};

CameraRun RunCamera(const std::vector<std::string>& sets, std::uint64_t seed = 3) {
  const Registry registry = BuiltinRegistry();
  std::vector<ConfigOverride> overrides;
  for (const std::string& s : sets) overrides.push_back(ConfigOverride::Parse(s));
  const WorldSpec world = LoadWorldFile(kSrc + "/worlds/paper-physics-camera.yaml", overrides, registry);
  const Genome genome = LoadGenomeFile(kSrc + "/worlds/params/paper-evolved.yaml", world.controller->parameters(),
                                       world.controller_id);
  PhysicsSim sim(world, genome, SeedsForReplicate(seed, 0));
  sim.Run();
  CameraRun out;
  out.result = sim.Result();
  out.frames = static_cast<long>(out.result.metric("camera_frames"));
  out.gated = static_cast<long>(out.result.metric("camera_frames_gated"));
  return out;
}

// Every metric but the frame and decode bookkeeping, which gating is there to change.
bool Bookkeeping(const std::string& name) {
  return name == "camera_frames" || name == "camera_frames_gated" || name == "tags_decoded" || name == "decoded_unusable";
}

std::vector<Metric> Comparable(const EvaluationResult& r) {
  std::vector<Metric> out;
  for (const Metric& m : r.metrics) {
    if (!Bookkeeping(m.name)) out.push_back(m);
  }
  return out;
}

void ExpectSame(const EvaluationResult& a, const EvaluationResult& b) {
  EXPECT_EQ(a.collected, b.collected);
  EXPECT_EQ(a.ok, b.ok);
  const std::vector<Metric> ma = Comparable(a), mb = Comparable(b);
  ASSERT_EQ(ma.size(), mb.size());
  for (std::size_t k = 0; k < ma.size(); ++k) {
    EXPECT_EQ(ma[k].name, mb[k].name);
    EXPECT_EQ(ma[k].value, mb[k].value) << ma[k].name;  // bit-identical
  }
}

const std::vector<std::string> kShort = {"evaluation.duration_s=100"};
// Image noise costs a normal draw per pixel the decoder reads, per frame: shorter runs
// where a run need not be long.
const std::vector<std::string> kNoisy = {"evaluation.duration_s=50"};

TEST(CameraMode, AShortEvaluationCollectsAndRepeatsBitForBit) {
  REQUIRE_OFFSCREEN();
  const CameraRun a = RunCamera(kShort), b = RunCamera(kShort);
  ASSERT_TRUE(a.result.ok) << a.result.failure;
  EXPECT_GT(a.result.collected, 0);
  EXPECT_GT(a.result.metric("tags_decoded"), 0);
  EXPECT_GT(a.frames, 0);
  // Found tags are decoded ones: every pickup followed a decode.
  EXPECT_LE(a.result.metric("pickups"), a.result.metric("tags_decoded"));
  ExpectSame(a.result, b.result);
  EXPECT_EQ(a.frames, b.frames);
}

TEST(CameraMode, GatingTagFreeFramesChangesNothing) {
  REQUIRE_OFFSCREEN();
  std::vector<std::string> off = kShort;
  off.push_back("sensing.camera.gating=false");
  // With image noise too: its draws are per robot and frame, so skipped frames move none.
  std::vector<std::string> noisy = kNoisy, noisy_off = kNoisy;
  noisy_off.push_back("sensing.camera.gating=false");
  noisy.push_back("sensing.camera.noise_sigma=4");
  noisy_off.push_back("sensing.camera.noise_sigma=4");
  const CameraRun gated = RunCamera(kShort), all = RunCamera(off);
  EXPECT_GT(gated.gated, 0);
  EXPECT_EQ(all.gated, 0);
  EXPECT_EQ(gated.frames + gated.gated, all.frames);  // the same frames were due
  ExpectSame(gated.result, all.result);
  // Frames in which every tag in the footprint was already sensed in its pass are skipped
  // too: fewer decodes for the same detections.
  EXPECT_LT(gated.result.metric("tags_decoded"), all.result.metric("tags_decoded"));
  EXPECT_GT(gated.result.metric("tag_detections"), 0);
  const CameraRun ngated = RunCamera(noisy), nall = RunCamera(noisy_off);
  ExpectSame(ngated.result, nall.result);
}

// Tests that robot.old_tags: pass_over (a search passes over tags read before, undecoded)
// changes no result but the search's detection counts and the frame and decode counts:
// the controller is told the same (an old tag is passed over either way), so what it
// collects, where it errs and what its neighbour counts see are the same bit for bit,
// and the search's passes are the unread tags' only.
TEST(CameraMode, PassingOverOldTagsChangesOnlyTheSearchsDetectionCounts) {
  REQUIRE_OFFSCREEN();
  const std::vector<std::string> read = {"evaluation.duration_s=200", "robot.collection=read"};
  std::vector<std::string> over = read;
  over.push_back("robot.old_tags=pass_over");
  const CameraRun decode = RunCamera(read), pass = RunCamera(over);
  ASSERT_TRUE(pass.result.ok) << pass.result.failure;
  EXPECT_GT(decode.result.collected, 5);
  EXPECT_EQ(decode.result.collected, pass.result.collected);
  auto search_counts = [](const std::string& name) {
    return name == "tag_passes" || name == "tag_detections" || name == "tag_passes_whole" || name == "tag_detections_whole";
  };
  ASSERT_EQ(decode.result.metrics.size(), pass.result.metrics.size());
  for (std::size_t k = 0; k < decode.result.metrics.size(); ++k) {
    const std::string& name = decode.result.metrics[k].name;
    if (Bookkeeping(name) || search_counts(name)) continue;
    EXPECT_EQ(decode.result.metrics[k].value, pass.result.metrics[k].value) << name;
  }
  // Old tags were passed over in searches (171 passes with them, 145 without, here)
  // and not decoded; the neighbour counts (count_tag_*, compared above) still see them.
  EXPECT_LT(pass.result.metric("tag_passes"), decode.result.metric("tag_passes"));
  EXPECT_LT(pass.frames, decode.frames);
  EXPECT_GT(pass.result.metric("count_tag_detections"), 0);
}

TEST(CameraMode, ImageNoiseIsSeededAndHasAnEffect) {
  REQUIRE_OFFSCREEN();
  std::vector<std::string> heavy = kShort;
  heavy.push_back("sensing.camera.noise_sigma=120");
  const CameraRun a = RunCamera(heavy), b = RunCamera(heavy), clean = RunCamera(kShort);
  ExpectSame(a.result, b.result);
  // Heavy noise (sigma 120 grey levels, half the range) makes the decoder miss most of
  // the tags: under half of the clean run's decodes (49 clean, 1 at sigma 120 in this run).
  EXPECT_GT(clean.result.metric("tags_decoded"), 8);
  EXPECT_LT(a.result.metric("tags_decoded"), 0.5 * clean.result.metric("tags_decoded"));
}

}  // namespace
}  // namespace formica::physics
