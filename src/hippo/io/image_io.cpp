#include "hippo/io/image_io.h"

#include <png.h>

#include <cstdio>
#include <cstring>
#include <memory>

#include "hippo/util/error.h"
#include "hippo/util/files.h"

#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_FAILURE_USERMSG
#include <stb/stb_image.h>

namespace hippo {

namespace {

struct StbFree {
  void operator()(void* p) const { stbi_image_free(p); }
};

void RequireFile(const fs::path& path) {
  Require(fs::exists(path), path.string(), "image file not found");
  Require(fs::is_regular_file(path), path.string(), "not a regular file");
}

std::string StbReason() {
  const char* r = stbi_failure_reason();
  return std::string("cannot decode image (") + (r ? r : "unknown reason") + ")";
}

template <typename T>
void WritePngImpl(const fs::path& path, const Image<T>& image, int bit_depth) {
  Require(!image.empty() && image.width > 0 && image.height > 0, path.string(),
          "refusing to write an empty image");
  Require(image.channels == 1 || image.channels == 3, path.string(),
          "PNG writer takes 1 or 3 channels");
  WriteAtomicWith(path, [&](const fs::path& tmp) {
    FILE* fp = std::fopen(tmp.c_str(), "wb");
    Require(fp != nullptr, path.string(), "cannot open for writing");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info || setjmp(png_jmpbuf(png))) {
      png_destroy_write_struct(&png, &info);
      std::fclose(fp);
      throw InputError(path.string() + ": PNG encoding failed");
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
    Require(std::fclose(fp) == 0, path.string(), "write failed");
  });
}

}  // namespace

ColorImage ReadColorImage(const fs::path& path) {
  RequireFile(path);
  int w = 0, h = 0, n = 0;
  std::unique_ptr<uint8_t, StbFree> px(stbi_load(path.c_str(), &w, &h, &n, 3));
  Require(px != nullptr, path.string(), StbReason());
  ColorImage img(w, h, 3);
  std::memcpy(img.data.data(), px.get(), img.data.size());
  return img;
}

Image<uint16_t> ReadPng16(const fs::path& path) {
  RequireFile(path);
  Require(stbi_is_16_bit(path.c_str()) != 0, path.string(),
          "expected a 16-bit PNG (BOP depth), got another format or bit depth");
  int w = 0, h = 0, n = 0;
  std::unique_ptr<uint16_t, StbFree> px(stbi_load_16(path.c_str(), &w, &h, &n, 1));
  Require(px != nullptr, path.string(), StbReason());
  Image<uint16_t> img(w, h, 1);
  std::memcpy(img.data.data(), px.get(), img.data.size() * sizeof(uint16_t));
  return img;
}

MaskImage ReadMaskImage(const fs::path& path) {
  RequireFile(path);
  int w = 0, h = 0, n = 0;
  std::unique_ptr<uint8_t, StbFree> px(stbi_load(path.c_str(), &w, &h, &n, 1));
  Require(px != nullptr, path.string(), StbReason());
  MaskImage img(w, h, 1);
  std::memcpy(img.data.data(), px.get(), img.data.size());
  return img;
}

void WritePng(const fs::path& path, const Image<uint8_t>& image) { WritePngImpl(path, image, 8); }

void WritePng16(const fs::path& path, const Image<uint16_t>& image) {
  WritePngImpl(path, image, 16);
}

}  // namespace hippo
