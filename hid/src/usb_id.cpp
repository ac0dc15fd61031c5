#include "hid/usb_id.hpp"

#include <charconv>

namespace sketch::hid {

std::optional<UsbId> parse_usb_id(std::string_view text) {
  const auto colon = text.find(':');
  if (colon == std::string_view::npos) return std::nullopt;
  auto hex = [](std::string_view s) -> std::optional<std::uint16_t> {
    if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) s.remove_prefix(2);
    unsigned v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v, 16);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size() || v > 0xffff) return std::nullopt;
    return static_cast<std::uint16_t>(v);
  };
  const auto vid = hex(text.substr(0, colon)), pid = hex(text.substr(colon + 1));
  if (!vid || !pid) return std::nullopt;
  return UsbId{*vid, *pid};
}

}  // namespace sketch::hid
