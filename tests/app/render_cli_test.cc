// `formica render` as a user meets it: videos that decode, the same run as
// `formica evaluate`, and bad input refused with exit code 2 and no half file.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "render/gl.h"
#include "tests/render/offscreen.h"
#include "render/image.h"
#include "tests/app/cli_support.h"
#include "tests/render/decode_video.h"

namespace {

namespace fs = std::filesystem;
using formica::testing::Outcome;
using formica::testing::RunFormica;
using formica::testing::Slurp;

const std::string kSrc = FORMICA_SOURCE_DIR;
const std::string kWorld = kSrc + "/worlds/paper-physics.yaml";
const std::string kParams = kSrc + "/worlds/params/paper-evolved.yaml";


fs::path Scratch() { return formica::testing::Scratch("render_cli"); }

std::string Render(const std::string& args) { return "render --world " + kWorld + " --params " + kParams + " " + args; }

TEST(RenderCli, ThreeSecondsAtTenFpsDecodeAsThirtyH264Frames) {
  REQUIRE_OFFSCREEN();
  const fs::path dir = Scratch();
  const fs::path out = dir / "overview.mp4";
  const Outcome o = RunFormica(Render("--duration 3 --fps 10 --size 320x240 --samples 1 --pip 0 --out " + out.string()), dir);
  ASSERT_EQ(o.code, 0) << o.err;
  const formica::testing::Decoded d = formica::testing::DecodeAll(out.string());
  EXPECT_EQ(d.codec, AV_CODEC_ID_H264);
  EXPECT_EQ(d.pix_fmt, AV_PIX_FMT_YUV420P);
  EXPECT_EQ(d.width, 320);
  EXPECT_EQ(d.height, 240);
  EXPECT_EQ(d.frames, 30);
  // The manifest beside it says what was rendered.
  const nlohmann::json m = nlohmann::json::parse(Slurp(out.string() + ".json"));
  EXPECT_EQ(m["frames"], 30);
  EXPECT_EQ(m["size"], "320x240");
  // A robot's own camera at its own size.
  const fs::path cam = dir / "robot2.mp4";
  const Outcome c = RunFormica(Render("--duration 1 --fps 10 --camera robot:2 --out " + cam.string()), dir);
  ASSERT_EQ(c.code, 0) << c.err;
  const formica::testing::Decoded dc = formica::testing::DecodeAll(cam.string());
  EXPECT_EQ(dc.width, 160);
  EXPECT_EQ(dc.height, 120);
  EXPECT_EQ(dc.frames, 10);
}

TEST(RenderCli, TheVideoIsTheRunEvaluateMakesWithThatSeed) {
  REQUIRE_OFFSCREEN();
  const fs::path dir = Scratch();
  const std::string set = " --set evaluation.duration_s=40";
  const Outcome e = RunFormica("evaluate --world " + kWorld + " --params " + kParams + " --replicates 1 --seed 7 --format json" + set, dir);
  ASSERT_EQ(e.code, 0) << e.err;
  const double evaluated = nlohmann::json::parse(e.out)["mean"].get<double>();
  const fs::path out = dir / "run.mp4";
  const Outcome r = RunFormica(Render("--seed 7 --duration 40 --fps 2 --size 64x48 --samples 1" + set + " --out " + out.string()), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json m = nlohmann::json::parse(Slurp(out.string() + ".json"));
  EXPECT_EQ(m["simulated_s"].get<double>(), 40.0);
  EXPECT_EQ(m["collected"].get<double>(), evaluated);
  EXPECT_GT(evaluated, 0);  // a run in which something happened
  // A still at the same time of the same run agrees too.
  const fs::path png = dir / "end.png";
  const Outcome s = RunFormica(Render("--seed 7 --duration 40" + set + " --out " + png.string()), dir);
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_EQ(nlohmann::json::parse(Slurp(png.string() + ".json"))["collected"].get<double>(), evaluated);
  const formica::render::Image still = formica::render::ReadPng(png.string());
  EXPECT_EQ(still.width, 1280);
  EXPECT_EQ(still.height, 720);
}

// Tests that --start T renders the same run from T on (the run before it simulated, not
// drawn): the frames asked for, the same end and collection as the whole run; and that a
// start at or past the run's end, or a start for a still, is refused with exit code 2.
TEST(RenderCli, AVideoStartedMidRunIsTheSameRunFromThere) {
  REQUIRE_OFFSCREEN();
  const fs::path dir = Scratch();
  const std::string set = " --set evaluation.duration_s=40";
  const fs::path whole = dir / "whole.mp4", late = dir / "late.mp4";
  const Outcome a = RunFormica(Render("--seed 7 --duration 40 --fps 2 --size 64x48" + set + " --out " + whole.string()), dir);
  ASSERT_EQ(a.code, 0) << a.err;
  const Outcome b = RunFormica(Render("--seed 7 --start 25 --duration 10 --fps 2 --size 64x48" + set + " --out " + late.string()), dir);
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(formica::testing::DecodeAll(late.string()).frames, 20);
  const nlohmann::json mw = nlohmann::json::parse(Slurp(whole.string() + ".json"));
  const nlohmann::json ml = nlohmann::json::parse(Slurp(late.string() + ".json"));
  EXPECT_EQ(ml["start_s"].get<double>(), 25.0);
  EXPECT_EQ(ml["frames"], 20);
  EXPECT_EQ(ml["simulated_s"].get<double>(), 35.0);
  // The video's duration may run past the run's end: it is cut there.
  const fs::path tail = dir / "tail.mp4";
  const Outcome c = RunFormica(Render("--seed 7 --start 30 --duration 30 --fps 2 --size 64x48" + set + " --out " + tail.string()), dir);
  ASSERT_EQ(c.code, 0) << c.err;
  const nlohmann::json mt = nlohmann::json::parse(Slurp(tail.string() + ".json"));
  EXPECT_EQ(mt["frames"], 20);
  EXPECT_EQ(mt["simulated_s"].get<double>(), mw["simulated_s"].get<double>());
  EXPECT_EQ(mt["collected"].get<double>(), mw["collected"].get<double>());  // the same run
  const fs::path past = dir / "past.mp4", still = dir / "still.png";
  const Outcome d = RunFormica(Render("--start 40 --duration 5" + set + " --out " + past.string()), dir);
  EXPECT_EQ(d.code, 2) << d.err;
  EXPECT_NE(d.err.find("--start"), std::string::npos) << d.err;
  EXPECT_NE(d.err.find("ends at 40 s"), std::string::npos) << d.err;
  EXPECT_FALSE(fs::exists(past));
  const Outcome e = RunFormica(Render("--start 5 --duration 10" + set + " --out " + still.string()), dir);
  EXPECT_EQ(e.code, 2) << e.err;
  EXPECT_NE(e.err.find("--start"), std::string::npos) << e.err;
  EXPECT_FALSE(fs::exists(still));
}

// Pixels of exactly this colour.
long CountColour(const formica::render::Image& im, int r, int g, int b) {
  long n = 0;
  for (std::size_t k = 0; k + 2 < im.pixels.size(); k += static_cast<std::size_t>(im.channels)) {
    n += im.pixels[k] == r && im.pixels[k + 1] == g && im.pixels[k + 2] == b;
  }
  return n;
}

TEST(RenderCli, TheOverviewDrawsTrailsTheClockAndTheCount) {
  REQUIRE_OFFSCREEN();
  const fs::path dir = Scratch();
  const std::string at = "--seed 3 --duration 90 --size 640x360 ";
  const fs::path plain = dir / "plain.png", shown = dir / "shown.png", oblique = dir / "oblique.png";
  ASSERT_EQ(RunFormica(Render(at + "--trails 0 --no-hud --out " + plain.string()), dir).code, 0);
  const Outcome o = RunFormica(Render(at + "--out " + shown.string()), dir);
  ASSERT_EQ(o.code, 0) << o.err;
  const formica::render::Image a = formica::render::ReadPng(plain.string()), b = formica::render::ReadPng(shown.string());
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  // The trails by default: robot 0's colour (the viewer's palette) drawn only with them.
  EXPECT_EQ(CountColour(a, 230, 25, 75), 0);
  EXPECT_GT(CountColour(b, 230, 25, 75), 100);
  // The clock and count: white text on a dark box in the top-left corner only.
  long changed_corner = 0, white_corner = 0;
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 300; ++x) {
      const int k = (y * a.width + x) * 3;
      changed_corner += a.pixels[k] != b.pixels[k];
      white_corner += b.pixels[k] == 255 && b.pixels[k + 1] == 255 && b.pixels[k + 2] == 255;
    }
  }
  EXPECT_GT(changed_corner, 500);
  EXPECT_GT(white_corner, 100);
  // The other views draw no trails unless asked; the oblique one does when asked.
  const fs::path oblique_plain = dir / "oblique-plain.png";
  ASSERT_EQ(RunFormica(Render(at + "--camera oblique --out " + oblique_plain.string()), dir).code, 0);
  ASSERT_EQ(RunFormica(Render(at + "--camera oblique --trails 30 --out " + oblique.string()), dir).code, 0);
  EXPECT_EQ(CountColour(formica::render::ReadPng(oblique_plain.string()), 230, 25, 75), 0);
  EXPECT_GT(CountColour(formica::render::ReadPng(oblique.string()), 230, 25, 75), 20);
  // A robot's own camera has no overlay to draw trails on.
  const fs::path own = dir / "own.png";
  const Outcome c = RunFormica(Render(at + "--camera robot:1 --trails 10 --out " + own.string()), dir);
  EXPECT_EQ(c.code, 2) << c.err;
  EXPECT_NE(c.err.find("--trails"), std::string::npos) << c.err;
  EXPECT_FALSE(fs::exists(own));
}

