// `formica render`: a headless video (MP4) or still (PNG) of one physics-world
// evaluation, the same run `formica evaluate --seed S` makes as its first replicate.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/manifest.h"
#include "app/output.h"
#include "core/io.h"
#include "core/world_spec.h"
#include "physics/physics_sim.h"
#include "render/camera.h"
#include "render/gl.h"
#include "render/overlay.h"
#include "render/renderer.h"
#include "render/video_writer.h"

namespace formica::app {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct CameraChoice {
  enum class Kind { kOverview, kOblique, kRobot, kFollow } kind = Kind::kOverview;
  int robot = 0;
};

CameraChoice ParseCamera(const std::string& s) {
  CameraChoice c;
  auto robot_of = [&](const std::string& prefix) {
    const std::string n = s.substr(prefix.size());
    char* end = nullptr;
    const long v = std::strtol(n.c_str(), &end, 10);
    if (n.empty() || *end != '\0' || v < 0) {
      throw ConfigError("--camera", "camera", "'" + s + "': expected " + prefix + "N with N a robot number");
    }
    return static_cast<int>(v);
  };
  if (s == "overview") {
    c.kind = CameraChoice::Kind::kOverview;
  } else if (s == "oblique") {
    c.kind = CameraChoice::Kind::kOblique;
  } else if (s.rfind("robot:", 0) == 0) {
    c.kind = CameraChoice::Kind::kRobot;
    c.robot = robot_of("robot:");
  } else if (s.rfind("follow:", 0) == 0) {
    c.kind = CameraChoice::Kind::kFollow;
    c.robot = robot_of("follow:");
  } else {
    throw ConfigError("--camera", "camera", "unknown camera '" + s + "' (known: overview, oblique, robot:N, follow:N)");
  }
  return c;
}

std::pair<int, int> ParseSize(const std::string& s) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 2 || h < 2 ||
      w > 8192 || h > 8192) {
    throw ConfigError("--size", "size", "'" + s + "': expected WxH, each in [2, 8192], e.g. 1280x720");
  }
  return {w, h};
}

// Distance at which a camera with this view sees a square of side `side` whole.
double FitDistance(const render::Intrinsics& K, double side) {
  const double half = 0.5 * side;
  return std::max(half / std::tan(0.5 * K.hfov_rad), half / std::tan(0.5 * K.vfov_rad()));
}

// One line on a terminal, rewritten in place; nothing when stderr is not a terminal.
class ProgressBar {
 public:
  explicit ProgressBar(long total) : total_(total), on_(::isatty(STDERR_FILENO) != 0) {}
  void Update(long done, double sim_s) {
    if (!on_) return;
    const int pct = static_cast<int>(100 * done / std::max(1L, total_));
    if (pct == last_) return;
    last_ = pct;
    const int width = 30, filled = width * pct / 100;
    std::fprintf(stderr, "\r  [%s%s] %3d%%  frame %ld/%ld  t = %.1f s", std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - filled), ' ').c_str(), pct, done, total_, sim_s);
    std::fflush(stderr);
  }
  void Done() {
    if (on_) std::fprintf(stderr, "\n");
  }

 private:
  long total_;
  bool on_;
  int last_ = -1;
};

// The picture-in-picture's layout: the inset scaled by `scale`, `margin` pixels from the
// top-right corner, inside a white `border`.
constexpr int kPipMargin = 12, kPipBorder = 2;

// The inset's scale in a frame `frame_width` wide.
int PipScale(int frame_width, int inset_width) { return std::max(1, frame_width / (4 * inset_width)); }

// Places `inset` (scaled by `scale`, nearest) at the top-right corner of `frame`, framed in
// white; the frame must hold it (checked before the run: see RunRender).
void PictureInPicture(render::Image& frame, const render::Image& inset, int scale) {
  const int w = inset.width * scale, h = inset.height * scale, border = kPipBorder;
  const int x0 = frame.width - w - kPipMargin, y0 = kPipMargin;
  FORMICA_THROW_UNLESS(x0 >= border && y0 + h + border <= frame.height, frame.width, frame.height, w, h);
  for (int y = -border; y < h + border; ++y) {
    for (int x = -border; x < w + border; ++x) {
      std::uint8_t* p = frame.row(y0 + y) + 3 * (x0 + x);
      if (x < 0 || y < 0 || x >= w || y >= h) {
        p[0] = p[1] = p[2] = 255;
        continue;
      }
      const int sx = x / scale, sy = y / scale;
      for (int c = 0; c < 3; ++c) p[c] = inset.at(sx, sy, inset.channels == 1 ? 0 : c);
    }
  }
}

