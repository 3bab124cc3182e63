#pragma once
// PNG/JPEG reading (libpng, libjpeg) and PNG writing (libpng, 8- and 16-bit).
// Every failure throws InputError naming the file.
#include <cstdint>
#include <filesystem>

#include "hippo/types/image.h"

namespace hippo {

// Any 8-bit PNG/JPEG; grey is expanded to RGB, alpha dropped.
ColorImage ReadColorImage(const std::filesystem::path& path);
// A 1-channel 16-bit PNG (BOP depth: value × depth_scale = mm).
Image<uint16_t> ReadPng16(const std::filesystem::path& path);
// A 1-channel 8-bit PNG; the first channel of a colour file is used.
MaskImage ReadMaskImage(const std::filesystem::path& path);

// 1 (grey) or 3 (RGB) channel 8-bit PNG, written atomically.
void WritePng(const std::filesystem::path& path, const Image<uint8_t>& image);
// 1-channel 16-bit PNG, written atomically.
void WritePng16(const std::filesystem::path& path, const Image<uint16_t>& image);

}  // namespace hippo