// A copy of the iAnt whose chassis visual is `mesh` (relative to the copy).
fs::path IantWithMesh(const fs::path& dir, const std::string& mesh) {
  std::string urdf = Slurp(kSrc + "/models/iant/iant.urdf");
  const std::string from = "meshes/chassis.obj";
  urdf.replace(urdf.find(from), from.size(), mesh);
  const fs::path p = dir / "iant.urdf";
  std::ofstream(p) << urdf;
  return p;
}

// A physics world using `model`, plus extra lines.
fs::path WorldWith(const fs::path& dir, const fs::path& model, const std::string& extra = "") {
  std::string world = Slurp(kWorld);
  const std::string key = "model: ";
  const auto at = world.find(key);
  const auto end = world.find('\n', at);
  world.replace(at, end - at, key + model.string());
  const fs::path p = dir / "world.yaml";
  std::ofstream(p) << world << extra;
  return p;
}

void ExpectRefused(const Outcome& o, const std::string& names, const fs::path& out) {
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find(names), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(out)) << "half a file left at " << out;
  for (const auto& entry : fs::directory_iterator(out.parent_path())) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

TEST(RenderCli, AMissingMeshIsRefusedNamingIt) {
  const fs::path dir = Scratch();
  const fs::path world = WorldWith(dir, IantWithMesh(dir, "meshes/nowhere.obj"));
  const fs::path out = dir / "x.mp4";
  const Outcome o = RunFormica("render --world " + world.string() + " --params " + kParams + " --out " + out.string(), dir);
  ExpectRefused(o, "nowhere.obj", out);
  EXPECT_NE(o.err.find("iant.urdf:"), std::string::npos) << o.err;  // file:line of the <mesh>
}

