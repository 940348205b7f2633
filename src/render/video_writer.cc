#include "render/video_writer.h"

#include "core/io.h"

#include <dlfcn.h>
#include <unistd.h>

#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <type_traits>
#include <vector>

#include "core/error.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/frame.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace formica::render {

namespace {

// FFmpeg's libraries, opened at the first video rather than linked: libavformat
// brings 126 more libraries (codecs, TLS, SVG, ...), whose loading and relocation
// every formica process paid at start-up, writing a video or not. Their sonames are
// read by CMake at configure time. Only this file calls FFmpeg.
#define FORMICA_AV_FUNCTIONS(X)                                                                        \
  X(av_frame_alloc) X(av_frame_free) X(av_frame_get_buffer) X(av_frame_make_writable)                  \
  X(av_interleaved_write_frame) X(av_log_set_level) X(av_opt_set) X(av_packet_alloc) X(av_packet_free) \
  X(av_packet_rescale_ts) X(av_strerror) X(av_write_trailer) X(avcodec_alloc_context3)                 \
  X(avcodec_find_encoder) X(avcodec_find_encoder_by_name) X(avcodec_free_context) X(avcodec_open2)     \
  X(avcodec_parameters_from_context) X(avcodec_receive_packet) X(avcodec_send_frame)                   \
  X(avformat_alloc_output_context2) X(avformat_free_context) X(avformat_new_stream)                    \
  X(avformat_write_header) X(avio_closep) X(avio_open) X(sws_freeContext) X(sws_getContext) X(sws_scale)

struct AvApi {
#define FORMICA_AV_MEMBER(name) decltype(&::name) name = nullptr;
  FORMICA_AV_FUNCTIONS(FORMICA_AV_MEMBER)
#undef FORMICA_AV_MEMBER
};

// Throws std::runtime_error saying why if a library or a function is missing (and
// tries again at the next call).
const AvApi& Av() {
  static const AvApi api = [] {
    const char* const sonames[] = {FORMICA_AVUTIL_SONAME, FORMICA_SWSCALE_SONAME, FORMICA_AVCODEC_SONAME,
                                   FORMICA_AVFORMAT_SONAME};
    std::vector<void*> libs;
    for (const char* soname : sonames) {
      void* lib = dlopen(soname, RTLD_NOW | RTLD_LOCAL);  // never closed
      if (lib == nullptr) {
        const char* why = dlerror();
        throw std::runtime_error(std::string("video: cannot open FFmpeg's ") + soname + ": " +
                                 (why ? why : "unknown reason"));
      }
      libs.push_back(lib);
    }
    AvApi a;
    auto load = [&](auto& fn, const char* name) {
      for (void* lib : libs) {
        if (void* f = dlsym(lib, name)) {
          fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(f);
          return;
        }
      }
      throw std::runtime_error(std::string("video: FFmpeg's libraries lack ") + name);
    };
#define FORMICA_AV_LOAD(name) load(a.name, #name);
    FORMICA_AV_FUNCTIONS(FORMICA_AV_LOAD)
#undef FORMICA_AV_LOAD
    return a;
  }();
  return api;
}


// FFmpeg's error code as text (av_err2str is a C99 compound literal, not C++).
std::string AvError(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  Av().av_strerror(code, buf, sizeof buf);
  return buf;
}

// FFmpeg prints every informational line to stderr by default; keep only errors.
void QuietFfmpegLog() {
  static std::once_flag once;
  std::call_once(once, [] { Av().av_log_set_level(AV_LOG_ERROR); });
}

}  // namespace

struct VideoWriter::Impl {
  std::string path;      // the asked path
  std::string tmp_path;  // where the file is written until Finish() renames it
  int width = 0, height = 0;
  long frames = 0;
  bool finished = false;  // renamed into place
  bool broken = false;    // an encoder or I/O error happened; the file is unusable
  int temp_slot = -1;     // the temporary file's slot in the signal cleanup (core/io.h)

  AVFormatContext* format = nullptr;
  AVCodecContext* encoder = nullptr;
  AVStream* stream = nullptr;  // owned by `format`
  AVFrame* frame = nullptr;    // the reusable yuv420p frame
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;

  ~Impl() {
    // Free every FFmpeg object (there are some only if the libraries were opened),
    // then drop the unfinished file.
    if (sws != nullptr || packet != nullptr || frame != nullptr || encoder != nullptr || format != nullptr) {
      const AvApi& av = Av();
      av.sws_freeContext(sws);
      av.av_packet_free(&packet);
      av.av_frame_free(&frame);
      av.avcodec_free_context(&encoder);
      if (format != nullptr) {
        if ((format->oformat->flags & AVFMT_NOFILE) == 0) av.avio_closep(&format->pb);
        av.avformat_free_context(format);
      }
    }
    if (!finished && !tmp_path.empty()) {
      std::error_code ec;
      std::filesystem::remove(tmp_path, ec);
    }
    UnregisterTempFile(temp_slot);
  }

