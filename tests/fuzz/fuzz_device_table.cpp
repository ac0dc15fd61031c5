// Any text as a device table (the generated daemon/data/devices.json and its hand-written
// overlay are read by parse_device_table): entries, or a std::runtime_error that starts
// "device table" — never a crash or a library's internal message; the string indices of
// what parses are 0-255.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "hid/device_table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sketch::hid;
  std::vector<DeviceEntry> table;
  try {
    table = parse_device_table(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).rfind("device table", 0) != 0) __builtin_trap();
    return 0;
  }
  for (const DeviceEntry& e : table)
    for (const auto& [index, pattern] : e.device_strings)
      if (index < 0 || index > 255) __builtin_trap();
  return 0;
}
