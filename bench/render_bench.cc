// Cost of rendering the physics world (paper world: 6 robots, 256 tags, 10 x 10 m)
// with the OSMesa (llvmpipe) renderer.
//
// 1. Down-camera frames (--camera): each robot's camera image, 160 x 120 grey
//    (the world's sensing.camera size and hfov), read back into memory, on one core
//    (llvmpipe rasterises in the calling thread). The sim is stepped ~60 s first so
//    the robots are out among the tags; then N frames cycle through the robots, once
//    from one snapshot taken outside the timed loop (render only) and once taking a
//    snapshot per frame (snapshot + render). Thread CPU and wall ms/frame, frames/s,
//    tags drawn per frame, and the first frame's cost (context, scene upload, frame).
// 2. Overview video (--overview): a top-down camera over the whole arena, 1280 x 720
//    RGB, encoded to H.264 (preset veryfast, 1 encoder thread) at 30 fps, the sim
//    stepped whenever its time falls behind the frame time (control rate 10 Hz: one
//    step every 3 frames), with 4x MSAA and without. Render, encode and physics
//    ms/frame, total frames/s and its ratio to real time (fps / 30).
//
// llvmpipe's rasteriser threads are chosen once per process, before the first
// context: 0 (rasterise in the calling thread) unless --overview --raster-threads N.
// LP_NUM_THREADS in the environment wins over both.
//
//   build/bin/render_bench [--camera | --overview [--raster-threads N]] [--frames N]
//                          [--seconds S] [--out PATH] [--size WxH]
//
// With neither --camera nor --overview both parts run, part 1 first, in one process
// (raster threads 0). --frames: camera frames per loop (default 2000); --seconds:
// overview video length in simulated seconds (default 10); --size: the overview's
// size (default 1280x720); --out: the 4x MSAA overview video (default
// <build>/render_bench_overview.mp4; the 1-sample one goes next to it, "-msaa1").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "app/builtins.h"
#include "core/params.h"
#include "core/world_spec.h"
#include "physics/physics_sim.h"
#include "render/camera.h"
#include "render/gl.h"
#include "render/renderer.h"
#include "render/video_writer.h"

