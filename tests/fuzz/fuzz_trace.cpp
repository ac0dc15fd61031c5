// Any text as a hid-recorder trace, then written back and read again.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "hid/trace.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  sketch::hid::TraceReadOptions o;
  o.allow_missing_descriptor = size & 1;
  auto t = sketch::hid::read_trace(in, o);
  if (!t) return 0;
  std::ostringstream out;
  sketch::hid::write_trace(out, *t);
  std::istringstream again(out.str());
  sketch::hid::TraceReadOptions all;
  all.allow_missing_descriptor = true;
  auto back = sketch::hid::read_trace(again, all);
  if (!back || back->event_count() != t->event_count()) __builtin_trap();  // what we write we read
  return 0;
}
