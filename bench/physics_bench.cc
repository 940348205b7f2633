// CPU time of one physics-world evaluation and its split (physics, control,
// sensing; the camera's render and decode), for the paper world (6 robots, 256 tags,
// 10 x 10 m, 1800 s) or another (--world, e.g. worlds/iant.yaml) and a scaled one
// (60 robots, 2,560 tags, 30 x 30 m), with the cost per robot-second.
//
//   build/bin/physics_bench [--world FILE] [--duration S] [--seed N] [--no-scale] [--set key=value ...]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "app/builtins.h"
#include "core/params.h"
#include "core/world_spec.h"
#include "physics/physics_sim.h"

namespace {

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void RunOne(const char* label, const formica::WorldSpec& w, const formica::Genome& g, std::uint64_t seed) {
  const double t0 = ThreadCpuSeconds();
  formica::physics::PhysicsSim sim(w, g, formica::SeedsForReplicate(seed, 0));
  sim.set_timing(true);
  const double t1 = ThreadCpuSeconds();
  sim.Run();
  const double t2 = ThreadCpuSeconds();
  const formica::EvaluationResult r = sim.Result();
  const auto& ph = sim.times();
  const double run = t2 - t1;
  const double robot_s = w.robots * sim.time_s();
  std::printf("%s: %d robots, %zu tags, %.0f s simulated\n", label, w.robots, sim.tags().size(), sim.time_s());
  std::printf("  CPU per evaluation: %.3f s (build %.3f s + run %.3f s), %.0fx faster than real time\n",
              t2 - t0, t1 - t0, run, sim.time_s() / (t2 - t0));
  std::printf("  split (wall, in the run): physics %.3f s (collision %.3f, solver %.3f, the rest %.3f), control %.3f s, sensing %.3f s\n",
              ph.physics_s, ph.collision_s, ph.solver_s, ph.physics_s - ph.collision_s - ph.solver_s, ph.control_s,
              ph.sensing_s);
  if (ph.render_s + ph.detect_s > 0) {
    std::printf("  camera (part of control): render %.3f s, detect %.3f s; %.0f frames rendered, %.0f gated, %.0f tags decoded\n",
                ph.render_s, ph.detect_s, r.metric("camera_frames"), r.metric("camera_frames_gated"), r.metric("tags_decoded"));
    std::printf("  detection miss rate %.3f (%.0f passes), decoder miss rate %.3f (%.0f whole passes), neighbour-count miss rate %.3f\n",
                1 - r.metric("tag_detections") / std::max(1.0, r.metric("tag_passes")), r.metric("tag_passes"),
                1 - r.metric("tag_detections_whole") / std::max(1.0, r.metric("tag_passes_whole")), r.metric("tag_passes_whole"),
                1 - r.metric("neighbours_counted") / std::max(1.0, r.metric("neighbours_true")));
  }
  std::printf("  per robot-second: %.2f us CPU\n", 1e6 * run / robot_s);
  std::printf("  collected %d, ok %s %s, pickups %.0f, robot collisions %.0f, pickup error %.3f m\n", r.collected,
              r.ok ? "yes" : "no", r.failure.c_str(), r.metric("pickups"), r.metric("robot_collisions"),
              r.metric("pickup_error_mean_m"));
}

}  // namespace

int main(int argc, char** argv) {
  double duration = 1800;
  std::uint64_t seed = 1;
  bool scale = true;
  std::string world = std::string(FORMICA_SOURCE_DIR) + "/worlds/paper-physics.yaml";
  std::vector<formica::ConfigOverride> sets;
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--duration") && k + 1 < argc) duration = std::atof(argv[++k]);
    else if (!std::strcmp(argv[k], "--seed") && k + 1 < argc) seed = std::strtoull(argv[++k], nullptr, 10);
    else if (!std::strcmp(argv[k], "--no-scale")) scale = false;
    else if (!std::strcmp(argv[k], "--world") && k + 1 < argc) world = argv[++k];
    else if (!std::strcmp(argv[k], "--set") && k + 1 < argc) sets.push_back(formica::ConfigOverride::Parse(argv[++k]));
    else {
      std::fprintf(stderr, "usage: %s [--world FILE] [--duration S] [--seed N] [--no-scale] [--set key=value ...]\n", argv[0]);
      return 2;
    }
  }
  try {
    const formica::Registry reg = formica::BuiltinRegistry();
    const std::string d = "evaluation.duration_s=" + std::to_string(duration);
    sets.push_back(formica::ConfigOverride::Parse(d));
    formica::WorldSpec w = formica::LoadWorldFile(world, sets, reg);
    const formica::Genome g = formica::LoadGenomeFile(std::string(FORMICA_SOURCE_DIR) + "/worlds/params/paper-evolved.yaml",
                                                      w.controller->parameters(), w.controller_id);
    RunOne(std::filesystem::path(world).stem().string().c_str(), w, g, seed);
    if (scale) {
      std::vector<formica::ConfigOverride> o;
      for (const char* s : {"arena.size_m=30", "arena.cells=270", "nest.cell=[135, 135]", "robots.count=60",
                            "layout.singles=640",
                            "layout.piles=[{count: 160, size: 4}, {count: 40, size: 16}, {count: 10, size: 64}]"}) {
        o.push_back(formica::ConfigOverride::Parse(s));
      }
      o.insert(o.end(), sets.begin(), sets.end());
      formica::WorldSpec big = formica::LoadWorldFile(world, o, reg);
      RunOne("scaled", big, g, seed);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
