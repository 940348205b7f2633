// Tests of the MP4 writer (src/render/video_writer.h), read back with FFmpeg.

#include "render/video_writer.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/render/decode_video.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/frame.h>
}

namespace formica::render {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 64, kHeight = 48, kSquare = 16;

// A fresh, empty folder in the build tree for one test.
fs::path OutDir(const std::string& name) {
  const fs::path dir = fs::path(FORMICA_BINARY_DIR) / "render_test_out" / "video" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The names of the files in `dir`.
std::vector<std::string> Listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  return names;
}

// Frame `i`: a dark background with a white square that starts in the top-left corner
// and moves right by one pixel a frame.
Image SquareFrame(int i) {
  Image image(kWidth, kHeight, 3);
  for (std::uint8_t& p : image.pixels) p = 20;
  for (int y = 0; y < kSquare; ++y) {
    for (int x = i; x < i + kSquare && x < kWidth; ++x) {
      for (int c = 0; c < 3; ++c) image.row(y)[x * 3 + c] = 255;
    }
  }
  return image;
}

// Writes `count` square frames at `fps` to `path`.
void WriteSquareVideo(const std::string& path, int count, int fps) {
  VideoOptions options;
  options.fps = fps;
  VideoWriter writer(path, kWidth, kHeight, options);
  for (int i = 0; i < count; ++i) writer.Add(SquareFrame(i));
  EXPECT_EQ(writer.frames(), count);
  writer.Finish();
}

using formica::testing::Decoded;
using formica::testing::DecodeAll;

// The mean of the luma plane over [x0, x1) x [y0, y1).
double MeanY(const Decoded& d, int x0, int y0, int x1, int y1) {
  double sum = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) sum += d.first_y[static_cast<std::size_t>(y) * d.width + x];
  }
  return sum / ((x1 - x0) * (y1 - y0));
}

// Tests that 3 s at 10 fps make an H.264 yuv420p MP4 of the asked size that decodes
// to exactly 30 frames, right way up (the square of frame 0 is top-left).
TEST(VideoWriterTest, WritesH264Mp4ThatDecodesToEveryFrame) {
  const fs::path dir = OutDir("square");
  const std::string path = (dir / "square.mp4").string();
  WriteSquareVideo(path, 30, 10);
  ASSERT_TRUE(fs::exists(path));
  EXPECT_EQ(Listing(dir), std::vector<std::string>{"square.mp4"});  // no temporary left

  const Decoded d = DecodeAll(path);
  EXPECT_EQ(d.codec, AV_CODEC_ID_H264);
  EXPECT_EQ(d.pix_fmt, AV_PIX_FMT_YUV420P);
  EXPECT_EQ(d.width, kWidth);
  EXPECT_EQ(d.height, kHeight);
  EXPECT_EQ(d.frames, 30);
  ASSERT_EQ(d.first_y.size(), static_cast<std::size_t>(kWidth) * kHeight);

  // White (Y ≈ 235) inside the square, dark (Y ≈ 33) in the opposite corner; two pixels
  // in from the square's edge, away from chroma and compression blur.
  const double square = MeanY(d, 2, 2, kSquare - 2, kSquare - 2);
  const double corner = MeanY(d, kWidth - kSquare + 2, kHeight - kSquare + 2, kWidth - 2, kHeight - 2);
  EXPECT_GT(square, 200.0);
  EXPECT_LT(corner, 60.0);
}

// Tests that the same frames and options give the same bytes (x264 with one thread).
TEST(VideoWriterTest, SameFramesGiveTheSameFile) {
  const fs::path dir = OutDir("determinism");
  const std::string a = (dir / "a.mp4").string(), b = (dir / "b.mp4").string();
  WriteSquareVideo(a, 12, 10);
  WriteSquareVideo(b, 12, 10);
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  const std::vector<char> bytes_a{std::istreambuf_iterator<char>(fa), std::istreambuf_iterator<char>()};
  const std::vector<char> bytes_b{std::istreambuf_iterator<char>(fb), std::istreambuf_iterator<char>()};
  EXPECT_FALSE(bytes_a.empty());
  EXPECT_TRUE(bytes_a == bytes_b);
}

