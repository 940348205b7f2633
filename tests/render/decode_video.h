#pragma once
// Reads a video back with FFmpeg (libavformat + libavcodec) for the tests.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/frame.h>
}

namespace formica::testing {

// Deleters for the FFmpeg objects the reader below holds.
struct InputCloser {
  void operator()(AVFormatContext* f) const { avformat_close_input(&f); }
};
struct CodecFreer {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct PacketFreer {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct FrameFreer {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};

// What FFmpeg finds in a video file.
struct Decoded {
  AVCodecID codec = AV_CODEC_ID_NONE;
  AVPixelFormat pix_fmt = AV_PIX_FMT_NONE;
  int width = 0, height = 0;
  int frames = 0;
  std::vector<std::uint8_t> first_y;  // the first frame's luma plane, width * height
};

// Opens `path` with libavformat and decodes every packet (and the decoder's delayed
// frames) with libavcodec.
inline Decoded DecodeAll(const std::string& path) {
  Decoded out;
  AVFormatContext* raw_input = nullptr;
  if (avformat_open_input(&raw_input, path.c_str(), nullptr, nullptr) < 0) {
    ADD_FAILURE() << "cannot open " << path;
    return out;
  }
  std::unique_ptr<AVFormatContext, InputCloser> input(raw_input);
  if (avformat_find_stream_info(input.get(), nullptr) < 0) {
    ADD_FAILURE() << "no stream info in " << path;
    return out;
  }
  const int stream = av_find_best_stream(input.get(), AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (stream < 0) {
    ADD_FAILURE() << "no video stream in " << path;
    return out;
  }
  const AVCodecParameters* par = input->streams[stream]->codecpar;
  out.codec = par->codec_id;

  // Open a decoder for the stream.
  const AVCodec* codec = avcodec_find_decoder(par->codec_id);
  if (codec == nullptr) {
    ADD_FAILURE() << "no decoder for " << avcodec_get_name(par->codec_id);
    return out;
  }
  std::unique_ptr<AVCodecContext, CodecFreer> decoder(avcodec_alloc_context3(codec));
  avcodec_parameters_to_context(decoder.get(), par);
  if (avcodec_open2(decoder.get(), codec, nullptr) < 0) {
    ADD_FAILURE() << "cannot open the decoder";
    return out;
  }
  out.pix_fmt = decoder->pix_fmt;
  out.width = decoder->width;
  out.height = decoder->height;

  // Decode every packet, then flush.
  std::unique_ptr<AVPacket, PacketFreer> packet(av_packet_alloc());
  std::unique_ptr<AVFrame, FrameFreer> frame(av_frame_alloc());
  auto drain = [&] {
    while (avcodec_receive_frame(decoder.get(), frame.get()) == 0) {
      if (out.frames == 0) {
        for (int y = 0; y < frame->height; ++y) {
          const std::uint8_t* row = frame->data[0] + static_cast<std::ptrdiff_t>(y) * frame->linesize[0];
          out.first_y.insert(out.first_y.end(), row, row + frame->width);
        }
      }
      ++out.frames;
      av_frame_unref(frame.get());
    }
  };
  while (av_read_frame(input.get(), packet.get()) >= 0) {
    if (packet->stream_index == stream) {
      EXPECT_GE(avcodec_send_packet(decoder.get(), packet.get()), 0);
      drain();
    }
    av_packet_unref(packet.get());
  }
  avcodec_send_packet(decoder.get(), nullptr);
  drain();
  return out;
}

}  // namespace formica::testing
