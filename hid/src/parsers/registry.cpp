// The protocol registry: every protocol family by name, with its pen report IDs, its
// shortest report and its parser; and the choice of parser for a device.
#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "parsers/families.hpp"

namespace sketch::hid {

namespace {

Protocol vendor(std::string_view name, std::string_view family, std::string_view summary, std::vector<std::uint8_t> ids,
                std::size_t min_length, std::string_view label, parsers::Factory make) {
  return {name, family, summary, std::move(ids), min_length,
          fmt::format("{} shorter than {} bytes", label, min_length), make};
}

}  // namespace

const std::vector<Protocol>& protocols() {
  using namespace parsers;
  static const std::vector<Protocol> all = {
      {"generic", "HID digitizer", "descriptor-driven digitizer (HID Usage Tables ch. 16), with the table's quirks", {},
       0, "", nullptr},
      {"frame", "pad", "the pad's controls as the firmware emulates them: keys, buttons and a wheel, by the descriptor",
       {}, 0, "", nullptr},
      // Wacom (linuxwacom/input-wacom wacom_wac.c)
      vendor("wacom-bpt", "Wacom", "Bamboo / One by Wacom / Intuos CTL-4xx pen report 2 (wacom_bpt_pen)", {0x02}, 9,
             "bpt pen report", wacom_bpt),
      vendor("wacom-intuos", "Wacom", "Intuos 1-5, Intuos Pro, Cintiq protocol 4/5 pen report 2 (wacom_intuos_general)",
             {0x02, 0x10}, 10, "Intuos pen report", wacom_intuos),
      vendor("wacom-intuos-v2", "Wacom", "Intuos Pro 2 / Intuos CTL-x100 / Cintiq Pro pen report 0x10, 24-bit X/Y",
             {0x10}, 10, "Intuos V2 pen report", wacom_intuos_v2),
      vendor("wacom-intuos-v3", "Wacom", "Intuos (Bluetooth generation) pen report 0x1f", {0x1f}, 12,
             "Intuos V3 pen report", wacom_intuos_v3),
      vendor("wacom-graphire", "Wacom", "Graphire / Graphire4 / Bamboo Fun / PenStation report 2 (wacom_graphire_irq)",
             {0x02}, 8, "Graphire pen report", wacom_graphire),
      vendor("wacom-penpartner", "Wacom", "PenPartner reports 1 and 2 (wacom_penpartner_irq)", {0x01, 0x02}, 7,
             "PenPartner report", wacom_penpartner),
      vendor("wacom-pl", "Wacom", "PL pen displays, 7-bit packed report (wacom_pl_irq)", {}, 8, "PL report", wacom_pl),
      vendor("wacom-ptu", "Wacom", "PTU pen displays report 2 (wacom_ptu_irq)", {0x02}, 8, "PTU report", wacom_ptu),
      vendor("wacom-bamboo-pad", "Wacom", "Bamboo Pad report 0x10, pen sub-report 1", {0x10}, 9,
             "Bamboo Pad report", wacom_bamboo_pad),
      // UC-Logic and the brands on its firmware (hid-uclogic)
      vendor("huion-v1", "UC-Logic/Huion",
             "UC-Logic v1 pen report 7 (in-range bit inverted in proprietary mode) and firmware report 9", {0x07, 0x09},
             8, "v1 pen report", huion_v1),
      vendor("huion-v2", "UC-Logic/Huion", "UC-Logic/Huion/Gaomon v2 vendor report 8 after string 200 (hid-uclogic)",
             {0x08}, 8, "v2 report", huion_v2),
      vendor("tablet", "UC-Logic/Huion", "plain tablet report: X @2, Y @4, pressure @6, no tip bit", {}, 8,
             "tablet report", tablet),
      vendor("tablet-skip1", "UC-Logic/Huion", "plain tablet report after one leading byte", {}, 9, "tablet report",
             tablet_skip1),
      // XP-Pen (UGEE)
      vendor("xppen", "XP-Pen",
             "XP-Pen vendor report 2 after 02 b0 04 / 02 b0 02, and firmware report 7 (hid-uclogic ugee_v2)",
             {0x02, 0x07}, 8, "XP-Pen report", xppen),
      vendor("xppen-gen2", "XP-Pen", "XP-Pen second generation: pressure offset by 16384, 14th bit in byte 13",
             {0x02, 0x07}, 12, "XP-Pen Gen2 report", xppen_gen2),
      vendor("xppen-offset-pressure", "XP-Pen", "XP-Pen with pressure counting down from 8192", {0x02, 0x07}, 8,
             "XP-Pen report", xppen_offset_pressure),
      vendor("xppen-offset-aux", "XP-Pen", "XP-Pen whose pad report is marked by bit 5", {0x02, 0x07}, 8,
             "XP-Pen report", xppen_offset_aux),
      vendor("xencelabs", "Xencelabs", "Xencelabs pen report (XP-Pen layout, eraser bit 6, three buttons)", {0x02}, 10,
             "Xencelabs report", xencelabs),
      // KYE/Genius, Waltop
      vendor("kye", "KYE/Genius", "KYE/Genius DataFormat 2 report 0x10 and firmware report 9 (hid-kye)", {0x09, 0x10},
             8, "KYE pen report", kye),
      vendor("genius-v2", "KYE/Genius", "Genius second generation / Waltop tablet mode report 2", {0x02}, 8,
             "Genius V2 report", genius_v2),
      vendor("waltop", "Waltop", "Waltop default mode report 16 (hid-waltop) and tablet mode report 2", {0x10, 0x02}, 8,
             "Waltop report", waltop),
      // The smaller vendors
      vendor("veikk", "VEIKK", "VEIKK pen sub-report 0x41, 24-bit X/Y", {}, 11, "VEIKK report", veikk),
      vendor("veikk-tilt", "VEIKK", "VEIKK pen sub-report 0x41, 24-bit X/Y and tilt", {}, 13, "VEIKK report",
             veikk_tilt),
      vendor("veikk-v1", "VEIKK", "VEIKK V1 / A15 pen sub-report 0x41, 16-bit X/Y", {}, 9, "VEIKK report", veikk_v1),
      vendor("acepen", "Acepen", "Acepen pen sub-report 0x41 with tilt", {}, 9, "Acepen report", acepen),
      vendor("xenx", "XENX", "XENX pen report 1", {0x01}, 8, "XENX report", xenx),
      vendor("floogoo", "FlooGoo", "FlooGoo FMA report 1 with tilt in hundredths of a degree", {0x01}, 12,
             "FlooGoo report", floogoo),
      vendor("robotpen", "RobotPen", "RobotPen report, X @6, Y @8, pressure @10", {}, 12, "RobotPen report", robotpen),
      vendor("lifetec", "Lifetec", "Lifetec report 2, X @1, Y @3, pressure @6", {0x02}, 8, "Lifetec report", lifetec),
      vendor("viewsonic", "ViewSonic", "ViewSonic WoodPad report, X @1, Y @5, pressure @10, tilt", {}, 14,
             "WoodPad report", viewsonic),
  };
  return all;
}

std::string_view pad_controls(std::string_view protocol) {
  static const std::map<std::string_view, std::string_view> pads = {
      {"generic", "ExpressKeys, Home/arrow/centre keys and Button-page buttons among the Tablet Function Keys, then "
                  "Wacom's named keys (touch, control panel, keyboard, button config); a TouchRing (turned as "
                  "hid-wacom turns it; its status: the finger on it) or a Dial; one or two TouchStrips"},
      {"frame", "keyboard keys (button 256 + HID usage; modifiers are part of their key's chord; a direction key "
                "held under 30 ms is a step of dial 1), Button-page buttons, Wheel and AC Pan (dial steps), a "
                "roller's Gray code where the table names its two buttons"},
      {"wacom-intuos", "report 12 (Intuos4: ring, its button, keys), report 3 (Intuos5/Pro: ring, its button, "
                       "keys), report 12 of Intuos3 (its keys, two strips)"},
      {"wacom-intuos-v2", "report 0x11: 8 keys, the ring's centre (button 9), the ring of 72 (turned as hid-wacom "
                          "turns it)"},
      {"huion-v2", "report 8 0xe0: up to 16 buttons; 0xf0: the touch strip; 0xf1: dials 1 and 2, a step each way"},
      {"xppen", "report 2 0xf0: up to 20 buttons, dials 1 and 2 (0x01/0x02, 0x10/0x20)"},
      {"xppen-gen2", "report 2 0xf0: up to 20 buttons, dials 1 and 2"},
      {"xppen-offset-pressure", "report 2 0xf0: up to 20 buttons, dials 1 and 2"},
      {"xppen-offset-aux", "report 2 0xf0: up to 20 buttons, dials 1 and 2"},
      {"kye", "report 0x12: up to 8 buttons; the MousePen M508X's scroll wheel (dial steps)"},
      {"veikk", "sub-report 0x42: up to 8 buttons; 0x43: the swipes, as steps of dials 1 and 2"},
      {"veikk-tilt", "sub-report 0x42: up to 8 buttons; 0x43: the swipes, as steps of dials 1 and 2"},
      {"veikk-v1", "sub-report 0x42: up to 8 buttons; 0x43: the swipes, as steps of dials 1 and 2"},
  };
  auto it = pads.find(protocol);
  return it == pads.end() ? std::string_view{} : it->second;
}

const Protocol* find_protocol(std::string_view name) {
  if (name == "xppen-v2") name = "xppen";  // the name before the family had variants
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

namespace {

// The maxima given, over `r`, and where they came from.
PenRanges overridden(PenRanges r, const std::optional<std::int64_t>& x, const std::optional<std::int64_t>& y,
                     const std::optional<std::int64_t>& pressure) {
  if (x) r.x_max = *x;
  if (y) r.y_max = *y;
  if (pressure) r.pressure_max = *pressure;
  if (x || y || pressure) r.source = "device table";
  return r;
}

PenRanges nominal_ranges(const DeviceEntry* e, PenRanges r) {
  if (!e) return r;
  r = overridden(r, e->x_max, e->y_max, e->pressure_max);
  if (e->width_mm && e->height_mm) r.width_mm = e->width_mm, r.height_mm = e->height_mm;
  return r;
}

PenRanges quirk_ranges(const DeviceEntry* e, PenRanges r) {
  return e ? overridden(r, e->quirks.x_max, e->quirks.y_max, e->quirks.pressure_max) : r;
}

}  // namespace

PenRanges table_ranges(const DeviceEntry* e, PenRanges r) { return quirk_ranges(e, nominal_ranges(e, r)); }

bool VendorParser::is_pen_id(std::uint8_t id) const {
  return std::find(protocol_.report_ids.begin(), protocol_.report_ids.end(), id) != protocol_.report_ids.end();
}

ReportResult VendorParser::check(std::span<const std::uint8_t> d) const {
  if (d.empty()) return malformed("empty report");
  if (!protocol_.report_ids.empty() && !is_pen_id(d[0])) return other("not a pen report");
  if (d.size() < protocol_.min_length) return malformed(protocol_.short_reason.c_str());
  return kPen;
}

ReportResult VendorParser::done(std::span<const std::uint8_t> d, const PenFrame& f, PenFrame& out) const {
  out = f;
  for (const ReportScale& s : quirks_.report_scale)
    if (!d.empty() && d[0] == s.report_id) out.x_scale = s.x_max, out.y_scale = s.y_max;
  return kPen;
}

}  // namespace parsers

std::unique_ptr<PenParser> make_table_pen_parser(const DeviceEntry* entry) {
  if (!entry || entry->quirks.pen_descriptor.empty()) return nullptr;
  auto desc = parse_descriptor(entry->quirks.pen_descriptor);
  return desc ? parsers::make_generic_from_table(std::move(*desc), entry) : nullptr;
}

std::unique_ptr<PenParser> make_frame_parser(const DeviceEntry* entry, std::span<const std::uint8_t> descriptor,
                                             bool has_descriptor, int interface) {
  if (has_descriptor)
    if (auto desc = parse_descriptor(descriptor))
      if (auto p = parsers::make_frame(std::move(*desc), entry)) return p;
  if (!entry || entry->quirks.frame_descriptor.empty()) return nullptr;
  if (entry->quirks.frame_interface >= 0 && interface >= 0 && interface != entry->quirks.frame_interface) return nullptr;
  auto desc = parse_descriptor(entry->quirks.frame_descriptor);
  return desc ? parsers::make_frame(std::move(*desc), entry) : nullptr;
}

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
  if (protocol.empty() && entry && entry->quirks.prefer_protocol)  // the descriptor lies; the family's layout does not
    protocol = !entry->vendor_protocol.empty() ? entry->vendor_protocol : entry->protocol;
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
    return p->make(*p, parsers::table_ranges(entry, PenRanges{}), entry ? entry->quirks : Quirks{});
  if (protocol.empty())
    why = entry ? "the report descriptor has no pen report and the device table names no vendor protocol"
                : "no pen report in the descriptor and the device is not in the device table";
  else
    why = fmt::format("unknown protocol \"{}\"", protocol);
  return nullptr;
}

