// Any bytes as the image `sketch sfs` reads (PGM P5/P2 or PNG, 8-bit gray) and as a PFM
// height field: an Image of the size the header claims, within the 16384 px limit, or an
// ImageError that names the file — never a crash, a hang or another exception. The bytes
// reach the readers as a file (an in-memory one), as a user's would.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "sketch/image.hpp"

namespace {

void check(const sketch::Image& img) {
  if (img.width <= 0 || img.height <= 0 || img.width > sketch::kMaxImageSide || img.height > sketch::kMaxImageSide)
    __builtin_trap();
  if (img.pixels.size() != std::size_t(img.width) * std::size_t(img.height)) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const int fd = ::memfd_create("fuzz_image", 0);
  static const std::string path = "/proc/self/fd/" + std::to_string(fd);
  if (fd < 0 || ::ftruncate(fd, 0) != 0 || ::pwrite(fd, data, size, 0) != static_cast<ssize_t>(size)) return 0;
  for (int kind = 0; kind < 2; ++kind) {
    try {
      check(kind == 0 ? sketch::read_gray8(path) : sketch::read_pfm(path));
    } catch (const sketch::ImageError& e) {
      if (std::string(e.what()).rfind(path, 0) != 0) __builtin_trap();  // the message names the file
    }
  }
  return 0;
}
