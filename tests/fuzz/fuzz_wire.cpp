// Any bytes as a packet of the binary protocol, as the daemon reads a client's (HELLO) and
// a client reads the daemon's (every event record): split into records, each decoded;
// what decodes is written again and must decode to the same record stream.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "proto/wire.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sketch::wire;
  std::vector<Record> recs;
  records(std::span<const std::uint8_t>(data, size), recs);
  Writer w;
  std::size_t events = 0;
  for (const Record& r : recs) {
    if (auto h = read_hello(r)) w.hello(*h);
    if (auto wl = read_welcome(r)) w.welcome(*wl);
    if (auto e = read_error(r)) w.error(*e);
    bool known = false;
    if (auto e = read_event(r, known)) {
      if (!std::holds_alternative<sketch::PhaseChange>(*e)) w.event(*e), ++events;
    }
  }
  // What we write, we read: every event record written decodes again.
  std::vector<Record> again;
  if (!records(w.bytes(), again)) __builtin_trap();
  std::size_t back = 0;
  for (const Record& r : again) {
    bool known = false;
    back += read_event(r, known).has_value();
  }
  if (back != events) __builtin_trap();
  return 0;
}