// Robot i's colour in trails (the viewer's palette: docs/traces.md).
render::Rgb RobotColour(int i) {
  static const render::Rgb kPalette[] = {{230, 25, 75},  {60, 180, 75},   {67, 99, 216},  {245, 130, 49},
                                         {66, 212, 244}, {240, 50, 230},  {191, 239, 69}, {250, 190, 212},
                                         {220, 190, 255}, {255, 225, 25}, {70, 153, 144}, {154, 99, 36}};
  return kPalette[static_cast<std::size_t>(i) % (sizeof kPalette / sizeof kPalette[0])];
}

// m:ss.s
std::string Clock(double t) {
  const int m = static_cast<int>(std::floor(t / 60 + 1e-9));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%d:%04.1f", m, std::max(0.0, t - 60.0 * m));
  return buf;
}

// The tags in the robot's view this pass outlined in its camera's image: green where its
// detector has reported the tag, orange where the detector saw it but the injected miss
// dropped it, blue where it is in view and not (yet) detected.
void OutlineSensed(render::Image& image, const render::CameraView& cam, const render::SceneState& state,
                   const std::vector<physics::InView>& sensed, double tag_size_m, double tag_thickness_m) {
  for (const physics::InView& e : sensed) {
    if (e.tag < 0 || static_cast<std::size_t>(e.tag) >= state.tags.size()) continue;
    const Eigen::Isometry3d& X = state.tags[static_cast<std::size_t>(e.tag)].X_WT;
    const double h = 0.5 * tag_size_m;
    std::vector<Eigen::Vector2d> corners;
    for (const auto& [sx, sy] : {std::pair{-1, -1}, std::pair{1, -1}, std::pair{1, 1}, std::pair{-1, 1}}) {
      const auto uv = render::ProjectToPixel(cam, X * Eigen::Vector3d(sx * h, sy * h, 0.5 * tag_thickness_m));
      if (!uv) break;
      corners.push_back(*uv);
    }
    if (corners.size() != 4) continue;
    const render::Rgb colour = !e.detected ? render::Rgb{60, 140, 255} : e.keep ? render::Rgb{40, 220, 60} : render::Rgb{255, 150, 20};
    render::DrawOutline(image, corners, colour, 2);
  }
}

}  // namespace

