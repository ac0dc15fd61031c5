// Any bytes as a report descriptor: parse, find pen reports, extract every field from
// the same bytes as a report, match it against the table and decide whether it is a pen
// node (as sketchd does for each hidraw node). Must never crash, hang or read out of bounds.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "hid/decode.hpp"
#include "hid/descriptor.hpp"
#include "hid/device_table.hpp"
#include "hid/parser.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::span<const std::uint8_t> bytes(data, size);
  using namespace sketch::hid;
  DeviceDescription desc;
  desc.descriptor.assign(data, data + size);
  desc.has_descriptor = true;
  desc.interface = size % 3;
  for (auto [vid, pid] : {std::pair{0x256c, 0x006e}, {0x28bd, 0x0905}, {0x0458, 0x5005}, {0x1234, 0x5678}}) {
    desc.vendor_id = vid, desc.product_id = pid;
    const DeviceMatch m = match_device(static_cast<std::uint16_t>(vid), static_cast<std::uint16_t>(pid), desc);
    (void)pen_interface(desc, m.entry);
  }
  auto d = sketch::hid::parse_descriptor(bytes);
  if (!d) return 0;
  for (const auto& f : d->fields) {
    (void)f.extract(bytes, 0);
    (void)f.extract(bytes, 1);
    (void)f.physical_extent_mm();
  }
  (void)sketch::hid::find_pen_reports(*d);
  // Pad fields, and the descriptor's parser fed the same bytes as reports of each ID it
  // declares (pen and pad reports alike).
  for (const auto& pad : sketch::hid::find_pad_reports(*d))
    for (const auto* b : pad.buttons) (void)b->extract(bytes, 1);
  std::string why;
  if (auto parser = make_pen_parser(nullptr, desc.descriptor, true, "", why)) {
    std::vector<std::uint8_t> report(bytes.begin(), bytes.end());
    for (const auto& r : d->reports) {
      if (report.empty()) break;
      report[0] = r.id;
      PenFrame f;
      if (parser->parse(report, f).kind == ReportKind::pad) (void)parser->pad_frame();
    }
  }
  return 0;
}
