// Any bytes as a report descriptor: parse, find pen reports, extract every field from
// the same bytes as a report. Must never crash, hang or read out of bounds.
#include <cstddef>
#include <cstdint>
#include <span>

#include "hid/descriptor.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::span<const std::uint8_t> bytes(data, size);
  auto d = sketch::hid::parse_descriptor(bytes);
  if (!d) return 0;
  for (const auto& f : d->fields) {
    (void)f.extract(bytes, 0);
    (void)f.extract(bytes, 1);
    (void)f.physical_extent_mm();
  }
  (void)sketch::hid::find_pen_reports(*d);
  return 0;
}
