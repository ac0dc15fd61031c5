#include "sketch/image.hpp"

#include <fmt/format.h>
#include <png.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>

namespace sketch {

namespace {

std::vector<unsigned char> slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ImageError(fmt::format("{}: cannot open file", path));
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) throw ImageError(fmt::format("{}: empty file", path));
  return bytes;
}

void check_size(const std::string& path, long w, long h) {
  if (w <= 0 || h <= 0) throw ImageError(fmt::format("{}: image has no pixels ({}x{})", path, w, h));
  if (w > kMaxImageSide || h > kMaxImageSide)
    throw ImageError(fmt::format("{}: {}x{} is larger than {} px on a side", path, w, h, kMaxImageSide));
}

// Netpbm header token, skipping whitespace and # comments.
bool pnm_token(const std::vector<unsigned char>& b, std::size_t& pos, long& out) {
  while (pos < b.size()) {
    if (b[pos] == '#') {
      while (pos < b.size() && b[pos] != '\n') ++pos;
    } else if (std::isspace(b[pos])) {
      ++pos;
    } else {
      break;
    }
  }
  if (pos >= b.size() || !std::isdigit(b[pos])) return false;
  out = 0;
  while (pos < b.size() && std::isdigit(b[pos])) {
    out = out * 10 + (b[pos++] - '0');
    if (out > 1'000'000'000L) return false;
  }
  return true;
}

Image read_pgm(const std::string& path, const std::vector<unsigned char>& b) {
  const bool binary = b[1] == '5';
  std::size_t pos = 2;
  long w = 0, h = 0, maxval = 0;
  if (!pnm_token(b, pos, w) || !pnm_token(b, pos, h) || !pnm_token(b, pos, maxval))
    throw ImageError(fmt::format("{}: truncated or malformed PGM header", path));
  check_size(path, w, h);
  if (maxval != 255) throw ImageError(fmt::format("{}: PGM maxval {} is not 8-bit (255)", path, maxval));
  Image img(static_cast<int>(w), static_cast<int>(h), 1.0f);
  const std::size_t n = std::size_t(w) * std::size_t(h);
  if (binary) {
    ++pos;  // exactly one whitespace after maxval
    if (b.size() < pos + n)
      throw ImageError(fmt::format("{}: truncated PGM: {} of {} pixels", path, b.size() > pos ? b.size() - pos : 0, n));
    for (std::size_t i = 0; i < n; ++i) img.pixels[i] = b[pos + i] / 255.0f;
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      long v = 0;
      if (!pnm_token(b, pos, v)) throw ImageError(fmt::format("{}: truncated PGM: {} of {} pixels", path, i, n));
      if (v > 255) throw ImageError(fmt::format("{}: PGM value {} above maxval", path, v));
      img.pixels[i] = static_cast<float>(v) / 255.0f;
    }
  }
  return img;
}

}  // namespace

Image read_gray8(const std::string& path) {
  const std::vector<unsigned char> b = slurp(path);
  if (b.size() >= 2 && b[0] == 'P') {
    if (b[1] == '5' || b[1] == '2') return read_pgm(path, b);
    if (b[1] >= '1' && b[1] <= '7')
      throw ImageError(fmt::format("{}: P{} Netpbm image is not 8-bit grayscale (need P5 or P2)", path, char(b[1])));
  }
  // PNG through libpng's simplified API, which inflates the image row by row into the
  // buffer given: a small file whose compressed data would inflate far beyond its pixels
  // (a fuzzer's PNG of 8 × 6 px had stb_image ask for 2 GiB) costs no more than its rows.
  if (b.size() < 8 || png_sig_cmp(b.data(), 0, 8) != 0)
    throw ImageError(fmt::format("{}: not a PGM or PNG image", path));
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, b.data(), b.size()))
    throw ImageError(fmt::format("{}: not a PGM or PNG image ({})", path, png.message));
  struct Free {
    png_image* p;
    ~Free() { png_image_free(p); }
  } free_png{&png};
  check_size(path, long(png.width), long(png.height));
  const int channels = int(PNG_IMAGE_SAMPLE_CHANNELS(png.format));
  if (channels != 1) throw ImageError(fmt::format("{}: image has {} channels, not grayscale", path, channels));
  if (png.format & PNG_FORMAT_FLAG_LINEAR) throw ImageError(fmt::format("{}: image is 16-bit, not 8-bit", path));
  png.format = PNG_FORMAT_GRAY;
  std::vector<unsigned char> px(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, px.data(), 0, nullptr))
    throw ImageError(fmt::format("{}: cannot decode image: {}", path, png.message));
  Image img(int(png.width), int(png.height), 1.0f);
  for (std::size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = px[i] / 255.0f;
  return img;
}

