// Reports for every pen parser and the stroke segmenter. Byte 0 picks the protocol;
// the rest is a stream of reports, each prefixed by its length byte. The generic parser
// gets the XP-Pen Deco 01 and Wacom PTH-660 style descriptors.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hid/pen.hpp"
#include "hid/strokes.hpp"

namespace {
const std::vector<std::uint8_t> kDeco01 = {
    0x05, 0x0d, 0x09, 0x01, 0xa1, 0x01, 0x85, 0x07, 0x09, 0x20, 0xa1, 0x00, 0x09, 0x42, 0x09, 0x44,
    0x09, 0x45, 0x15, 0x00, 0x25, 0x01, 0x75, 0x01, 0x95, 0x03, 0x81, 0x02, 0x95, 0x02, 0x81, 0x03,
    0x09, 0x32, 0x95, 0x01, 0x81, 0x02, 0x95, 0x02, 0x81, 0x03, 0x75, 0x10, 0x95, 0x01, 0x35, 0x00,
    0xa4, 0x05, 0x01, 0x09, 0x30, 0x65, 0x13, 0x55, 0x0d, 0x46, 0x10, 0x27, 0x27, 0x38, 0x63, 0x00,
    0x00, 0x81, 0x02, 0x09, 0x31, 0x46, 0x6a, 0x18, 0x26, 0x03, 0x3e, 0x81, 0x02, 0xb4, 0x09, 0x30,
    0x45, 0x00, 0x26, 0xff, 0x1f, 0x81, 0x42, 0x09, 0x3d, 0x09, 0x3e, 0x15, 0x81, 0x25, 0x7f, 0x75,
    0x08, 0x95, 0x02, 0x81, 0x02, 0xc0, 0xc0};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  using namespace sketch::hid;
  const auto names = protocol_names();
  const std::string protocol = names[data[0] % names.size()];
  std::string why;
  const DeviceEntry* entry = find_device(0x056a, 0x037a);
  auto parser = make_pen_parser(entry, kDeco01, true, protocol, why);
  if (!parser) return 0;
  PenRanges r = parser->native_ranges();
  if (!r.known()) r.x_max = r.y_max = r.pressure_max = 1000;
  StrokeSegmenter seg(1, r);
  std::vector<PenEvent> events;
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
  seg.finish(t, StrokeEndReason::end_of_input, events);
  if (seg.stroke_open()) __builtin_trap();  // a stroke must never be left open
  return 0;
}
