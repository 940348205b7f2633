#include "render/image.h"

#include <png.h>
#include <unistd.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "core/error.h"

namespace formica::render {

namespace {

// The largest image ReadPng accepts, in bytes: a corrupt header must not make it
// try to allocate terabytes.
constexpr std::size_t kMaxImageBytes = std::size_t{1} << 30;

// Where libpng's error callback leaves its message. Plain C data: it lives across
// setjmp/longjmp.
struct PngContext {
  char message[256] = {};
};

void CopyMessage(PngContext* ctx, const char* text) {
  std::snprintf(ctx->message, sizeof ctx->message, "%s", text != nullptr ? text : "unknown error");
}

// libpng's error callback: keeps the message and jumps back to the setjmp of the
// C-style function that made the failing call. It must not return.
void OnPngError(png_structp png, png_const_charp text) {
  CopyMessage(static_cast<PngContext*>(png_get_error_ptr(png)), text);
  png_longjmp(png, 1);
}

// Warnings (a bad CRC in an ancillary chunk, an unknown chunk) are not errors and
// are not printed.
void OnPngWarning(png_structp, png_const_charp) {}

// ---------------------------------------------------------------------------
// The libpng calls, C-style: no object with a destructor lives in these frames,
// so a longjmp out of libpng leaks nothing and skips no destructor. Each returns
// false with ctx->message set on failure.

// Writes `height` rows of `width` * `channels` bytes, row 0 first (at the top).
bool WritePngRows(std::FILE* fp, const std::uint8_t* pixels, int width, int height,
                  int channels, PngContext* ctx) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, ctx, OnPngError, OnPngWarning);
  if (png == nullptr) {
    CopyMessage(ctx, "out of memory (png_create_write_struct)");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    CopyMessage(ctx, "out of memory (png_create_info_struct)");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  const int color_type = channels == 1   ? PNG_COLOR_TYPE_GRAY
                         : channels == 3 ? PNG_COLOR_TYPE_RGB
                                         : PNG_COLOR_TYPE_RGB_ALPHA;
  png_init_io(png, fp);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::size_t stride = static_cast<std::size_t>(width) * static_cast<std::size_t>(channels);
  for (int y = 0; y < height; ++y) {
    png_write_row(png, pixels + static_cast<std::size_t>(y) * stride);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

// The reader's libpng state between its two steps (header, then pixels).
struct PngReadState {
  png_structp png = nullptr;
  png_infop info = nullptr;
  PngContext ctx;
};

// Reads the header of `fp` (whose 8-byte signature has been read and checked), sets
// up the transforms to 8-bit grey, RGB or RGBA and returns the output size.
bool ReadPngHeader(std::FILE* fp, PngReadState* s, int* width, int* height, int* channels,
                   std::size_t* rowbytes) {
  s->png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &s->ctx, OnPngError, OnPngWarning);
  if (s->png == nullptr) {
    CopyMessage(&s->ctx, "out of memory (png_create_read_struct)");
    return false;
  }
  s->info = png_create_info_struct(s->png);
  if (s->info == nullptr) {
    CopyMessage(&s->ctx, "out of memory (png_create_info_struct)");
    return false;
  }
  if (setjmp(png_jmpbuf(s->png))) return false;

  png_init_io(s->png, fp);
  png_set_sig_bytes(s->png, 8);
  png_read_info(s->png, s->info);

  // Palette → RGB, grey below 8 bits → 8 bits, tRNS → an alpha channel,
  // 16 bits → 8 bits, grey with alpha → RGBA.
  const png_byte color_type = png_get_color_type(s->png, s->info);
  const bool has_alpha = (color_type & PNG_COLOR_MASK_ALPHA) != 0 ||
                         png_get_valid(s->png, s->info, PNG_INFO_tRNS) != 0;
  png_set_expand(s->png);
  png_set_scale_16(s->png);
  if ((color_type & PNG_COLOR_MASK_COLOR) == 0 && has_alpha) png_set_gray_to_rgb(s->png);
  png_set_interlace_handling(s->png);
  png_read_update_info(s->png, s->info);

  *width = static_cast<int>(png_get_image_width(s->png, s->info));
  *height = static_cast<int>(png_get_image_height(s->png, s->info));
  *channels = png_get_channels(s->png, s->info);
  *rowbytes = png_get_rowbytes(s->png, s->info);
  if (png_get_bit_depth(s->png, s->info) != 8) {
    CopyMessage(&s->ctx, "unsupported bit depth after conversion");
    return false;
  }
  return true;
}

// Reads all rows (every pass of an interlaced image) into `rows` and the chunks after
// the image data, so a file cut anywhere before its end is reported.
bool ReadPngPixels(PngReadState* s, png_bytepp rows) {
  if (setjmp(png_jmpbuf(s->png))) return false;
  png_read_image(s->png, rows);
  png_read_end(s->png, nullptr);
  return true;
}

// ---------------------------------------------------------------------------

// Closes a stdio file on every way out.
struct FileCloser {
  void operator()(std::FILE* fp) const {
    if (fp != nullptr) std::fclose(fp);
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// Frees the reader's libpng state on every way out.
struct PngReadStateGuard {
  PngReadState* s;
  ~PngReadStateGuard() {
    if (s->png == nullptr) return;
    png_destroy_read_struct(&s->png, s->info != nullptr ? &s->info : nullptr, nullptr);
  }
};

std::string ErrnoText(int err) { return std::error_code(err, std::generic_category()).message(); }

}  // namespace

void WritePng(const std::string& path, const Image& image) {
  // A malformed image is the caller's bug, not a problem with the path.
  if (image.width <= 0 || image.height <= 0 ||
      (image.channels != 1 && image.channels != 3 && image.channels != 4) ||
      image.pixels.size() !=
          static_cast<std::size_t>(image.width) * image.height * image.channels) {
    throw std::invalid_argument("WritePng(" + path + "): bad image " + std::to_string(image.width) +
                                "x" + std::to_string(image.height) + "x" +
                                std::to_string(image.channels) + " with " +
                                std::to_string(image.pixels.size()) + " bytes");
  }

  // Write under a temporary name in the same directory, so the rename is atomic.
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  std::error_code ec;
  auto fail = [&](const std::string& reason) {
    std::filesystem::remove(tmp, ec);
    throw ConfigError(path, "", reason);
  };
  std::FILE* fp = std::fopen(tmp.c_str(), "wb");
  if (fp == nullptr) {
    const int err = errno;
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) {
      throw ConfigError(path, "",
                        "cannot write PNG: directory '" + dir.string() + "' does not exist");
    }
    throw ConfigError(path, "", "cannot write PNG: cannot create '" + tmp + "': " + ErrnoText(err));
  }

  // Encode, then close: a full disk may only show at fclose.
  PngContext ctx;
  const bool encoded = WritePngRows(fp, image.pixels.data(), image.width, image.height,
                                    image.channels, &ctx);
  const bool stream_ok = std::ferror(fp) == 0;
  const int err = errno;
  const bool closed = std::fclose(fp) == 0;
  if (!encoded) fail(std::string("cannot write PNG: ") + ctx.message);
  if (!stream_ok || !closed) fail("cannot write PNG: writing '" + tmp + "': " + ErrnoText(err));

  // Move it into place.
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail("cannot write PNG: renaming '" + tmp + "' into place: " + ec.message());
}

Image ReadPng(const std::string& path) {
  // Open the file and check the PNG signature.
  FilePtr fp(std::fopen(path.c_str(), "rb"));
  if (fp == nullptr) {
    throw ConfigError(path, "", "cannot read PNG: " + ErrnoText(errno));
  }
  png_byte signature[8] = {};
  const std::size_t got = std::fread(signature, 1, sizeof signature, fp.get());
  if (got != sizeof signature && std::ferror(fp.get()) != 0) {
    throw ConfigError(path, "", "cannot read PNG: " + ErrnoText(errno));
  }
  if (got != sizeof signature || png_sig_cmp(signature, 0, sizeof signature) != 0) {
    throw ConfigError(path, "", "not a PNG file (no PNG signature)");
  }

  // Read the header and choose the output format.
  PngReadState state;
  PngReadStateGuard guard{&state};
  int width = 0, height = 0, channels = 0;
  std::size_t rowbytes = 0;
  if (!ReadPngHeader(fp.get(), &state, &width, &height, &channels, &rowbytes)) {
    throw ConfigError(path, "", std::string("corrupt or truncated PNG: ") + state.ctx.message);
  }
  if (channels != 1 && channels != 3 && channels != 4) {
    throw ConfigError(path, "",
                      "unsupported PNG layout: " + std::to_string(channels) + " channels");
  }
  const std::size_t bytes = rowbytes * static_cast<std::size_t>(height);
  if (width <= 0 || height <= 0 || rowbytes != static_cast<std::size_t>(width) * channels ||
      bytes > kMaxImageBytes) {
    throw ConfigError(path, "", "unsupported PNG size " + std::to_string(width) + "x" +
                                    std::to_string(height) + "x" + std::to_string(channels));
  }

  // Read the pixels straight into the image, row 0 at the top.
  Image image(width, height, channels);
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) rows[static_cast<std::size_t>(y)] = image.row(y);
  if (!ReadPngPixels(&state, rows.data())) {
    throw ConfigError(path, "", std::string("corrupt or truncated PNG: ") + state.ctx.message);
  }
  return image;
}

}  // namespace formica::render