PenRanges resolve_ranges(const PenRanges& native, const DeviceEntry* entry, const std::optional<PenRanges>& param_string,
                         std::string_view parser_protocol) {
  // The table's nominal ranges over what the descriptor declares, the tablet's own
  // parameter string over both (it is what this very device says), and the table's
  // quirks — measured firmware lies — over everything. An entry of a vendor protocol
  // gives the vendor mode's maxima (the Artist Pro 16 Gen2's 68920 x 43078): a tablet
  // read by its descriptor in firmware mode keeps the descriptor's (32767), and only the
  // entry's size in millimetres.
  const bool vendor_maxima = entry && parser_protocol == "generic" && entry->protocol != "generic";
  PenRanges r = native;
  if (vendor_maxima) {
    if (entry->width_mm && entry->height_mm) r.width_mm = entry->width_mm, r.height_mm = entry->height_mm;
  } else {
    r = parsers::nominal_ranges(entry, native);
  }
  if (param_string) {
    r.x_min = r.y_min = 0;
    r.x_max = param_string->x_max, r.y_max = param_string->y_max;
    r.pressure_max = param_string->pressure_max;
    if (param_string->width_mm) r.width_mm = param_string->width_mm, r.height_mm = param_string->height_mm;
    r.source = param_string->source;
  }
  return parsers::quirk_ranges(entry, r);
}

}  // namespace sketch::hid