void AddRenderOptions(CLI::App& app, RenderCommandOptions& o) {
  app.add_option("--world", o.world, "a physics world file (YAML)")->required();
  app.add_option("--params", o.params, "parameter file (YAML)")->required();
  AddSeedOption(app, o.seed, "master seed: the run is evaluate's first replicate with this seed");
  app.add_option("--duration", o.duration_s, "simulated seconds of video; for a .png, the time of the still")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("--start", o.start_s, "a video starts at this simulated time (the run before it is simulated, not drawn)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("--fps", o.fps, "video frames per second")->check(CLI::Range(1, 240));
  app.add_option("--size", o.size, "frame size WxH (default 1280x720; robot:N: the camera's own size)");
  app.add_option("--camera", o.camera, "overview | oblique | robot:N (its down camera) | follow:N");
  app.add_option("--pip", o.pip, "picture-in-picture of robot N's camera (overview, oblique and follow)")
      ->check(CLI::Range(0, 100000));
  app.add_option("--samples", o.samples, "multisampling of the view (1 = none)")->check(CLI::Range(1, 16));
  app.add_option("--set", o.sets, "override a world key, e.g. evaluation.duration_s=60");
  app.add_option("--out", o.out, "output .mp4 (H.264, yuv420p) or .png")->required();
  app.add_option("--trails", o.trails_s,
                 "seconds of each robot's true path (solid) and estimated path (dashed) drawn behind it; 0: none "
                 "(default: 60 in the overview, none in the other views)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_flag("--hud,!--no-hud", o.hud, "the clock and the collected count in the frame's corner (on by default)");
  auto own_camera = [&o] { return o.camera.rfind("robot:", 0) == 0; };
  auto png = [&o] { return std::filesystem::path(o.out).extension() == ".png"; };
  RefuseWhereInapplicable(
      app, {{"--pip", [own_camera] { return !own_camera(); }, "--camera robot:N already shows the robot's own camera"},
            {"--samples", [own_camera] { return !own_camera(); }, "--camera robot:N renders as the robot's camera sees (no multisampling)"},
            {"--fps", [png] { return !png(); }, "a .png is one still (--duration sets its time)"},
            {"--start", [png] { return !png(); }, "a .png is one still (--duration sets its time)"},
            {"--trails", [own_camera] { return !own_camera(); }, "--camera robot:N shows what the robot's camera sees"}});
}

namespace {

// What a render shows: the world, the genome, the view and its size, and the stretch of time.
struct RenderPlan {
  WorldSpec world;
  Genome genome;
  CameraChoice choice;
  render::Intrinsics K, K_pip;
  bool video = false, pip = false;
  double start = 0, duration = 0;
};

// Reads the world and parameters and checks every option against them.
RenderPlan PlanRender(const RenderCommandOptions& o, const Registry& registry, bool video) {
  const CameraChoice choice = ParseCamera(o.camera);

  std::vector<ConfigOverride> overrides;
  for (const std::string& s : o.sets) overrides.push_back(ConfigOverride::Parse(s));
  const WorldSpec world = LoadWorldFile(o.world, overrides, registry);
  if (world.engine_id != "physics") {
    throw ConfigError(o.world, "engine", "formica render draws the physics world; this world's engine is '" + world.engine_id + "'");
  }
  const Genome genome = LoadGenomeFile(o.params, world.controller->parameters(), world.controller_id, &registry, world.file);
  const physics::PhysicsSpec& spec = physics::PhysicsDataOf(world).spec;
  // Each robot number names its own option.
  auto check_robot = [&](const std::string& option, int n) {
    if (n >= world.robots) {
      throw ConfigError(option, "", "robot " + std::to_string(n) + " does not exist (the world has " +
                                        std::to_string(world.robots) + " robots, 0.." + std::to_string(world.robots - 1) + ")");
    }
  };
  if (choice.kind == CameraChoice::Kind::kRobot || choice.kind == CameraChoice::Kind::kFollow) check_robot("--camera", choice.robot);
  if (o.pip >= 0) check_robot("--pip", o.pip);
  if (video && o.start_s >= world.duration_s) {
    throw ConfigError("--start", "start", "the run ends at " + FormatDouble(world.duration_s) + " s (evaluation.duration_s); a video cannot start at " +
                                              FormatDouble(o.start_s) + " s");
  }
  const double start = video ? o.start_s : 0;
  const double duration = std::min(o.duration_s, world.duration_s - start);

  // The view's intrinsics.
  render::Intrinsics K;
  if (choice.kind == CameraChoice::Kind::kRobot) {
    K = render::Intrinsics{spec.camera_width, spec.camera_height, spec.camera_hfov_rad, 0.01, 50};
  } else {
    K = render::Intrinsics{1280, 720, 60.0 * kPi / 180.0, 0.05, 500};
  }
  if (!o.size.empty()) {
    const auto [w, h] = ParseSize(o.size);
    K.width = w;
    K.height = h;
  }
  const render::Intrinsics K_pip{spec.camera_width, spec.camera_height, spec.camera_hfov_rad, 0.01, 50};
  const bool pip = o.pip >= 0 && choice.kind != CameraChoice::Kind::kRobot;
  if (pip) {
    // The inset must fit the frame: refuse a frame too small rather than drop it.
    const int scale = PipScale(K.width, K_pip.width);
    const int min_w = K_pip.width * scale + kPipMargin + kPipBorder, min_h = K_pip.height * scale + kPipMargin + kPipBorder;
    if (K.width < min_w || K.height < min_h) {
      throw ConfigError("--pip", "", "robot " + std::to_string(o.pip) + "'s " + std::to_string(K_pip.width) + "x" +
                                         std::to_string(K_pip.height) + " camera inset needs a frame of at least " +
                                         std::to_string(min_w) + "x" + std::to_string(min_h) + "; --size is " +
                                         std::to_string(K.width) + "x" + std::to_string(K.height));
    }
  }
  return RenderPlan{world, genome, choice, K, K_pip, video, pip, start, duration};
}

// One render: the run, its renderers, the robots' trails and the frames taken.
class RenderRun {
 public:
  // `writer`: the video's, opened (null for a still).
  RenderRun(const RenderCommandOptions& o, const RenderPlan& plan, std::unique_ptr<render::VideoWriter> writer)
      : o_(o),
        world(plan.world),
        choice(plan.choice),
        K(plan.K),
        K_pip(plan.K_pip),
        video(plan.video),
        pip(plan.pip),
        start(plan.start),
        duration(plan.duration),
        sim(plan.world, plan.genome, SeedsForReplicate(o.seed, 0)),
        scene(sim.scene()),
        side(scene.arena_size_m + 2 * scene.fence_thickness_m),
        own(choice.kind == CameraChoice::Kind::kRobot),
        trails_s(own ? 0 : o.trails_s >= 0 ? o.trails_s : choice.kind == CameraChoice::Kind::kOverview ? 60 : 0),
        trail(static_cast<std::size_t>(plan.world.robots)),
        text_scale(std::max(1, K.width / 400)),
        frames(video ? std::max(1L, static_cast<long>(std::floor(duration * o.fps + 1e-9))) : 1),
        writer_(std::move(writer)) {
    render::RenderOptions ro;
    ro.samples = choice.kind == CameraChoice::Kind::kRobot ? 1 : o.samples;
    renderer = std::make_unique<render::Renderer>(sim.scene(), ro);
    if (pip) pip_renderer = std::make_unique<render::Renderer>(sim.scene());
  }

  // Runs to the asked duration, taking every frame; the wall time.
  double Run() {
    const RenderCommandOptions& o = o_;
    record();
    ProgressBar progress(frames);
    // Frame k shows the world at start + k / fps: taken after the physics step that reaches it.
    const auto wall0 = std::chrono::steady_clock::now();
    auto due = [&](long k) { return (video ? start + static_cast<double>(k) / o.fps : duration) - 1e-9; };
    if (due(0) <= 0) take();
    sim.set_step_observer([&](double t) {
      while (taken < frames && t >= due(taken)) take();
      progress.Update(taken, t);
    });
    // The run goes on to the asked duration (the last frame lies within its last 1 / fps).
    while (!sim.failed() && (taken < frames || sim.time_s() < start + duration - 1e-9) && sim.time_s() < world.duration_s - 1e-9) {
      sim.Step();
      record();
    }
    sim.set_step_observer(nullptr);
    progress.Done();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  }

  // Writes the video or still, its manifest, and the summary lines; the exit code.
  int Finish(const std::vector<std::string>& argv, double wall_s) {
    const RenderCommandOptions& o = o_;
    if (writer_) {
      writer_->Finish();
    } else {
      render::WritePng(o.out, frame);
    }
    nlohmann::json extra;
    extra["subcommand"] = "render";
    extra["camera"] = o.camera;
    extra["frames"] = taken;
    extra["fps"] = video ? o.fps : 0;
    extra["start_s"] = start;
    extra["size"] = std::to_string(K.width) + "x" + std::to_string(K.height);
    extra["simulated_s"] = sim.time_s();
    extra["collected"] = sim.collected();
    extra["ok"] = !sim.failed();
    extra["failure"] = sim.Result().failure;
    extra["overrides"] = o.sets;
    extra["wall_s"] = wall_s;
    extra["renderer"] = render::ThreadContext().description();
    const nlohmann::json manifest = MakeManifest(argv, o.seed, {{"world", o.world}, {"params", o.params}}, extra);
    WriteFileAtomic(o.out + ".json", manifest.dump(2) + "\n");

    // Through Out(): formica's stdout is its own (main.cc gives fd 1 to stderr).
    char line[512];
    std::snprintf(line, sizeof line, ": %ld frame%s of %dx%d, %.1f s simulated, collected %d%s\n", taken, taken == 1 ? "" : "s",
                  K.width, K.height, sim.time_s(), sim.collected(), sim.failed() ? " (the run failed)" : "");
    Out() << o.out << line;
    std::snprintf(line, sizeof line, "  wall %.1f s (render %.1f s, encode %.1f s, physics and the rest %.1f s); manifest ", wall_s,
                  render_s, encode_s, wall_s - render_s - encode_s);
    Out() << line << o.out << ".json\n";
    if (sim.failed()) {
      std::cerr << "formica render: the run failed at t = " << sim.time_s() << " s: " << sim.Result().failure << "\n";
      return 1;
    }
    return 0;
  }

 private:
  // The view's pose (and near and far planes) for the frame.
  render::CameraView view() {
    render::CameraView cam;
    cam.K = K;
    switch (choice.kind) {
      case CameraChoice::Kind::kOverview: {
        const double d = 1.04 * FitDistance(K, side);
        cam.K.near_m = 0.05 * d;
        cam.K.far_m = 2 * d;
        cam.X_WC = render::LookAt({0, 0, d}, {0, 0, 0}, {0, 1, 0});
        break;
      }
      case CameraChoice::Kind::kOblique: {
        const double d = 1.15 * FitDistance(K, side), elevation = 55.0 * kPi / 180.0;
        cam.K.near_m = 0.05 * d;
        cam.K.far_m = 3 * d;
        cam.X_WC = render::LookAt({0, -d * std::cos(elevation), d * std::sin(elevation)}, {0, 0, 0});
        break;
      }
      case CameraChoice::Kind::kRobot:
        cam.X_WC = sim.CameraPose(choice.robot);
        break;
      case CameraChoice::Kind::kFollow: {
        // Behind and above the robot, turning with it smoothly (a first-order lag).
        const Eigen::Isometry3d X_WR = sim.RootPose(choice.robot);
        const double yaw = std::atan2(X_WR.linear()(1, 0), X_WR.linear()(0, 0));
        if (!follow_started) {
          follow_yaw = yaw;
          follow_started = true;
        }
        follow_yaw += 0.08 * std::remainder(yaw - follow_yaw, 2 * kPi);
        const Eigen::Vector3d p = X_WR.translation();
        const Eigen::Vector3d eye = p + Eigen::Vector3d(-1.2 * std::cos(follow_yaw), -1.2 * std::sin(follow_yaw), 0.9);
        cam.K.near_m = 0.02;
        cam.K.far_m = 100;
        cam.X_WC = render::LookAt(eye, {p.x(), p.y(), 0.05});
        break;
      }
    }
    return cam;
  }

  // Every robot's true and estimated position at this control period (trails).
  void record() {
    if (trails_s <= 0) return;
    for (int i = 0; i < world.robots; ++i) {
      const Eigen::Vector3d p = sim.RootPose(i).translation();
      trail[static_cast<std::size_t>(i)].push_back({sim.time_s(), Vec2(p.x(), p.y()), sim.estimate(i).p_W});
    }
  }

  // Trails (the last trails_s seconds before the frame's time) and the clock and count.
  void overlay(render::Image& image, const render::CameraView& cam, double now) {
    const RenderCommandOptions& o = o_;
    if (trails_s > 0) {
      const double z = 0.004;  // just above the floor
      auto px = [&](Vec2 p) { return render::ProjectToPixel(cam, Eigen::Vector3d(p.x(), p.y(), z)); };
      const int width = std::max(1, K.width / 640);
      for (int i = 0; i < world.robots; ++i) {
        const render::Rgb c = RobotColour(i);
        const std::vector<Mark>& m = trail[static_cast<std::size_t>(i)];
        const auto first = std::lower_bound(m.begin(), m.end(), now - trails_s, [](const Mark& a, double t) { return a.t < t; });
        double dashed = 0;
        for (auto it = first; it != m.end() && it + 1 != m.end() && (it + 1)->t <= now + 1e-9; ++it) {
          const auto a = px(it->p), b = px((it + 1)->p), ae = px(it->est), be = px((it + 1)->est);
          if (a && b) render::DrawLine(image, *a, *b, c, width);
          if (ae && be) {
            render::DrawLine(image, *ae, *be, c, width, 4 * width, dashed);
            dashed += (*be - *ae).norm();
          }
        }
        // The estimate now, joined to the truth.
        const Eigen::Vector3d p = sim.RootPose(i).translation();
        const auto a = px(Vec2(p.x(), p.y())), e = px(sim.estimate(i).p_W);
        if (a && e) {
          render::DrawLine(image, *a, *e, render::Rgb{255, 255, 255}, width);
          render::DrawOutline(image, {*e + Eigen::Vector2d(-3, -3) * width, *e + Eigen::Vector2d(3, -3) * width,
                                      *e + Eigen::Vector2d(3, 3) * width, *e + Eigen::Vector2d(-3, 3) * width},
                              c, width);
        }
      }
    }
    if (o.hud) {
      const std::string text = "T " + Clock(now) + "   COLLECTED " + std::to_string(sim.collected()) + "/" +
                               std::to_string(world.layout->resource_count());
      render::DrawText(image, 4 * text_scale, 4 * text_scale, text, text_scale, render::Rgb{255, 255, 255});
    }
  }

  void take() {
    const RenderCommandOptions& o = o_;
    const auto t0 = std::chrono::steady_clock::now();
    const render::SceneState state = sim.Snapshot();
    const render::CameraView cam = view();
    renderer->Render(state, cam, frame, 3);
    const double now = video ? start + static_cast<double>(taken) / o.fps : duration;
    overlay(frame, cam, now);
    if (pip) {
      const render::CameraView pip_cam{sim.CameraPose(o.pip), K_pip};
      pip_renderer->Render(state, pip_cam, inset, 3);
      OutlineSensed(inset, pip_cam, state, sim.SensedNow(o.pip), scene.tag_size_m, scene.tag_thickness_m);
      PictureInPicture(frame, inset, PipScale(K.width, K_pip.width));
    }
    const auto t1 = std::chrono::steady_clock::now();
    if (writer_) writer_->Add(frame);
    const auto t2 = std::chrono::steady_clock::now();
    render_s += std::chrono::duration<double>(t1 - t0).count();
    encode_s += std::chrono::duration<double>(t2 - t1).count();
    ++taken;
  }

  struct Mark {
    double t;
    Vec2 p, est;
  };
  const RenderCommandOptions& o_;
  const WorldSpec& world;
  const CameraChoice choice;
  const render::Intrinsics K, K_pip;
  const bool video, pip;
  const double start, duration;
  physics::PhysicsSim sim;
  const render::SceneDesc& scene;
  const double side;
  double follow_yaw = 0;
  bool follow_started = false;
  const bool own;
  const double trails_s;
  std::vector<std::vector<Mark>> trail;
  const int text_scale;
  const long frames;
  std::unique_ptr<render::VideoWriter> writer_;
  std::unique_ptr<render::Renderer> renderer, pip_renderer;
  render::Image frame, inset;
  long taken = 0;
  double render_s = 0, encode_s = 0;
};

}  // namespace

int RunRender(const RenderCommandOptions& o, const Registry& registry, const std::vector<std::string>& argv) {
  namespace fs = std::filesystem;
  const std::string ext = fs::path(o.out).extension().string();
  const bool video = ext == ".mp4";
  if (!video && ext != ".png") throw ConfigError("--out", "out", "'" + o.out + "': expected a .mp4 or .png file");
  PrepareOut(o.out, OutKind::kFile, "render");
  const RenderPlan plan = PlanRender(o, registry, video);
  // Open the output first so a bad path or size fails before any work.
  std::unique_ptr<render::VideoWriter> writer;
  if (video) {
    render::VideoOptions vo;
    vo.fps = o.fps;
    vo.threads = 0;  // x264's own frame threads encode while the next frame renders
    writer = std::make_unique<render::VideoWriter>(o.out, plan.K.width, plan.K.height, vo);
  }
  // The rasteriser draws in this thread (measured on 2 cores: helper threads gained
  // nothing while the encoder's threads are busy); LP_NUM_THREADS overrides.
  render::SetRasterThreads(0);
  RenderRun run(o, plan, std::move(writer));
  const double wall_s = run.Run();
  return run.Finish(argv, wall_s);
}

}  // namespace formica::app