TEST(RenderCli, AnUnreadableMeshIsRefusedNamingIt) {
  const fs::path dir = Scratch();
  std::ofstream(dir / "garbage.obj") << "this is not a mesh\n\x01\x02\x03 f 9 9 9\n";
  const fs::path world = WorldWith(dir, IantWithMesh(dir, "garbage.obj"));
  const fs::path out = dir / "x.mp4";
  const Outcome o = RunFormica("render --world " + world.string() + " --params " + kParams + " --out " + out.string(), dir);
  ExpectRefused(o, "garbage.obj", out);
}

TEST(RenderCli, AnUnreadableTextureIsRefusedNamingIt) {
  const fs::path dir = Scratch();
  std::ofstream(dir / "floor.png") << "\x89PNG\r\n\x1a\n truncated";
  const fs::path world = WorldWith(dir, kSrc + "/models/iant/iant.urdf", "render:\n  floor: textured\n  floor_texture: floor.png\n");
  const fs::path out = dir / "x.png";
  const Outcome o = RunFormica("render --world " + world.string() + " --params " + kParams + " --out " + out.string(), dir);
  ExpectRefused(o, "floor.png", out);
  EXPECT_NE(o.err.find("render.floor_texture"), std::string::npos) << o.err;
  // A missing one is refused at load, with the world file's line.
  const fs::path world2 = WorldWith(dir, kSrc + "/models/iant/iant.urdf", "render:\n  floor_texture: missing.png\n");
  const Outcome m = RunFormica("validate " + world2.string(), dir);
  EXPECT_EQ(m.code, 2);
  EXPECT_NE(m.err.find("missing.png"), std::string::npos) << m.err;
}

