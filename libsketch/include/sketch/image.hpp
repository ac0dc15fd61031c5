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

// Read access to a canvas-sized image that may be held over a window of the canvas only:
// canvas pixel (x, y) is the image's (x − x0, y − y0) inside the window, `outside` beyond
// it. A whole image converts to a view of itself (0 beyond the canvas). The view does not
// own the image.
struct ImageView {
  const Image* image = nullptr;
  int x0 = 0, y0 = 0;
  float outside = 0.0f;
  ImageView() = default;
  ImageView(const Image& whole) : image(&whole) {}  // NOLINT(google-explicit-constructor)
  ImageView(const Image& window, int left, int top, float beyond = 0.0f)
      : image(&window), x0(left), y0(top), outside(beyond) {}
  bool empty() const { return image == nullptr || image->pixels.empty(); }
  float at(int x, int y) const {
    const int i = x - x0, j = y - y0;
    return !image || i < 0 || j < 0 || i >= image->width || j >= image->height ? outside : image->at(i, j);
  }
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