void write_pfm(const std::string& path, const Image& img) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw ImageError(fmt::format("{}: cannot open for writing", path));
  out << "Pf\n" << img.width << ' ' << img.height << "\n-1.0\n";
  static_assert(std::endian::native == std::endian::little, "PFM writer assumes a little-endian host");
  for (int y = img.height - 1; y >= 0; --y)
    out.write(reinterpret_cast<const char*>(&img.pixels[std::size_t(y) * img.width]), sizeof(float) * img.width);
  if (!out) throw ImageError(fmt::format("{}: write failed", path));
}

Image read_pfm(const std::string& path) {
  const std::vector<unsigned char> b = slurp(path);
  std::string head(b.begin(), b.begin() + static_cast<long>(std::min<std::size_t>(b.size(), 64)));
  std::istringstream in(head);
  std::string magic;
  long w = 0, h = 0;
  double scale = 0;
  in >> magic >> w >> h >> scale;
  if (magic != "Pf" || !in) throw ImageError(fmt::format("{}: not a grayscale PFM", path));
  check_size(path, w, h);
  const std::size_t data = static_cast<std::size_t>(in.tellg()) + 1;
  const std::size_t n = std::size_t(w) * h;
  if (b.size() < data + 4 * n) throw ImageError(fmt::format("{}: truncated PFM", path));
  if (scale > 0) throw ImageError(fmt::format("{}: big-endian PFM is not supported", path));
  Image img(static_cast<int>(w), static_cast<int>(h), 0.0f);
  for (long y = 0; y < h; ++y)
    std::memcpy(&img.pixels[std::size_t(h - 1 - y) * w], &b[data + 4 * std::size_t(y) * w], 4 * std::size_t(w));
  return img;
}

void write_png16_normalized(const std::string& path, const Image& img) {
  if (img.pixels.empty()) throw ImageError(fmt::format("{}: nothing to write", path));
  auto [lo, hi] = std::minmax_element(img.pixels.begin(), img.pixels.end());
  const float span = *hi - *lo;
  std::vector<png_uint_16> px(img.pixels.size());
  for (std::size_t i = 0; i < px.size(); ++i)
    px[i] = static_cast<png_uint_16>(span > 0 ? std::lround((img.pixels[i] - *lo) / span * 65535.0f) : 0);
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(img.width);
  image.height = static_cast<png_uint_32>(img.height);
  image.format = PNG_FORMAT_LINEAR_Y;  // 16-bit gray
  if (!png_image_write_to_file(&image, path.c_str(), 0, px.data(), 0, nullptr))
    throw ImageError(fmt::format("{}: cannot write PNG: {}", path, image.message));
}

void write_png_rgba8(const std::string& path, int w, int h, const std::vector<std::uint8_t>& rgba) {
  if (w <= 0 || h <= 0 || rgba.size() != std::size_t(w) * std::size_t(h) * 4)
    throw ImageError(fmt::format("{}: {}x{} RGBA needs {} bytes, not {}", path, w, h, std::size_t(std::max(w, 0)) * std::max(h, 0) * 4, rgba.size()));
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(w);
  image.height = static_cast<png_uint_32>(h);
  image.format = PNG_FORMAT_RGBA;
  if (!png_image_write_to_file(&image, path.c_str(), 0, rgba.data(), 0, nullptr))
    throw ImageError(fmt::format("{}: cannot write PNG: {}", path, image.message));
}

}  // namespace sketch
