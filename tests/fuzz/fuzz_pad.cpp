// Pad reports through the whole decoder: the frame parser (keys, buttons, wheels, rollers),
// the generic parser's pad reports (Wacom's keys, rings and strips, turned), the vendor
// pads and the table's frame and pen descriptors, into PadTracker and the stroke
// segmenter. Byte 0 picks the device's ids (a tablet of each family whose table entry
// says something of its pad); bytes 1-2 the length of the report descriptor that follows
// (0: none, then the table's own descriptors apply); the rest is a stream of reports,
// each prefixed by its length byte and followed by a time step byte.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hid/decode.hpp"

namespace {

struct Ids {
  std::uint16_t vid, pid;
  int interface;
};
// XP-Pen Deco 03 (keyboard frame), UC-Logic TWHA60 (frame descriptor, interface 1),
// UGTizer GP0610 (roller), VEIKK A30, Wacom PTH-660 (ring turned), Cintiq Pro 16 (named
// keys), Huion shared id 006e (pen descriptor), ViewSonic PD1011, Kamvas Pro 19, XP-Pen
// Artist 24 and Artist Pro 16 Gen2 (BPF quirks), an unknown device.
constexpr Ids kIds[] = {{0x28bd, 0x0096, 1}, {0x5543, 0x0781, 1}, {0x2179, 0x0053, 1}, {0x2feb, 0x0002, 2},
                        {0x056a, 0x0357, 0}, {0x056a, 0x0350, 0}, {0x256c, 0x006e, 1}, {0x0543, 0xe621, 0},
                        {0x256c, 0x006b, 0}, {0x28bd, 0x093a, 0}, {0x28bd, 0x095b, 0}, {0x1234, 0x5678, 0}};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sketch::hid;
  if (size < 3) return 0;
  const Ids& ids = kIds[data[0] % (sizeof kIds / sizeof kIds[0])];
  const std::size_t n = std::min<std::size_t>(data[1] | (std::size_t(data[2]) << 8), size - 3);
  DeviceDescription d;
  d.vendor_id = ids.vid, d.product_id = ids.pid, d.interface = ids.interface;
  d.has_descriptor = n > 0;
  d.descriptor.assign(data + 3, data + 3 + n);
  DecodeOptions o;
  o.pads_of_unknown_tablets = data[0] & 0x80;
  std::string why;
  auto dec = DeviceDecoder::create(d, 1, o, why);
  if (!dec) {
    if (why.empty()) __builtin_trap();  // a refusal always says why
    return 0;
  }
  std::vector<sketch::TabletEvent> events;
  std::size_t pos = 3 + n;
  std::int64_t t = 0;
  while (pos < size) {
    const std::size_t declared = data[pos++];
    const std::size_t len = std::min<std::size_t>(declared, size - pos);
    const ReportResult r = dec->feed(std::span<const std::uint8_t>(data + pos, len), t, events);
    if (r.kind != ReportKind::pen && r.kind != ReportKind::pad && r.reason == nullptr) __builtin_trap();
    pos += len;
    t += pos < size ? std::int64_t(data[pos++]) * 1000 - 20000 : 1000;  // also clocks that go back
  }
  dec->finish(t, sketch::StrokeEndReason::end_of_input, events);
  if (events.size() > 64 * (size + 1)) __builtin_trap();  // events stay proportional to the input
  return 0;
}