  [[noreturn]] void Fail(const std::string& what, int code) {
    broken = true;
    throw std::runtime_error(path + ": video: " + what + ": " + AvError(code));
  }

  // Sends `f` (nullptr = flush) to the encoder and writes every packet it gives back.
  void Encode(const AVFrame* f) {
    int rc = Av().avcodec_send_frame(encoder, f);
    if (rc < 0) Fail("sending a frame to the encoder", rc);
    for (;;) {
      rc = Av().avcodec_receive_packet(encoder, packet);
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
      if (rc < 0) Fail("encoding", rc);
      // Every frame lasts one tick of 1/fps. libx264 in FFmpeg 5 leaves the duration 0,
      // and the MP4 muxer then ends the edit list before the last frame, which players
      // and decoders drop.
      if (packet->duration == 0) packet->duration = 1;
      Av().av_packet_rescale_ts(packet, encoder->time_base, stream->time_base);
      packet->stream_index = stream->index;
      rc = Av().av_interleaved_write_frame(format, packet);  // takes the packet's reference
      if (rc < 0) Fail("writing a packet", rc);
    }
  }
};

VideoWriter::VideoWriter(const std::string& path, int width, int height,
                         const VideoOptions& options)
    : impl_(std::make_unique<Impl>()) {
  QuietFfmpegLog();
  Impl& m = *impl_;
  m.path = path;
  m.width = width;
  m.height = height;
  const std::string size = std::to_string(width) + "x" + std::to_string(height);

  // Check what can be checked without FFmpeg.
  if (width <= 0 || height <= 0) {
    throw ConfigError(path, "", "frame size " + size + ": width and height must be positive");
  }
  if (width % 2 != 0 || height % 2 != 0) {
    throw ConfigError(path, "", "frame size " + size +
                                    ": H.264 in yuv420p needs even width and height");
  }
  if (options.fps < 1) {
    throw ConfigError(path, "", "fps must be >= 1 (got " + std::to_string(options.fps) + ")");
  }
  if (options.threads < 0) {
    throw ConfigError(path, "",
                      "threads must be >= 0 (got " + std::to_string(options.threads) + ")");
  }

  // The MP4 muxer, writing to a temporary name in the same directory.
  m.tmp_path = path + ".tmp-" + std::to_string(::getpid()) + ".mp4";
  m.temp_slot = RegisterTempFile(m.tmp_path);  // a SIGINT or SIGTERM removes it
  int rc = Av().avformat_alloc_output_context2(&m.format, nullptr, "mp4", m.tmp_path.c_str());
  if (rc < 0 || m.format == nullptr) {
    throw ConfigError(path, "", "cannot create an MP4 muxer: " + AvError(rc));
  }
  rc = Av().avio_open(&m.format->pb, m.tmp_path.c_str(), AVIO_FLAG_WRITE);
  if (rc < 0) {
    std::error_code ec;
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) {
      throw ConfigError(path, "", "cannot write video: directory '" + dir.string() +
                                      "' does not exist");
    }
    throw ConfigError(path, "", "cannot write video: cannot create '" + m.tmp_path + "': " +
                                    AvError(rc));
  }

  // The H.264 encoder: x264 by name, else whatever H.264 encoder this FFmpeg has.
  const AVCodec* codec = Av().avcodec_find_encoder_by_name("libx264");
  if (codec == nullptr) codec = Av().avcodec_find_encoder(AV_CODEC_ID_H264);
  if (codec == nullptr) {
    throw ConfigError(path, "", "this FFmpeg has no H.264 encoder (libx264 missing)");
  }
  m.stream = Av().avformat_new_stream(m.format, nullptr);
  m.encoder = Av().avcodec_alloc_context3(codec);
  if (m.stream == nullptr || m.encoder == nullptr) {
    throw ConfigError(path, "", "cannot set up the encoder: out of memory");
  }
  m.encoder->codec_id = AV_CODEC_ID_H264;
  m.encoder->width = width;
  m.encoder->height = height;
  m.encoder->pix_fmt = AV_PIX_FMT_YUV420P;
  m.encoder->time_base = AVRational{1, options.fps};
  m.encoder->framerate = AVRational{options.fps, 1};
  m.encoder->thread_count = options.threads;
  // swscale's RGB → YUV is BT.601, limited range: say so in the stream.
  m.encoder->colorspace = AVCOL_SPC_SMPTE170M;
  m.encoder->color_range = AVCOL_RANGE_MPEG;
  if ((m.format->oformat->flags & AVFMT_GLOBALHEADER) != 0) {
    m.encoder->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  }
  if (std::string(codec->name) == "libx264") {
    rc = Av().av_opt_set(m.encoder->priv_data, "preset", options.preset.c_str(), 0);
    if (rc < 0) throw ConfigError(path, "", "x264 preset '" + options.preset + "': " + AvError(rc));
    rc = Av().av_opt_set(m.encoder->priv_data, "crf", std::to_string(options.crf).c_str(), 0);
    if (rc < 0) {
      throw ConfigError(path, "", "x264 crf " + std::to_string(options.crf) + ": " + AvError(rc));
    }
  }
  rc = Av().avcodec_open2(m.encoder, codec, nullptr);
  if (rc < 0) {
    throw ConfigError(path, "",
                      std::string("cannot open the ") + codec->name + " encoder (preset '" +
                          options.preset + "', crf " + std::to_string(options.crf) + ", " + size +
                          "): " + AvError(rc));
  }
  m.stream->time_base = m.encoder->time_base;
  rc = Av().avcodec_parameters_from_context(m.stream->codecpar, m.encoder);
  if (rc < 0) throw ConfigError(path, "", "cannot set the stream parameters: " + AvError(rc));
  rc = Av().avformat_write_header(m.format, nullptr);
  if (rc < 0) throw ConfigError(path, "", "cannot write the MP4 header: " + AvError(rc));

  // The reusable frame and packet, and the RGB → yuv420p converter.
  m.frame = Av().av_frame_alloc();
  m.packet = Av().av_packet_alloc();
  if (m.frame == nullptr || m.packet == nullptr) {
    throw ConfigError(path, "", "cannot set up the encoder: out of memory");
  }
  m.frame->format = AV_PIX_FMT_YUV420P;
  m.frame->width = width;
  m.frame->height = height;
  rc = Av().av_frame_get_buffer(m.frame, 0);
  if (rc < 0) throw ConfigError(path, "", "cannot allocate a frame: " + AvError(rc));
  m.sws = Av().sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P,
                         SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (m.sws == nullptr) throw ConfigError(path, "", "cannot create the RGB to yuv420p converter");
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::Add(const Image& frame) {
  Impl& m = *impl_;
  // Check the frame, then the writer's state.
  if (frame.width != m.width || frame.height != m.height || frame.channels != 3 ||
      frame.pixels.size() != static_cast<std::size_t>(frame.width) * frame.height * 3) {
    throw std::invalid_argument(
        m.path + ": video frame must be " + std::to_string(m.width) + "x" +
        std::to_string(m.height) + " RGB (3 channels); got " + std::to_string(frame.width) + "x" +
        std::to_string(frame.height) + " with " + std::to_string(frame.channels) +
        " channels and " + std::to_string(frame.pixels.size()) + " bytes");
  }
  if (m.finished) throw std::logic_error(m.path + ": video: Add() after Finish()");
  if (m.broken) throw std::logic_error(m.path + ": video: Add() after an earlier error");

  // Convert RGB (row 0 at the top) into the yuv420p frame; the encoder may still hold
  // the previous one.
  int rc = Av().av_frame_make_writable(m.frame);
  if (rc < 0) m.Fail("making the frame writable", rc);
  const std::uint8_t* src[1] = {frame.pixels.data()};
  const int src_stride[1] = {frame.width * 3};
  Av().sws_scale(m.sws, src, src_stride, 0, frame.height, m.frame->data, m.frame->linesize);

  // Encode it with pts 0, 1, 2, … in units of 1/fps.
  m.frame->pts = m.frames;
  m.Encode(m.frame);
  ++m.frames;
}

void VideoWriter::Finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  if (m.broken) throw std::logic_error(m.path + ": video: Finish() after an earlier error");

  // Drain the encoder, write the trailer (the moov atom), close the file.
  m.Encode(nullptr);
  int rc = Av().av_write_trailer(m.format);
  if (rc < 0) m.Fail("writing the MP4 trailer", rc);
  rc = Av().avio_closep(&m.format->pb);
  if (rc < 0) m.Fail("closing the file", rc);

  // Move it into place.
  std::error_code ec;
  std::filesystem::rename(m.tmp_path, m.path, ec);
  if (ec) {
    m.broken = true;
    throw std::runtime_error(m.path + ": video: renaming '" + m.tmp_path + "' into place: " +
                             ec.message());
  }
  m.finished = true;
  UnregisterTempFile(m.temp_slot);
  m.temp_slot = -1;
}

long VideoWriter::frames() const { return impl_->frames; }
int VideoWriter::width() const { return impl_->width; }
int VideoWriter::height() const { return impl_->height; }

}  // namespace formica::render
