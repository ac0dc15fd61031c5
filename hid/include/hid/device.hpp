// What is known of a device before its first report — from a trace's header lines, or
// from a live hidraw node (sysfs, hidapi, the USB string descriptors read at init): the
// decoder's input besides the reports.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace sketch::hid {

struct DeviceDescription {
  std::string name, phys;
  std::optional<std::uint32_t> bus, vendor_id, product_id;
  int interface = -1;  // USB interface number (-1: unknown)
  std::vector<std::uint8_t> descriptor;  // the report descriptor
  bool has_descriptor = false;
  // USB string descriptors (index → raw descriptor bytes: bLength, 0x03, data): the
  // tablet's parameter strings.
  std::map<int, std::vector<std::uint8_t>> strings;
};

}  // namespace sketch::hid
