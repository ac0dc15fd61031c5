// Any text as a tablet settings file: parsed or refused with "line N: key: ...", never a
// crash; what parses is printed again and parses to the same settings, and mapping a
// point and a pressure through them stays in range.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "hid/settings.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sketch::hid;
  PenSettings s;
  try {
    s = parse_settings(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).rfind("line ", 0) != 0) __builtin_trap();  // every error names its line
    return 0;
  }
  if (!(parse_settings(settings_json(s)) == s)) __builtin_trap();
  for (double p : {0.0, 0.1, 0.5, 0.9, 1.0}) {
    const double q = apply_pressure_curve(s.pressure_curve, p);
    if (!(q >= 0 && q <= 1)) __builtin_trap();
    const Mapped m = map_point(s, p, 1 - p, 10, -10);
    if (!(m.x >= 0 && m.x <= 1 && m.y >= 0 && m.y <= 1)) __builtin_trap();
  }
  return 0;
}
