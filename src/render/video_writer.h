#pragma once
/// @file
/// Headless MP4 video: H.264 in yuv420p through FFmpeg's libavformat, libavcodec
/// and libswscale. Frames are RGB images (row 0 at the top). The file is written
/// under a temporary name and renamed by Finish(), so a run that fails or is
/// killed never leaves half a video at the asked path.

#include <memory>
#include <string>

#include "render/image.h"

namespace formica::render {

struct VideoOptions {
  int fps = 30;                    ///< frames per second, >= 1
  int crf = 23;                    ///< x264 constant rate factor (0 best .. 51 worst)
  std::string preset = "veryfast"; ///< x264 preset
  int threads = 1;                 ///< encoder threads (0 = FFmpeg's choice)
};

class VideoWriter {
 public:
  /// Opens `path` (.mp4) for `width` x `height` frames. Throws ConfigError(path, "", reason)
  /// for an odd or non-positive size, a bad fps, a missing H.264 encoder, or a path that
  /// cannot be written (checked now, before any frame is rendered).
  VideoWriter(const std::string& path, int width, int height, const VideoOptions& options = {});
  /// Without Finish() (an exception, a kill), the temporary file is removed.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Encodes one RGB (3-channel) frame of exactly the writer's size; throws
  /// std::invalid_argument for a wrong size or channel count.
  void Add(const Image& frame);
  /// Flushes the encoder, writes the trailer and renames the file into place.
  void Finish();

  long frames() const;
  int width() const;
  int height() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace formica::render
