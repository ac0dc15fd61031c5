// USB ids as people type them: "056a:037a" (hex, either case, an optional 0x each).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace sketch::hid {

struct UsbId {
  std::uint16_t vendor_id = 0, product_id = 0;
};

// nullopt unless the text is exactly VID:PID in hex, each at most 0xffff.
std::optional<UsbId> parse_usb_id(std::string_view text);

}  // namespace sketch::hid
