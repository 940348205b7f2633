// The camera detector's emergent miss rate at search and at travel speed, and its
// cost per frame: one iAnt driven straight (direct wheel commands) over a strip of
// tags laid across its path at random lateral offsets and yaws, its rendered camera
// decoded by the tag detector every control period (10 Hz), for each decimation.
//
//   build/bin/camera_bench [--tags N] [--seed S]
//
// A pass is a tag whose centre entered the camera's ground footprint; "whole" passes
// are those in which the tag's black square lay wholly in the image in some frame.
// The detection miss rate counts every pass; the decoder miss rate only whole ones
// (the rest is geometry: tags that only grazed the view).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "app/builtins.h"
#include "core/params.h"
#include "core/random.h"
#include "core/world_spec.h"
#include "physics/physics_sim.h"


int main(int argc, char** argv) {
  using namespace formica;
  int tags = 120;
  std::uint64_t seed = 1;
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--tags") && k + 1 < argc) tags = std::atoi(argv[++k]);
    else if (!std::strcmp(argv[k], "--seed") && k + 1 < argc) seed = std::strtoull(argv[++k], nullptr, 10);
    else {
      std::fprintf(stderr, "usage: camera_bench [--tags N] [--seed S]\n");
      return 2;
    }
  }
  const Registry registry = BuiltinRegistry();
  const std::string src = FORMICA_SOURCE_DIR;
  std::printf("camera detector: one robot driving straight over %d tags (0.3 m apart along its path, lateral\n"
              "offsets uniform within the footprint's +-0.12 m, random yaw), 160 x 120 camera at 10 Hz\n", tags);
  std::printf("%-8s %-9s %8s %8s %8s %10s %12s %14s %10s\n", "speed", "decimate", "passes", "decoded", "whole",
              "miss rate", "decoder miss", "ms/frame (r+d)", "frames");
  for (double speed : {0.104, 0.417}) {
    for (int decimate : {1, 2}) {
      std::vector<ConfigOverride> sets = {ConfigOverride::Parse("robots.count=1"),
                                          ConfigOverride::Parse("sensing.detector=camera"),
                                          ConfigOverride::Parse("sensing.camera.decimate=" + std::to_string(decimate)),
                                          ConfigOverride::Parse("sensing.camera.gating=false")};
      const WorldSpec world = LoadWorldFile(src + "/worlds/paper-physics.yaml", sets, registry);
      const Genome genome = LoadGenomeFile(src + "/worlds/params/paper-evolved.yaml", world.controller->parameters(),
                                           world.controller_id);
      Rng rng(seed);
      std::vector<Vec2> at;
      const double x0 = -4.2;
      for (int k = 0; k < tags; ++k) at.emplace_back(x0 + 0.3 * (k % 28), rng.Uniform(-0.115, 0.115));
      // Rows of 28 tags along an 8.4 m path; each row is a fresh run over the same path.
      long passes = 0, decoded = 0, whole = 0, whole_decoded = 0, frames = 0;
      double cpu = 0;
      for (int row = 0; row * 28 < tags; ++row) {
        std::vector<Vec2> row_tags(at.begin() + row * 28, at.begin() + std::min(tags, (row + 1) * 28));
        physics::PhysicsSim sim(world, genome, SeedsForReplicate(seed + static_cast<std::uint64_t>(row), 0), Layout{}, row_tags);
        sim.set_timing(true);
        // The camera sits 0.24 m ahead of the axle: start it short of the first tag.
        sim.Place(0, x0 - 0.6, 0.0, 0.0);
        const double w = speed / 0.04;
        while (sim.RootPose(0).translation().x() < x0 + 0.3 * 28 && sim.time_s() < 300) {
          // Held on the line y = 0 (open-loop driving drifts ~0.7 m over 9 m): a small
          // correction of the wheel speeds from the true lateral offset and heading.
          const Eigen::Isometry3d X = sim.RootPose(0);
          const double yaw = std::atan2(X.linear()(1, 0), X.linear()(0, 0));
          const double turn = std::clamp(-4.0 * X.translation().y() - 2.0 * yaw, -0.5, 0.5);
          sim.Script(0, w * (1 - turn), w * (1 + turn));
          sim.Step();
          sim.Sightings(0);
        }
        const EvaluationResult r = sim.Result();
        passes += static_cast<long>(r.metric("tag_passes"));
        decoded += static_cast<long>(r.metric("tag_detections"));
        whole += static_cast<long>(r.metric("tag_passes_whole"));
        whole_decoded += static_cast<long>(r.metric("tag_detections_whole"));
        frames += static_cast<long>(r.metric("camera_frames"));
        cpu += sim.times().render_s + sim.times().detect_s;
      }
      std::printf("%-8.3f %-9d %8ld %8ld %8ld %10.3f %12.3f %14.3f %10ld\n", speed, decimate, passes, decoded, whole,
                  passes ? 1.0 - static_cast<double>(decoded) / static_cast<double>(passes) : 0.0,
                  whole ? 1.0 - static_cast<double>(whole_decoded) / static_cast<double>(whole) : 0.0,
                  frames ? 1e3 * cpu / static_cast<double>(frames) : 0.0, frames);
    }
  }
  return 0;
}