namespace {

namespace render = formica::render;
using formica::physics::PhysicsSim;

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Thread CPU, process CPU and wall time, accumulated over intervals.
struct Clock {
  double cpu = 0, proc = 0, wall = 0;
  double c0 = 0, p0 = 0, w0 = 0;
  void Start() {
    c0 = ThreadCpuSeconds();
    p0 = ProcessCpuSeconds();
    w0 = WallSeconds();
  }
  void Stop() {
    cpu += ThreadCpuSeconds() - c0;
    proc += ProcessCpuSeconds() - p0;
    wall += WallSeconds() - w0;
  }
};

struct Setup {
  formica::Registry reg = formica::BuiltinRegistry();
  formica::WorldSpec world;
  formica::Genome genome;
  Setup() {
    world = formica::LoadWorldFile(std::string(FORMICA_SOURCE_DIR) + "/worlds/paper-physics.yaml", {}, reg);
    genome = formica::LoadGenomeFile(std::string(FORMICA_SOURCE_DIR) + "/worlds/params/paper-evolved.yaml",
                                     world.controller->parameters(), world.controller_id);
  }
};

// Makes this thread's context (timed) and prints what it is, once.
struct ContextTime {
  double cpu = 0, wall = 0;
};
ContextTime MakeContext() {
  static bool made = false;
  ContextTime t;
  if (made) return t;
  made = true;
  const double c0 = ThreadCpuSeconds(), w0 = WallSeconds();
  const std::string description = render::ThreadContext().description();
  t.cpu = ThreadCpuSeconds() - c0;
  t.wall = WallSeconds() - w0;
  const char* lp = std::getenv("LP_NUM_THREADS");
  std::printf("context: %s; LP_NUM_THREADS=%s; made in %.1f ms wall, %.1f ms CPU\n", description.c_str(),
              lp ? lp : "(unset)", 1e3 * t.wall, 1e3 * t.cpu);
  return t;
}

// Part 1: the robots' down-camera frames.
void CameraFrames(const Setup& s, int frames) {
  const auto& spec = formica::physics::PhysicsDataOf(s.world).spec;
  const render::Intrinsics K{spec.camera_width, spec.camera_height, spec.camera_hfov_rad};
  PhysicsSim sim(s.world, s.genome, formica::SeedsForReplicate(1, 0));
  while (sim.time_s() < 60.0 - 1e-9 && !sim.failed()) sim.Step();
  const int robots = sim.robot_count();
  std::printf("\ndown-camera frames: %d x %d grey (channels 1), hfov %.1f deg, %d robots, %zu tags, at t = %.0f s\n",
              K.width, K.height, K.hfov_rad * 180.0 / 3.14159265358979323846, robots, sim.tags().size(), sim.time_s());

  // Warm-up: this thread's context, the scene's upload, the first frame.
  render::Image img;
  const render::SceneState snap = sim.Snapshot();
  const ContextTime ctx = MakeContext();
  const double c1 = ThreadCpuSeconds(), w1 = WallSeconds();
  render::Renderer renderer(sim.scene());
  const double c2 = ThreadCpuSeconds(), w2 = WallSeconds();
  renderer.Render(snap, render::CameraView{sim.CameraPose(0), K}, img, 1);
  const double c3 = ThreadCpuSeconds(), w3 = WallSeconds();
  std::printf("  first frame: %.1f ms wall, %.1f ms CPU = context %.1f / %.1f + scene upload %.1f / %.1f + frame %.2f / %.2f (wall / CPU)\n",
              1e3 * (ctx.wall + w3 - w1), 1e3 * (ctx.cpu + c3 - c1), 1e3 * ctx.wall, 1e3 * ctx.cpu, 1e3 * (w2 - w1),
              1e3 * (c2 - c1), 1e3 * (w3 - w2), 1e3 * (c3 - c2));

  // The rest of one cycle through the robots (each view's first draw), untimed
  // below: llvmpipe builds shader variants for new states on first use.
  const double c4 = ThreadCpuSeconds(), w4 = WallSeconds();
  for (int i = 1; i < robots; ++i) renderer.Render(snap, render::CameraView{sim.CameraPose(i), K}, img, 1);
  const double c5 = ThreadCpuSeconds(), w5 = WallSeconds();
  std::printf("  rest of the first cycle (%d frames): %.2f ms/frame wall, %.2f CPU\n", robots - 1,
              1e3 * (w5 - w4) / std::max(1, robots - 1), 1e3 * (c5 - c4) / std::max(1, robots - 1));

  {
    Clock clock;
    clock.Start();
    std::size_t bodies = 0;
    for (int f = 0; f < frames; ++f) bodies += sim.Snapshot().tags.size();
    clock.Stop();
    std::printf("  snapshot alone    (%d snapshots): %.3f ms each CPU (thread), %.3f ms wall (%zu tags each)\n", frames,
                1e3 * clock.cpu / frames, 1e3 * clock.wall / frames, bodies / static_cast<std::size_t>(frames));
  }

  for (int pass = 0; pass < 2; ++pass) {
    const bool with_snapshot = pass == 1;
    long tags = 0, robots_seen = 0;
    Clock clock;
    clock.Start();
    for (int f = 0; f < frames; ++f) {
      const int i = f % robots;
      const render::CameraView cam{sim.CameraPose(i), K};
      if (with_snapshot) {
        const render::SceneState state = sim.Snapshot();
        renderer.Render(state, cam, img, 1);
      } else {
        renderer.Render(snap, cam, img, 1);
      }
      tags += renderer.last_frame().tags_drawn;
      robots_seen += renderer.last_frame().robots_drawn;
    }
    clock.Stop();
    std::printf("  %s (%d frames): %.3f ms/frame CPU (thread), %.3f ms/frame wall, %.0f frames/s (CPU), %.0f frames/s (wall)\n",
                with_snapshot ? "snapshot + render" : "render only      ", frames, 1e3 * clock.cpu / frames,
                1e3 * clock.wall / frames, frames / clock.cpu, frames / clock.wall);
    std::printf("    process CPU %.3f ms/frame; tags drawn %.2f per frame, robots drawn %.2f per frame\n",
                1e3 * clock.proc / frames, static_cast<double>(tags) / frames, static_cast<double>(robots_seen) / frames);
  }
}

// Part 2, one pass: a whole overview video with `samples` multisampling.
void OverviewPass(const Setup& s, int width, int height, double seconds, int samples, const std::string& path) {
  PhysicsSim sim(s.world, s.genome, formica::SeedsForReplicate(1, 0));
  const render::SceneDesc& scene = sim.scene();
  // Top-down from above the centre; the vertical field of view (the narrower one at
  // 16:9) holds the arena, its fence and a margin.
  const double height_m = 12.0;
  const double half = 0.5 * scene.arena_size_m + scene.fence_thickness_m + 0.2;
  const double vfov = 2.0 * std::atan(half / (height_m - scene.fence_height_m));
  const double hfov = 2.0 * std::atan(std::tan(0.5 * vfov) * width / height);
  render::CameraView cam;
  cam.X_WC = render::LookAt({0, 0, height_m}, {0, 0, 0});
  cam.K = render::Intrinsics{width, height, hfov, 1.0, 2.0 * height_m};

  if (samples == 4) {
    std::printf("  camera: top-down from %.1f m above the centre, hfov %.1f deg, vfov %.1f deg (arena %.1f m square)\n",
                height_m, hfov * 180.0 / 3.14159265358979323846, vfov * 180.0 / 3.14159265358979323846,
                scene.arena_size_m);
  }
  Clock warm;
  warm.Start();
  render::Renderer renderer(scene, render::RenderOptions{samples});
  render::VideoWriter video(path, width, height, render::VideoOptions{30, 23, "veryfast", 1});
  warm.Stop();

  const long frames = std::lround(seconds * 30.0);
  Clock physics, snapshot, draw, encode;
  render::Image img;
  long steps = 0, tags = 0;
  Clock total;
  total.Start();
  for (long f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) / 30.0;
    physics.Start();
    while (sim.time_s() < t - 1e-9 && !sim.failed()) {
      sim.Step();
      ++steps;
    }
    physics.Stop();
    snapshot.Start();
    const render::SceneState state = sim.Snapshot();
    snapshot.Stop();
    draw.Start();
    renderer.Render(state, cam, img, 3);
    draw.Stop();
    tags += renderer.last_frame().tags_drawn;
    encode.Start();
    video.Add(img);
    encode.Stop();
  }
  encode.Start();
  video.Finish();
  encode.Stop();
  total.Stop();