// Tests that an odd or non-positive size and a bad fps are ConfigErrors at construction,
// naming the path, and leave no file.
TEST(VideoWriterTest, BadSizeOrFpsIsAConfigError) {
  const fs::path dir = OutDir("bad_size");
  const std::string path = (dir / "odd.mp4").string();
  try {
    VideoWriter writer(path, 65, 48);
    ADD_FAILURE() << "65x48 did not throw";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.location(), path);
    EXPECT_NE(std::string(e.what()).find("65x48"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("even width and height"), std::string::npos) << e.what();
  }
  EXPECT_THROW(VideoWriter(path, 64, 47), ConfigError);
  EXPECT_THROW(VideoWriter(path, 0, 48), ConfigError);
  EXPECT_THROW(VideoWriter(path, 64, -2), ConfigError);
  VideoOptions zero_fps;
  zero_fps.fps = 0;
  EXPECT_THROW(VideoWriter(path, 64, 48, zero_fps), ConfigError);
  EXPECT_TRUE(Listing(dir).empty());
}

// Tests that a path in a missing directory is a ConfigError at construction, before
// any frame, saying which directory.
TEST(VideoWriterTest, UnwritablePathIsAConfigErrorAtConstruction) {
  const fs::path dir = OutDir("unwritable");
  const fs::path path = dir / "no_such_dir" / "out.mp4";
  try {
    VideoWriter writer(path.string(), kWidth, kHeight);
    ADD_FAILURE() << "a path in a missing directory did not throw";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.location(), path.string());
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find((dir / "no_such_dir").string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(Listing(dir).empty());
}

// Tests that a bad x264 preset is a ConfigError at construction.
TEST(VideoWriterTest, BadPresetIsAConfigError) {
  const fs::path dir = OutDir("bad_preset");
  VideoOptions options;
  options.preset = "warp-speed";
  EXPECT_THROW(VideoWriter((dir / "x.mp4").string(), kWidth, kHeight, options), ConfigError);
  EXPECT_TRUE(Listing(dir).empty());
}

// Tests that a writer destroyed without Finish() leaves neither the file nor its
// temporary.
TEST(VideoWriterTest, DestroyedWithoutFinishLeavesNoFile) {
  const fs::path dir = OutDir("unfinished");
  {
    VideoWriter writer((dir / "unfinished.mp4").string(), kWidth, kHeight);
    for (int i = 0; i < 5; ++i) writer.Add(SquareFrame(i));
    EXPECT_FALSE(Listing(dir).empty());  // the temporary exists while writing
  }
  EXPECT_TRUE(Listing(dir).empty());
}

// Tests that frames() counts the frames added, the size is kept, Finish() twice is
// harmless and Add() after Finish() is refused.
TEST(VideoWriterTest, CountsFramesAndFinishTwiceIsHarmless) {
  const fs::path dir = OutDir("count");
  const std::string path = (dir / "count.mp4").string();
  VideoWriter writer(path, kWidth, kHeight);
  EXPECT_EQ(writer.width(), kWidth);
  EXPECT_EQ(writer.height(), kHeight);
  EXPECT_EQ(writer.frames(), 0);
  for (int i = 0; i < 3; ++i) writer.Add(SquareFrame(i));
  EXPECT_EQ(writer.frames(), 3);
  writer.Finish();
  writer.Finish();
  EXPECT_EQ(Listing(dir), std::vector<std::string>{"count.mp4"});
  EXPECT_THROW(writer.Add(SquareFrame(0)), std::logic_error);
  EXPECT_EQ(DecodeAll(path).frames, 3);
}

// Tests that a frame of the wrong size or channel count is std::invalid_argument and
// is not counted.
TEST(VideoWriterTest, WrongFrameIsInvalidArgument) {
  const fs::path dir = OutDir("wrong_frame");
  VideoWriter writer((dir / "x.mp4").string(), kWidth, kHeight);
  EXPECT_THROW(writer.Add(Image(kWidth + 2, kHeight, 3)), std::invalid_argument);
  EXPECT_THROW(writer.Add(Image(kWidth, kHeight, 4)), std::invalid_argument);
  EXPECT_THROW(writer.Add(Image(kWidth, kHeight, 1)), std::invalid_argument);
  Image short_pixels(kWidth, kHeight, 3);
  short_pixels.pixels.resize(100);
  EXPECT_THROW(writer.Add(short_pixels), std::invalid_argument);
  EXPECT_EQ(writer.frames(), 0);
}

}  // namespace
}  // namespace formica::render
