// The protocol registry: every protocol family by name, with its pen report IDs, its
// shortest report and its parser; and the choice of parser for a device.
#include <fmt/format.h>

#include <algorithm>

#include "parsers/families.hpp"

namespace sketch::hid {

namespace {

Protocol vendor(std::string_view name, std::string_view summary, std::vector<std::uint8_t> ids, std::size_t min_length,
                std::string_view label, std::unique_ptr<PenParser> (*make)(const Protocol&, const PenRanges&)) {
  return {name, summary, std::move(ids), min_length, fmt::format("{} shorter than {} bytes", label, min_length), make};
}

}  // namespace

const std::vector<Protocol>& protocols() {
  using namespace parsers;
  static const std::vector<Protocol> all = {
      {"generic", "descriptor-driven digitizer (HID Usage Tables ch. 16), with the table's quirks", {}, 0, "", nullptr},
      vendor("wacom-bpt", "Wacom Bamboo / One by Wacom / Intuos CTL-4xx pen report 2 (wacom_bpt_pen)", {0x02}, 9,
             "bpt pen report", make_wacom_bpt),
      vendor("wacom-intuos", "Wacom Intuos 3/4/5/Pro protocol 4/5 pen report 2 (wacom_intuos_general)", {0x02, 0x10},
             10, "Intuos pen report", make_wacom_intuos),
      vendor("wacom-graphire", "Wacom Graphire / Graphire4 / PenStation report 2 (wacom_graphire_irq)", {0x02}, 8,
             "Graphire pen report", make_wacom_graphire),
      vendor("wacom-penpartner", "Wacom PenPartner reports 1 and 2 (wacom_penpartner_irq)", {0x01, 0x02}, 7,
             "PenPartner report", make_wacom_penpartner),
      vendor("huion-v1", "UC-Logic/Huion v1 pen report 7, in-range bit inverted (hid-uclogic)", {0x07}, 8,
             "v1 pen report", make_huion_v1),
      vendor("huion-v2", "UC-Logic/Huion/Gaomon v2 vendor report 8 after string 200 (hid-uclogic)", {0x08}, 8,
             "v2 report", make_huion_v2),
      vendor("xppen-v2", "XP-Pen UGEE v2 vendor report 2 after 02 b0 04 (hid-uclogic)", {0x02}, 10, "XP-Pen v2 report",
             make_xppen_v2),
  };
  return all;
}

const Protocol* find_protocol(std::string_view name) {
  for (const auto& p : protocols())
    if (p.name == name) return &p;
  return nullptr;
}

std::string protocol_list() {
  std::string s;
  for (const auto& p : protocols()) s += (s.empty() ? "" : ", ") + std::string(p.name);
  return s;
}

namespace parsers {

PenRanges table_ranges(const DeviceEntry* e, PenRanges r) {
  if (!e) return r;
  bool used = false;
  auto apply = [&](const std::optional<std::int64_t>& v, std::int64_t& slot) {
    if (v) slot = *v, used = true;
  };
  apply(e->x_max, r.x_max);
  apply(e->y_max, r.y_max);
  apply(e->pressure_max, r.pressure_max);
  apply(e->quirks.x_max, r.x_max);
  apply(e->quirks.y_max, r.y_max);
  apply(e->quirks.pressure_max, r.pressure_max);
  if (e->width_mm && e->height_mm) r.width_mm = e->width_mm, r.height_mm = e->height_mm;
  if (used) r.source = "device table";
  return r;
}

bool VendorParser::is_pen_id(std::uint8_t id) const {
  return std::find(protocol_.report_ids.begin(), protocol_.report_ids.end(), id) != protocol_.report_ids.end();
}

ReportResult VendorParser::check(std::span<const std::uint8_t> d) const {
  if (d.empty()) return malformed("empty report");
  if (!is_pen_id(d[0])) return other("not a pen report");
  if (d.size() < protocol_.min_length) return malformed(protocol_.short_reason.c_str());
  return kPen;
}

}  // namespace parsers

std::unique_ptr<PenParser> make_pen_parser(const DeviceEntry* entry, std::span<const std::uint8_t> descriptor,
                                           bool has_descriptor, const std::string& forced, std::string& why) {
  std::unique_ptr<PenParser> generic;
  if (has_descriptor) {
    auto desc = parse_descriptor(descriptor);
    if (!desc) {
      why = fmt::format("report descriptor: byte {}: {}", desc.error().position, desc.error().reason);
      if (forced.empty() || forced == "generic") return nullptr;
    } else {
      generic = parsers::make_generic(std::move(*desc), entry);
    }
  }
  std::string protocol = forced;
  if (protocol.empty()) {
    if (generic) return generic;
    if (entry && !entry->vendor_protocol.empty() && has_descriptor)
      protocol = entry->vendor_protocol;  // an opaque vendor descriptor: vendor mode
    else if (entry && entry->protocol != "generic")
      protocol = entry->protocol;
  }
  if (protocol == "generic") {
    if (generic) return generic;
    why = has_descriptor ? "the report descriptor has no pen report" : "generic protocol needs a report descriptor";
    return nullptr;
  }
  if (const Protocol* p = find_protocol(protocol); p && p->make)
    return p->make(*p, parsers::table_ranges(entry, PenRanges{}));
  if (protocol.empty())
    why = entry ? "the report descriptor has no pen report and the device table names no vendor protocol"
                : "no pen report in the descriptor and the device is not in the device table";
  else
    why = fmt::format("unknown protocol \"{}\"", protocol);
  return nullptr;
}

PenRanges resolve_ranges(const PenRanges& native, const DeviceEntry* entry, const std::optional<PenRanges>& param_string) {
  PenRanges r = native;
  if (param_string) {
    r.x_min = r.y_min = 0;
    r.x_max = param_string->x_max, r.y_max = param_string->y_max;
    r.pressure_max = param_string->pressure_max;
    if (param_string->width_mm) r.width_mm = param_string->width_mm, r.height_mm = param_string->height_mm;
    r.source = param_string->source;
  }
  return parsers::table_ranges(entry, r);
}

}  // namespace sketch::hid
