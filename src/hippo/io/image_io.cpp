#include "hippo/io/image_io.h"

// Reading with libpng and libjpeg(-turbo), not stb_image: fuzzing (bench/fuzz.sh)
// found Debian 12's stb_image indexing past a Huffman table on a crafted JPEG
// within seconds; both libraries are fuzzed upstream (OSS-Fuzz) and report
// every error through a callback, which becomes an InputError here.
#include <jpeglib.h>
#include <png.h>

#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "hippo/util/error.h"
#include "hippo/util/files.h"

namespace hippo {

namespace {

// A decoded file: 8-bit RGB or grey, or 16-bit grey (native byte order).
struct Decoded {
  int width = 0, height = 0, channels = 0, bytes_per_sample = 1;
  std::vector<uint8_t> pixels;
  std::vector<uint8_t*> rows;  // here, not on the decoder's stack: longjmp skips no destructor
  std::string error;
};

// Images above this are refused before any pixel buffer is allocated, so a
// small file that claims to be huge cannot make us allocate gigabytes.
constexpr double kMaxPixels = double(1 << 27);  // 134 Mpx (e.g. 16384 x 8192)

std::string CheckSize(double w, double h) {
  if (w <= 0 || h <= 0) return "image has no pixels";
  if (w * h > kMaxPixels) return "image of " + std::to_string(long(w)) + " x " + std::to_string(long(h)) +
                                 " px is over the 134 Mpx limit";
  return "";
}

// ---- PNG (libpng) ----------------------------------------------------------

struct PngInput {
  const uint8_t* p;
  size_t left;
  Decoded* out;
};

void PngError(png_structp png, png_const_charp msg) {
  static_cast<PngInput*>(png_get_error_ptr(png))->out->error = std::string("PNG: ") + msg;
  png_longjmp(png, 1);
}
void PngWarning(png_structp, png_const_charp) {}  // e.g. an unknown chunk: not an error

void PngRead(png_structp png, png_bytep data, png_size_t n) {
  auto* in = static_cast<PngInput*>(png_get_io_ptr(png));
  if (n > in->left) png_error(png, "file ends early (truncated PNG)");
  std::memcpy(data, in->p, n);
  in->p += n;
  in->left -= n;
}

// want16: the file must be 16-bit (depth); else 16-bit samples keep their
// high byte. Palette and low-bit grey are expanded, alpha is dropped, grey
// becomes RGB when rgb is asked for; a colour file stays RGB otherwise (the
// caller takes its first channel).
bool DecodePng(const std::string& bytes, bool rgb, bool want16, Decoded* out) {
  PngInput in{reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), out};
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &in, PngError, PngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    out->error = "PNG: out of memory";
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, &in, PngRead);
  png_read_info(png, info);
  png_uint_32 w = 0, h = 0;
  int depth = 0, type = 0;
  png_get_IHDR(png, info, &w, &h, &depth, &type, nullptr, nullptr, nullptr);
  out->error = CheckSize(w, h);
  // Deflate expands at most ~1032:1: a row count the file cannot hold is a lie.
  const double raw = double(h) * (std::ceil(double(w) * png_get_channels(png, info) * depth / 8) + 1);
  if (out->error.empty() && raw > 1100.0 * bytes.size() + 1e6)
    out->error = "PNG: the header's size (" + std::to_string(w) + " x " + std::to_string(h) +
                 ") cannot fit in a file of " + std::to_string(bytes.size()) + " bytes";
  if (out->error.empty() && want16 && depth != 16)
    out->error = "expected a 16-bit PNG (BOP depth), got " + std::to_string(depth) + "-bit";
  if (!out->error.empty()) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (type == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (type & PNG_COLOR_MASK_ALPHA) png_set_strip_alpha(png);
  if (depth == 16) {
    if (want16) png_set_swap(png);  // PNG is big-endian
    else png_set_strip_16(png);
  }
  const bool colour = (type & PNG_COLOR_MASK_COLOR) != 0;
  if (rgb && !colour) png_set_gray_to_rgb(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  out->width = int(w), out->height = int(h);
  out->channels = png_get_channels(png, info);
  out->bytes_per_sample = want16 ? 2 : 1;
  const size_t row_bytes = png_get_rowbytes(png, info);
  if (row_bytes != size_t(w) * out->channels * out->bytes_per_sample) png_error(png, "unexpected row layout");
  out->pixels.resize(row_bytes * h);
  out->rows.resize(h);
  for (png_uint_32 y = 0; y < h; ++y) out->rows[y] = out->pixels.data() + row_bytes * y;
  png_read_image(png, out->rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

// ---- JPEG (libjpeg) ---------------------------------------------------------

struct JpegError {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  Decoded* out;
};

// Records libjpeg's message after `prefix` and ends the decode.
[[noreturn]] void JpegFail(j_common_ptr c, const std::string& prefix, const char* suffix) {
  auto* e = reinterpret_cast<JpegError*>(c->err);
  char msg[JMSG_LENGTH_MAX];
  c->err->format_message(c, msg);
  e->out->error = prefix + msg + suffix;
  std::longjmp(e->jump, 1);
}
void JpegExit(j_common_ptr c) { JpegFail(c, "JPEG: ", ""); }
// libjpeg pads a truncated file with grey and only warns: a torn frame from a
// camera driver must not pass as an image, so the first warning ends the
// decode (and a corrupt file costs no full decode of a claimed size).
void JpegWarning(j_common_ptr c, int level) {
  if (level < 0) JpegFail(c, "JPEG data is corrupt or truncated (", ")");  // level >= 0: trace
}

bool DecodeJpeg(const std::string& bytes, bool rgb, Decoded* out) {
  jpeg_decompress_struct c;
  JpegError err;
  c.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = JpegExit;
  err.mgr.emit_message = JpegWarning;
  err.out = out;
  if (setjmp(err.jump)) {
    jpeg_destroy_decompress(&c);
    return false;
  }
  jpeg_create_decompress(&c);
  jpeg_mem_src(&c, reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
  jpeg_read_header(&c, TRUE);
  out->error = CheckSize(c.image_width, c.image_height);
  if (!out->error.empty()) {
    jpeg_destroy_decompress(&c);
    return false;
  }
  c.out_color_space = (rgb || c.num_components != 1) ? JCS_RGB : JCS_GRAYSCALE;
  jpeg_start_decompress(&c);
  out->width = int(c.output_width), out->height = int(c.output_height);
  out->channels = c.output_components;
  const size_t row_bytes = size_t(out->width) * out->channels;
  out->pixels.resize(row_bytes * out->height);
  while (c.output_scanline < c.output_height) {
    JSAMPROW row = out->pixels.data() + row_bytes * c.output_scanline;
    jpeg_read_scanlines(&c, &row, 1);
  }
  jpeg_finish_decompress(&c);
  jpeg_destroy_decompress(&c);
  return true;
}

Decoded Decode(const fs::path& path, bool rgb, bool want16) {
  std::error_code ec;
  Require(fs::status(path, ec).type() != fs::file_type::not_found, path.string(), "image file not found");
  const std::string bytes = ReadTextFile(path);
  Decoded d;
  const auto starts = [&](const char* magic, size_t n) { return bytes.compare(0, n, magic, n) == 0; };
  bool ok = false;
  if (starts("\x89PNG\r\n\x1a\n", 8)) {
    ok = DecodePng(bytes, rgb, want16, &d);
  } else if (starts("\xff\xd8\xff", 3)) {
    Require(!want16, path.string(), "expected a 16-bit PNG (BOP depth), got a JPEG");
    ok = DecodeJpeg(bytes, rgb, &d);
  } else {
    d.error = "neither PNG nor JPEG";
  }
  Require(ok, path.string(), "cannot decode image (" + d.error + ")");
  return d;
}

// The first channel of each pixel (grey files have only that one).
template <typename T>
Image<T> FirstChannel(const Decoded& d) {
  Image<T> img(d.width, d.height, 1);
  const T* src = reinterpret_cast<const T*>(d.pixels.data());
  for (size_t i = 0; i < img.data.size(); ++i) img.data[i] = src[i * d.channels];
  return img;
}

void PngWriteError(png_structp png, png_const_charp) { png_longjmp(png, 1); }  // not printed

template <typename T>
void WritePngImpl(const fs::path& path, const Image<T>& image, int bit_depth) {
  Require(!image.empty() && image.width > 0 && image.height > 0, path.string(),
          "refusing to write an empty image");
  Require(image.channels == 1 || image.channels == 3, path.string(),
          "PNG writer takes 1 or 3 channels");
  WriteAtomicWith(path, [&](const fs::path& tmp) {
    errno = 0;
    FILE* fp = std::fopen(tmp.c_str(), "wb");
    Require(fp != nullptr, path.string(), "cannot open for writing" + ErrnoText());
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, PngWriteError, PngWarning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info || setjmp(png_jmpbuf(png))) {
      // libpng's write error is a failed fwrite: a full disk or a file-size limit.
      const std::string why = std::ferror(fp) ? "write failed" + ErrnoText() : "PNG encoding failed";
      png_destroy_write_struct(&png, &info);
      std::fclose(fp);
      throw InputError(path.string() + ": " + why);
    }
    png_init_io(png, fp);
    png_set_compression_level(png, 3);  // fast; size barely differs for depth
    png_set_IHDR(png, info, image.width, image.height, bit_depth,
                 image.channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    if (bit_depth == 16) png_set_swap(png);  // PNG is big-endian, memory little-endian
    const size_t stride = size_t(image.width) * image.channels;
    for (int y = 0; y < image.height; ++y) {
      png_write_row(png, reinterpret_cast<png_const_bytep>(image.data.data() + stride * y));
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    Require(std::fclose(fp) == 0, path.string(), "write failed" + ErrnoText());
  });
}

}  // namespace

ColorImage ReadColorImage(const fs::path& path) {
  Decoded d = Decode(path, /*rgb=*/true, /*want16=*/false);
  ColorImage img;
  img.width = d.width, img.height = d.height, img.channels = 3;
  img.data = std::move(d.pixels);
  return img;
}

Image<uint16_t> ReadPng16(const fs::path& path) {
  return FirstChannel<uint16_t>(Decode(path, /*rgb=*/false, /*want16=*/true));
}

MaskImage ReadMaskImage(const fs::path& path) {
  return FirstChannel<uint8_t>(Decode(path, /*rgb=*/false, /*want16=*/false));
}

void WritePng(const fs::path& path, const Image<uint8_t>& image) { WritePngImpl(path, image, 8); }

void WritePng16(const fs::path& path, const Image<uint16_t>& image) {
  WritePngImpl(path, image, 16);
}

}  // namespace hippo
