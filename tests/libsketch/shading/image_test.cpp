#include "sketch/image.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stb_image_write.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace sketch;
using ::testing::HasSubstr;

namespace {
std::string tmp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("sketch_image_test_" + std::to_string(::getpid()) + name)).string();
}
void write(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }
std::string error_of(const std::string& path) {
  try {
    read_gray8(path);
  } catch (const ImageError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Image, ReadsPgmBinaryAndText) {
  const std::string p5 = tmp("a.pgm"), p2 = tmp("b.pgm");
  write(p5, std::string("P5\n# comment\n3 2\n255\n") + std::string("\x00\x80\xff\x10\x20\x30", 6));
  write(p2, "P2\n3 2\n255\n0 128 255\n16 32 48\n");
  for (const auto& p : {p5, p2}) {
    Image img = read_gray8(p);
    ASSERT_EQ(img.width, 3);
    ASSERT_EQ(img.height, 2);
    EXPECT_FLOAT_EQ(img.at(0, 0), 0.0f);
    EXPECT_FLOAT_EQ(img.at(1, 0), 128 / 255.0f);
    EXPECT_FLOAT_EQ(img.at(2, 1), 48 / 255.0f);
    std::remove(p.c_str());
  }
}

TEST(Image, ReadsGrayPngAndRefusesColour) {
  const std::string gray = tmp("g.png"), rgb = tmp("c.png");
  const unsigned char px[6] = {0, 51, 102, 153, 204, 255};
  ASSERT_TRUE(stbi_write_png(gray.c_str(), 3, 2, 1, px, 3));
  ASSERT_TRUE(stbi_write_png(rgb.c_str(), 2, 1, 3, px, 6));
  Image img = read_gray8(gray);
  EXPECT_FLOAT_EQ(img.at(2, 1), 1.0f);
  EXPECT_THAT(error_of(rgb), HasSubstr("not grayscale"));
  std::remove(gray.c_str());
  std::remove(rgb.c_str());
}

TEST(Image, BadImagesGiveClearErrors) {
  const std::string p = tmp("bad");
  write(p, "");
  EXPECT_THAT(error_of(p), HasSubstr("empty file"));
  write(p, "P5\n100 100\n255\n" + std::string(50, 'x'));
  EXPECT_THAT(error_of(p), HasSubstr("truncated PGM"));
  write(p, "P5\n20000 20000\n255\n");
  EXPECT_THAT(error_of(p), HasSubstr("larger than 16384"));
  write(p, "P5\n4 4\n65535\n");
  EXPECT_THAT(error_of(p), HasSubstr("not 8-bit"));
  write(p, "P6\n1 1\n255\nabc");
  EXPECT_THAT(error_of(p), HasSubstr("not 8-bit grayscale"));
  write(p, "P5\n0 4\n255\n");
  EXPECT_THAT(error_of(p), HasSubstr("no pixels"));
  write(p, "\x89PNG\r\n\x1a\n garbage");
  EXPECT_THAT(error_of(p), HasSubstr(p));
  EXPECT_THAT(error_of(tmp("missing")), HasSubstr("cannot open"));
  std::remove(p.c_str());
}

// A PNG of 8 × 6 px whose compressed data does not end where its rows do (found by
// fuzz_image, kept in its corpus): stb_image asked for 2 GiB to inflate it. libpng reads
// the rows it has room for and says the data is bad.
TEST(Image, APngThatInflatesPastItsRowsIsRefused) {
  const std::string p = std::string(SKETCH_SOURCE_DIR) + "/tests/fuzz/corpus/image/png-inflates-to-2gib";
  const std::string e = error_of(p);
  EXPECT_THAT(e, HasSubstr(p));
  EXPECT_THAT(e, HasSubstr("cannot decode image"));
}

TEST(Image, PfmIsLittleEndianBottomToTop) {
  Image img(3, 2, 0.0f);
  img.at(0, 0) = 1.5f;   // top-left
  img.at(2, 1) = -2.0f;  // bottom-right
  const std::string p = tmp("d.pfm");
  write_pfm(p, img);
  std::ifstream in(p, std::ios::binary);
  std::string magic, dims, scale;
  std::getline(in, magic);
  std::getline(in, dims);
  std::getline(in, scale);
  EXPECT_EQ(magic, "Pf");
  EXPECT_EQ(dims, "3 2");
  EXPECT_EQ(scale, "-1.0");
  float first_row[3];
  in.read(reinterpret_cast<char*>(first_row), sizeof first_row);
  EXPECT_FLOAT_EQ(first_row[2], -2.0f);  // the file starts with the bottom row
  Image back = read_pfm(p);
  EXPECT_EQ(back.pixels, img.pixels);
  const std::string png = tmp("d.png");
  EXPECT_NO_THROW(write_png16_normalized(png, img));
  EXPECT_GT(std::filesystem::file_size(png), 20u);
  std::remove(p.c_str());
  std::remove(png.c_str());
}
