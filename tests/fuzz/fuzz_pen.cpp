// Reports for every pen parser and the stroke segmenter. Byte 0 picks the protocol (and,
// for the generic parser, the descriptor: the XP-Pen Deco 01's or the Wacom PTH-660's,
// which has tilt, serials and Wacom's vendor page); the rest is a stream of reports, each
// prefixed by its length byte.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hid/parser.hpp"
#include "hid/strokes.hpp"

#include "fuzz_descriptors.hpp"  // kDeco01, kPth660: generated from tests/data by CMake

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  using namespace sketch::hid;
  const auto& all = protocols();
  const std::string protocol(all[data[0] % all.size()].name);
  std::string why;
  const DeviceEntry* entry = find_device(0x056a, 0x037a);
  const auto& descriptor = (data[0] / all.size()) % 2 ? kPth660 : kDeco01;
  auto parser = make_pen_parser(entry, descriptor, true, protocol, why);
  if (!parser) return 0;
  PenRanges r = parser->native_ranges();
  if (!r.known()) r.x_max = r.y_max = r.pressure_max = 1000;
  StrokeSegmenter seg(1, r);
  std::vector<sketch::TabletEvent> events;
  std::size_t pos = 1;
  std::int64_t t = 0;
  while (pos < size) {
    const std::size_t declared = data[pos++];
    const std::size_t len = std::min<std::size_t>(declared, size - pos);
    PenFrame f;
    if (parser->parse(std::span<const std::uint8_t>(data + pos, len), f).kind == ReportKind::pen)
      seg.feed(f, t, events);
    t += (len & 1) ? 1000 : -500;  // also clocks that go back
    pos += len;
  }
  seg.finish(t, sketch::StrokeEndReason::end_of_input, events);
  if (seg.stroke_open()) __builtin_trap();  // a stroke must never be left open
  return 0;
}
