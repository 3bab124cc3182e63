// Image I/O: bit-exact PNG round trips and errors that name the file.
#include "hippo/io/image_io.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "../test_data.h"
#include "hippo/util/error.h"

namespace hippo {
namespace {

namespace fs = std::filesystem;

// Asserts that `f` throws InputError whose message contains `needle`.
template <typename F>
void ExpectInputErrorContaining(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "expected InputError containing '" << needle << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message '" << e.what() << "' lacks '" << needle << "'";
  }
}

size_t CountEntries(const fs::path& dir) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) (void)e, ++n;
  return n;
}

TEST(ImageIo, Rgb8RoundTripIsBitExact) {
  const auto dir = test::TempDir("imageio_rgb8");
  ColorImage in(7, 5, 3);  // odd width: catches stride mistakes
  std::mt19937 rng(1);
  for (auto& v : in.data) v = uint8_t(rng());
  in.at(0, 0, 0) = 0, in.at(0, 0, 1) = 255, in.at(6, 4, 2) = 255;
  WritePng(dir / "c.png", in);
  const ColorImage out = ReadColorImage(dir / "c.png");
  ASSERT_EQ(out.width, 7);
  ASSERT_EQ(out.height, 5);
  ASSERT_EQ(out.channels, 3);
  EXPECT_EQ(out.data, in.data);
  EXPECT_EQ(CountEntries(dir), 1u);  // no temporary file left behind
}

TEST(ImageIo, Grey8RoundTripIsBitExact) {
  const auto dir = test::TempDir("imageio_grey8");
  MaskImage in(9, 4, 1);
  for (size_t i = 0; i < in.data.size(); ++i) in.data[i] = uint8_t(i * 37 % 256);
  in.data.front() = 0, in.data.back() = 255;
  WritePng(dir / "m.png", in);
  const MaskImage out = ReadMaskImage(dir / "m.png");
  ASSERT_EQ(out.width, 9);
  ASSERT_EQ(out.height, 4);
  ASSERT_EQ(out.channels, 1);
  EXPECT_EQ(out.data, in.data);
  // Grey read as colour expands to RGB with equal channels.
  const ColorImage rgb = ReadColorImage(dir / "m.png");
  ASSERT_EQ(rgb.channels, 3);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 9; ++x)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(rgb.at(x, y, c), in.at(x, y));
}

TEST(ImageIo, Png16RoundTripIsBitExact) {
  const auto dir = test::TempDir("imageio_png16");
  Image<uint16_t> in(11, 3, 1);
  std::mt19937 rng(2);
  for (auto& v : in.data) v = uint16_t(rng());
  const uint16_t special[] = {0, 1, 255, 256, 258, 32767, 32768, 40000, 65534, 65535};
  for (size_t i = 0; i < std::size(special); ++i) in.data[i] = special[i];
  WritePng16(dir / "d.png", in);
  const Image<uint16_t> out = ReadPng16(dir / "d.png");
  ASSERT_EQ(out.width, 11);
  ASSERT_EQ(out.height, 3);
  ASSERT_EQ(out.channels, 1);
  EXPECT_EQ(out.data, in.data);
  EXPECT_EQ(CountEntries(dir), 1u);
}

TEST(ImageIo, ReadPng16OnAn8BitPngThrowsNamingTheFile) {
  const auto dir = test::TempDir("imageio_png16_8bit");
  WritePng(dir / "eight.png", MaskImage(4, 4, 1, 9));
  ExpectInputErrorContaining([&] { ReadPng16(dir / "eight.png"); }, "eight.png");
  ExpectInputErrorContaining([&] { ReadPng16(dir / "eight.png"); }, "16-bit");
}

TEST(ImageIo, MissingFileThrowsNamingTheFile) {
  const auto dir = test::TempDir("imageio_missing");
  const fs::path p = dir / "nope_missing.png";
  ExpectInputErrorContaining([&] { ReadColorImage(p); }, p.string());
  ExpectInputErrorContaining([&] { ReadPng16(p); }, p.string());
  ExpectInputErrorContaining([&] { ReadMaskImage(p); }, p.string());
}

TEST(ImageIo, GarbageFileThrowsNamingTheFile) {
  const auto dir = test::TempDir("imageio_garbage");
  const fs::path p = dir / "garbage.png";
  {
    std::ofstream out(p, std::ios::binary);
    std::mt19937 rng(3);
    for (int i = 0; i < 4096; ++i) out.put(char(rng()));
  }
  ExpectInputErrorContaining([&] { ReadColorImage(p); }, p.string());
  ExpectInputErrorContaining([&] { ReadPng16(p); }, p.string());
  ExpectInputErrorContaining([&] { ReadMaskImage(p); }, p.string());
  // A PNG signature followed by garbage is no better.
  const fs::path q = dir / "truncated.png";
  {
    WritePng(q, ColorImage(32, 32, 3, 100));
    const auto size = fs::file_size(q);
    fs::resize_file(q, size / 2);
  }
  ExpectInputErrorContaining([&] { ReadColorImage(q); }, q.string());
}

TEST(ImageIo, WritingAnEmptyImageThrowsAndLeavesNoFile) {
  const auto dir = test::TempDir("imageio_empty");
  EXPECT_THROW(WritePng(dir / "e.png", ColorImage()), InputError);
  EXPECT_THROW(WritePng16(dir / "e16.png", Image<uint16_t>()), InputError);
  EXPECT_THROW(WritePng(dir / "two.png", Image<uint8_t>(4, 4, 2)), InputError);  // 2 channels
  EXPECT_FALSE(fs::exists(dir / "e.png"));
  EXPECT_FALSE(fs::exists(dir / "e16.png"));
  EXPECT_FALSE(fs::exists(dir / "two.png"));
  EXPECT_EQ(CountEntries(dir), 0u);
}

TEST(ImageIo, WriteReplacesAnExistingFile) {
  const auto dir = test::TempDir("imageio_replace");
  WritePng(dir / "r.png", MaskImage(3, 3, 1, 10));
  WritePng(dir / "r.png", MaskImage(2, 5, 1, 200));
  const MaskImage out = ReadMaskImage(dir / "r.png");
  EXPECT_EQ(out.width, 2);
  EXPECT_EQ(out.height, 5);
  EXPECT_EQ(out.at(1, 4), 200);
  EXPECT_EQ(CountEntries(dir), 1u);
}

}  // namespace
}  // namespace hippo
