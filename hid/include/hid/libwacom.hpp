// libwacom's model names and sizes for USB ids, at run time (its database is read once).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace sketch::hid {

struct LibwacomInfo {
  std::string name;
  double width_mm = 0, height_mm = 0;
  int buttons = 0, rings = 0, strips = 0;  // the pad's (express keys, touch rings, touch strips)
};

std::optional<LibwacomInfo> libwacom_lookup(std::uint16_t vendor_id, std::uint16_t product_id);

}  // namespace sketch::hid
