// Grayscale images in and depth maps out: 8-bit PGM/PNG, PFM, 16-bit PNG previews.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sketch/model_errors.hpp"

namespace sketch {

// A W×H float image, row-major from the top row (as on screen).
struct Image {
  int width = 0, height = 0;
  std::vector<float> pixels;
  Image() = default;
  Image(int w, int h, float fill) : width(w), height(h), pixels(std::size_t(w) * h, fill) {}
  float& at(int x, int y) { return pixels[std::size_t(y) * width + x]; }
  float at(int x, int y) const { return pixels[std::size_t(y) * width + x]; }
};

constexpr int kMaxImageSide = 16384;

// 8-bit grayscale PGM (P5, or P2 text) or PNG; value/255 = brightness. Throws ImageError
// naming the file: empty, truncated, not grayscale, not 8-bit, larger than 16384 px.
Image read_gray8(const std::string& path);

// Standard PFM, grayscale: "Pf", little-endian (scale −1), rows bottom to top.
void write_pfm(const std::string& path, const Image& image);
Image read_pfm(const std::string& path);

// 16-bit grayscale PNG of the image normalized to its own min..max (a preview).
void write_png16_normalized(const std::string& path, const Image& image);

// An 8-bit RGBA picture (rows from the top, w·h·4 bytes) as PNG. Throws ImageError.
void write_png_rgba8(const std::string& path, int w, int h, const std::vector<std::uint8_t>& rgba);

}  // namespace sketch