  const double n = static_cast<double>(frames);
  const double fps = n / total.wall;
  std::printf("  samples=%d: %ld frames (%.1f s simulated, %ld control steps), %.1f tags drawn per frame -> %s\n", samples,
              frames, sim.time_s(), steps, static_cast<double>(tags) / n, path.c_str());
  std::printf("    set-up (scene upload + encoder open): %.1f ms wall\n", 1e3 * warm.wall);
  std::printf("    render   %7.2f ms/frame wall, %7.2f thread CPU, %7.2f process CPU (of which snapshot %.3f ms wall)\n",
              1e3 * (draw.wall + snapshot.wall) / n, 1e3 * (draw.cpu + snapshot.cpu) / n,
              1e3 * (draw.proc + snapshot.proc) / n, 1e3 * snapshot.wall / n);
  std::printf("    encode   %7.2f ms/frame wall, %7.2f thread CPU, %7.2f process CPU (incl. the final flush)\n",
              1e3 * encode.wall / n, 1e3 * encode.cpu / n, 1e3 * encode.proc / n);
  std::printf("    physics  %7.2f ms/frame wall, %7.2f thread CPU, %7.2f process CPU\n", 1e3 * physics.wall / n,
              1e3 * physics.cpu / n, 1e3 * physics.proc / n);
  std::printf("    total    %7.2f ms/frame wall, %7.2f thread CPU, %7.2f process CPU: %.1f frames/s, %.2fx real time at 30 fps\n",
              1e3 * total.wall / n, 1e3 * total.cpu / n, 1e3 * total.proc / n, fps, fps / 30.0);
}

// Part 2: the overview video, with 4x MSAA and without.
void Overview(const Setup& s, int width, int height, double seconds, const std::string& out) {
  std::printf("\noverview video: %d x %d RGB, H.264 (preset veryfast, 1 encoder thread), 30 fps, %.0f s simulated\n",
              width, height, seconds);
  std::string msaa1 = out;
  const std::size_t dot = msaa1.rfind('.');
  const std::size_t slash = msaa1.rfind('/');
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) msaa1.insert(dot, "-msaa1");
  else msaa1 += "-msaa1";
  OverviewPass(s, width, height, seconds, 4, out);
  OverviewPass(s, width, height, seconds, 1, msaa1);
}

int Usage(const char* argv0) {
  std::fprintf(stderr,
               "usage: %s [--camera | --overview [--raster-threads N]] [--frames N] [--seconds S] [--out PATH] "
               "[--size WxH]\n",
               argv0);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  bool camera = false, overview = false;
  int raster_threads = 0, frames = 2000, width = 1280, height = 720;
  bool threads_given = false;
  double seconds = 10;
  std::string out = std::string(FORMICA_BINARY_DIR) + "/render_bench_overview.mp4";
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--camera")) camera = true;
    else if (!std::strcmp(argv[k], "--overview")) overview = true;
    else if (!std::strcmp(argv[k], "--raster-threads") && k + 1 < argc) {
      raster_threads = std::atoi(argv[++k]);
      threads_given = true;
    } else if (!std::strcmp(argv[k], "--frames") && k + 1 < argc) frames = std::atoi(argv[++k]);
    else if (!std::strcmp(argv[k], "--seconds") && k + 1 < argc) seconds = std::atof(argv[++k]);
    else if (!std::strcmp(argv[k], "--out") && k + 1 < argc) out = argv[++k];
    else if (!std::strcmp(argv[k], "--size") && k + 1 < argc) {
      if (std::sscanf(argv[++k], "%dx%d", &width, &height) != 2 || width < 2 || height < 2) return Usage(argv[0]);
    } else return Usage(argv[0]);
  }
  if ((camera && overview) || (threads_given && !overview) || frames < 1 || seconds <= 0 || raster_threads < 0) {
    return Usage(argv[0]);
  }
  const bool run_camera = camera || !overview, run_overview = overview || !camera;
  try {
    // Before any context: 0 = rasterise in the calling thread (one core).
    render::SetRasterThreads(overview ? raster_threads : 0);
    const Setup s;
    if (run_camera) CameraFrames(s, frames);
    if (run_overview) MakeContext();
    if (run_overview) Overview(s, width, height, seconds, out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