TEST(RenderCli, AnOddFrameSizeIsRefusedForVideo) {
  const fs::path dir = Scratch();
  const fs::path out = dir / "x.mp4";
  const Outcome o = RunFormica(Render("--size 321x240 --out " + out.string()), dir);
  ExpectRefused(o, "321x240", out);
  const Outcome g = RunFormica(Render("--size 320by240 --out " + out.string()), dir);
  ExpectRefused(g, "--size", out);
}

TEST(RenderCli, AnUnwritableOutputIsRefusedBeforeAnyWork) {
  const fs::path dir = Scratch();
  const fs::path out = dir / "no" / "such" / "dir" / "x.mp4";
  const Outcome o = RunFormica(Render("--out " + out.string()), dir);
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("does not exist"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(out));
  const Outcome e = RunFormica(Render("--out " + (dir / "x.gif").string()), dir);
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.err.find(".mp4 or .png"), std::string::npos) << e.err;
  const Outcome c = RunFormica(Render("--camera robot:99 --out " + (dir / "x.mp4").string()), dir);
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.err.find("robot 99"), std::string::npos) << c.err;
}

TEST(RenderCli, EvolutionWithCamerasIsTheSameOnOneThreadAndTwo) {
  REQUIRE_OFFSCREEN();
  const fs::path dir = Scratch();
  std::string csv[2];
  for (int t = 1; t <= 2; ++t) {
    const fs::path out = dir / (t == 1 ? "t1" : "t2");
    const Outcome o = RunFormica("evolve --world " + kSrc + "/worlds/paper-physics-camera.yaml --population 4"
                                 " --generations 2 --evaluations 2 --set evaluation.duration_s=30 --threads " +
                                     std::to_string(t) + " --out " + out.string(),
                                 dir);
    ASSERT_EQ(o.code, 0) << o.err;
    csv[t - 1] = Slurp(out / "generations.csv");
  }
  EXPECT_FALSE(csv[0].empty());
  EXPECT_EQ(csv[0], csv[1]);
}

TEST(RenderCli, AGridWorldIsRefused) {
  const fs::path dir = Scratch();
  const Outcome o = RunFormica("render --world " + kSrc + "/worlds/paper-grid.yaml --params " + kSrc +
                                   "/worlds/params/example.yaml --out " + (dir / "x.png").string(),
                               dir);
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("physics world"), std::string::npos) << o.err;
}

}  // namespace
