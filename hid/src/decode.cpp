#include "hid/decode.hpp"

#include "hid/libwacom.hpp"
#include "sketch/errors.hpp"
#include "sketch/session.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace sketch::hid {

namespace {

// The parameter string the device table names, if the device gave it (live: read at init;
// traces: "#   S C8: 13 03 70 C6 ..." comment lines written by sketchd --record and by the
// DIGImend conversions).
std::optional<PenRanges> param_ranges(const DeviceDescription& d, const DeviceEntry* entry) {
  if (!entry || entry->param_string == ParamString::none) return std::nullopt;
  auto it = d.strings.find(string_index(entry->param_string));
  if (it == d.strings.end()) return std::nullopt;
  return parse_param_string(entry->param_string, it->second);
}

std::string id_list(const std::vector<std::uint8_t>& ids) {
  std::string s;
  for (std::uint8_t id : ids) s += fmt::format("{}{}", s.empty() ? "" : ", ", id);
  return s;
}

InterfaceVerdict yes(std::string why) {
  InterfaceVerdict v;
  v.pen = true, v.why = std::move(why);
  return v;
}
InterfaceVerdict no(std::string why) {
  InterfaceVerdict v;
  v.why = std::move(why);
  return v;
}

}  // namespace

namespace {

InterfaceVerdict pen_verdict(const DeviceDescription& d, const DeviceEntry* entry);

}  // namespace

InterfaceVerdict pen_interface(const DeviceDescription& d, const DeviceEntry* entry) {
  InterfaceVerdict v = pen_verdict(d, entry);
  if (!v.pen && entry && make_frame_parser(entry, d.descriptor, d.has_descriptor, d.interface)) {
    v.pad = true;
    v.why += "; its pad's keys, buttons or wheel as the firmware emulates them: read as the pad";
  }
  return v;
}

namespace {

InterfaceVerdict pen_verdict(const DeviceDescription& d, const DeviceEntry* entry) {
  const Protocol* vendor = nullptr;
  if (entry) {
    const std::string& name = !entry->vendor_protocol.empty() ? entry->vendor_protocol : entry->protocol;
    if (name != "generic") vendor = find_protocol(name);
  }
  if (!d.has_descriptor) {
    if (vendor) return yes(fmt::format("no report descriptor: the table's {} layout", vendor->name));
    return no("no report descriptor, and the device table names no protocol for it");
  }
  auto desc = parse_descriptor(d.descriptor);
  if (!desc) return no(fmt::format("report descriptor: byte {}: {}", desc.error().position, desc.error().reason));
  std::vector<std::uint8_t> pen_ids;
  for (const PenFields& f : find_pen_reports(*desc))
    if (!f.is_touch) pen_ids.push_back(f.report_id);
  std::vector<std::uint8_t> declared;
  if (vendor)
    for (const ReportInfo& r : desc->reports)
      if (r.type == ReportType::input &&
          std::find(vendor->report_ids.begin(), vendor->report_ids.end(), r.id) != vendor->report_ids.end())
        declared.push_back(r.id);
  if (!pen_ids.empty()) {
    InterfaceVerdict v =
        yes(fmt::format("declares digitizer pen report{} {}", pen_ids.size() > 1 ? "s" : "", id_list(pen_ids)));
    if (vendor && entry->quirks.prefer_protocol && desc->uses_report_ids && declared.empty() &&
        !vendor->report_ids.empty())
      v.caveat = fmt::format("the descriptor declares none of the {} layout's reports ({}): the kernel drops them "
                             "unless the vendor's driver (hid-uclogic, hid-kye) fixes the descriptor",
                             vendor->name, id_list(vendor->report_ids));
    return v;
  }
  // A pen the table describes (Quirks::pen_descriptor: what the kernel's vendor driver
  // substitutes for a descriptor that hides it) whose report this descriptor declares.
  if (entry && !entry->quirks.pen_descriptor.empty())
    if (auto pd = parse_descriptor(entry->quirks.pen_descriptor)) {
      std::vector<std::uint8_t> ids;
      for (const PenFields& f : find_pen_reports(*pd))
        for (const ReportInfo& r : desc->reports)
          if (r.type == ReportType::input && r.id == f.report_id) ids.push_back(f.report_id);
      if (!ids.empty())
        return yes(fmt::format("declares report{} {}, the pen's by the device table's descriptor", ids.size() > 1 ? "s" : "",
                               id_list(ids)));
    }
  if (entry && entry->interface >= 0) {
    if (d.interface == entry->interface)
      return yes(fmt::format("interface {}, the pen's in the device table", d.interface));
    return no(fmt::format("interface {}; the device table has the pen on interface {}", d.interface, entry->interface));
  }
  if (!vendor)
    return no(entry ? "declares no pen report, and the device table names no vendor protocol"
                    : "declares no pen report (a keyboard, mouse or pad interface)");
  if (!declared.empty())
    return yes(fmt::format("declares report{} {} of the {} layout", declared.size() > 1 ? "s" : "", id_list(declared),
                           vendor->name));
  // A vendor-defined application collection: the interface the vendor reports arrive on
  // (their descriptor describes them as opaque bytes, or not at all).
  for (const Field& f : desc->fields)
    if (f.type == ReportType::input && (f.application >> 16) >= 0xff00)
      return yes(fmt::format("a vendor-defined interface (usage page {:04x}): the {} layout", f.application >> 16,
                           vendor->name));
  return no(fmt::format("declares none of the {} layout's reports ({}) and no pen report", vendor->name,
                        vendor->report_ids.empty() ? "any" : id_list(vendor->report_ids)));
}

}  // namespace

std::unique_ptr<DeviceDecoder> DeviceDecoder::create(const DeviceDescription& device, int device_id,
                                                     const DecodeOptions& o, std::string& why) {
  const std::uint16_t vid = o.vendor_id.value_or(static_cast<std::uint16_t>(device.vendor_id.value_or(0)));
  const std::uint16_t pid = o.product_id.value_or(static_cast<std::uint16_t>(device.product_id.value_or(0)));
  const bool have_ids = o.vendor_id || device.vendor_id;
  const DeviceMatch match = have_ids ? match_device(vid, pid, device) : DeviceMatch{};
  const DeviceEntry* entry = match.entry;
  if (!device.has_descriptor && o.protocol.empty() && !entry) {
    why = !have_ids ? "no report descriptor and no device ids (I: line): give --device VID:PID or --protocol NAME"
          : match.candidates > 0
              ? fmt::format("no report descriptor, and {:04x}:{:04x} is in the device table only as {} models told apart "
                            "by their USB strings, which this device or capture does not give: give --protocol NAME "
                            "(sketch devices lists the models and their protocols)",
                            vid, pid, match.candidates)
              : fmt::format("no report descriptor, and {:04x}:{:04x} is not in the device table: give --protocol "
                            "NAME (sketch devices lists the protocols)",
                            vid, pid);
    return nullptr;
  }
  auto parser = o.protocol == "frame" ? nullptr
                                      : make_pen_parser(entry, device.descriptor, device.has_descriptor, o.protocol, why);
  // The pad's emulated controls: beside the pen on the same interface, or the interface's
  // whole purpose (a tablet's keyboard or button interface).
  auto frame = make_frame_parser(entry, device.descriptor, device.has_descriptor, device.interface);
  // An interface that is not the pen's (a tablet's keyboard interface, which a vendor
  // protocol would otherwise take for opaque vendor reports) with pad controls: the pad.
  if (parser && frame && o.protocol.empty() && !pen_verdict(device, entry).pen) parser.reset();
  // The pen's reports on an interface whose descriptor does not declare them (a capture
  // that came with another interface's descriptor): read by the family's own layout.
  bool table_pen = false;
  if (!parser && o.protocol.empty() && (parser = make_table_pen_parser(entry))) table_pen = true;
  if (!parser) {
    const bool pad_only = frame && (o.protocol == "frame" || entry || o.pads_of_unknown_tablets);
    if (!pad_only) {
      if (o.protocol == "frame") why = "the report descriptor describes no keys, buttons or wheel";
      return nullptr;
    }
    parser = std::move(frame);
  }

  // A v2 parameter string (200) describes vendor-mode coordinates only; a v1 string
  // (100) describes the firmware-mode report as well (Huion 580, XP-Pen Deco 01).
  std::optional<PenRanges> params = param_ranges(device, entry);
  const bool vendor_mode = std::string(parser->protocol()) != "generic";
  if (params && !vendor_mode && entry->param_string == ParamString::uclogic_v2) params.reset();
  PenRanges ranges = resolve_ranges(parser->native_ranges(), entry, params, parser->protocol());
  if (table_pen) {
    // The table's layout: the model's ranges where the entry is one model's (its maxima),
    // else — a shared id's family layout — the tablet's v1 string where it has one (it
    // describes the firmware-mode report), else estimated from what it sends.
    if (!(entry->x_max && entry->y_max)) {
      ranges = PenRanges{};
      if (auto it = device.strings.find(string_index(ParamString::uclogic_v1)); it != device.strings.end())
        if (auto v1 = parse_param_string(ParamString::uclogic_v1, it->second)) ranges = *v1;
      if (entry->width_mm && entry->height_mm && !ranges.width_mm)
        ranges.width_mm = entry->width_mm, ranges.height_mm = entry->height_mm;
    }
  }

  auto dec = std::unique_ptr<DeviceDecoder>(new DeviceDecoder);
  dec->info_.id = device_id;
  dec->info_.vendor_id = vid;
  dec->info_.product_id = pid;
  dec->info_.name = entry ? entry->name : (device.name.empty() ? "unknown tablet" : device.name);
  if (entry) {
    dec->info_.pen_buttons = entry->pen_buttons;
    dec->info_.pad_buttons = entry->aux_buttons;
    dec->info_.pad_wheels = entry->wheels;
    dec->info_.pad_strips = entry->strips;
  }
  if (o.use_libwacom && vid) {
    if (auto lw = libwacom_lookup(vid, pid)) {
      if (!entry && !lw->name.empty()) dec->info_.name = lw->name;
      if (!ranges.width_mm && lw->width_mm > 0) ranges.width_mm = lw->width_mm, ranges.height_mm = lw->height_mm;
      // The pad as libwacom knows it, where the table did not say.
      if (!dec->info_.pad_buttons) dec->info_.pad_buttons = lw->buttons;
      if (!dec->info_.pad_wheels) dec->info_.pad_wheels = lw->rings;
      if (!dec->info_.pad_strips) dec->info_.pad_strips = lw->strips;
    }
  }
  // Where no range is known, the one rule decode, replay and live share: the extent of
  // the values received so far, widened as it grows (StrokeSegmenter), and said so.
  if (!ranges.known()) {
    ranges.source = "estimated from the values received so far (no range known)";
    dec->info_.ranges_estimated = true;
  }
  dec->info_.width_mm = ranges.width_mm;
  dec->info_.height_mm = ranges.height_mm;
  dec->info_.max_pressure = static_cast<int>(ranges.pressure_max);
  dec->info_.x_max = ranges.x_max, dec->info_.y_max = ranges.y_max;
  dec->info_.protocol = parser->protocol();
  dec->match_why_ = entry ? fmt::format("{} ({}): {}", entry->name, entry->source, match.why)
                          : "not in the device table";
  dec->parser_ = std::move(parser);
  dec->frame_ = std::move(frame);
  dec->segmenter_ = std::make_unique<StrokeSegmenter>(device_id, ranges);
  dec->pad_.set_device(device_id);
  if (o.settings) dec->set_settings(*o.settings);
  return dec;
}

Decoded decode_trace(const Trace& trace, const DecodeOptions& o) {
  Decoded out;
  int next_id = 1;
  std::vector<std::vector<TabletEvent>> per_device;
  for (const TraceDevice& d : trace.devices) {
    DeviceSummary sum;
    sum.reports = d.events.size();
    std::string why;
    auto dec = DeviceDecoder::create(d, next_id, o, why);
    if (!dec) {
      sum.error = why;
      sum.info.id = next_id++;
      sum.info.name = d.name;
      out.devices.push_back(sum);
      per_device.emplace_back();
      continue;
    }
    ++next_id;
    std::vector<TabletEvent> events;
    events.reserve(d.events.size() + 16);
    for (const TraceEvent& e : d.events) {
      ReportResult r = dec->feed(d.data(e), e.t_us, events);
      if (r.kind == ReportKind::pen) {
        ++sum.pen_reports;
      } else if (r.kind == ReportKind::pad) {
        ++sum.pad_reports;
      } else {
        (r.kind == ReportKind::other ? sum.other_reports : sum.malformed_reports)++;
        ++sum.not_parsed[r.reason];
      }
    }
    dec->finish(d.events.empty() ? 0 : d.events.back().t_us, StrokeEndReason::end_of_input, events);
    sum.info = dec->info();
    sum.protocol = dec->protocol();
    sum.ranges_source = dec->ranges().source;
    sum.family = dec->family();
    sum.match = dec->match_why();
    sum.stats = dec->stats();
    sum.pad_events = dec->pad_events();
    out.devices.push_back(sum);
    per_device.push_back(std::move(events));
  }
  // Merge devices by time (stable within a device), then number the samples.
  std::size_t total = 0;
  for (const auto& v : per_device) total += v.size();
  out.events.reserve(total);
  for (auto& v : per_device) out.events.insert(out.events.end(), v.begin(), v.end());
  if (per_device.size() > 1)
    std::stable_sort(out.events.begin(), out.events.end(),
                     [](const TabletEvent& a, const TabletEvent& b) { return time_of(a) < time_of(b); });
  std::uint64_t seq = 0;
  for (auto& e : out.events)
    if (auto* s = std::get_if<Sample>(&e)) s->seq = ++seq;
  return out;
}

std::string_view DeviceDecoder::family() const {
  const Protocol* p = find_protocol(parser_->protocol());
  return p ? p->family : std::string_view("unknown");
}

void write_session_jsonl(std::ostream& out, const Decoded& d) {
  out << session_header_json() << '\n';
  for (const auto& dev : d.devices)
    if (dev.error.empty()) out << record_json(dev.info) << '\n';
  for (const auto& e : d.events) {
    if (std::holds_alternative<Proximity>(e)) continue;  // no session record: hover samples show it
    out << record_json(to_event(e)) << '\n';
  }
}

std::string summary_text(const Decoded& d) {
  std::ostringstream s;
  for (const auto& dev : d.devices) {
    if (!dev.error.empty()) {
      s << fmt::format("device {} ({}): {} reports, not decoded: {}\n", dev.info.id, dev.info.name,
                       dev.reports, dev.error);
      continue;
    }
    if (dev.protocol == "frame")  // the pad alone: no pen, no ranges
      s << fmt::format("device {} ({}, {:04x}:{:04x}, the pad's emulated controls): {} reports", dev.info.id,
                       dev.info.name, dev.info.vendor_id, dev.info.product_id, dev.reports);
    else
      s << fmt::format("device {} ({}, {:04x}:{:04x}, {} {}): {} reports, {} samples, {} strokes; ranges from {}",
                       dev.info.id, dev.info.name, dev.info.vendor_id, dev.info.product_id, dev.family, dev.protocol,
                       dev.reports, dev.stats.samples, dev.stats.strokes, dev.ranges_source);
    if (dev.pad_reports)
      s << fmt::format("; {} pad reports, {} pad events", dev.pad_reports, dev.pad_events);
    if (dev.stats.clamped) s << fmt::format("; {} values clamped to range", dev.stats.clamped);
    if (dev.stats.timestamp_restarts)
      s << fmt::format("; timestamps restarted {} times (made monotonic)", dev.stats.timestamp_restarts);
    if (!dev.not_parsed.empty()) {
      s << fmt::format("; {} reports not parsed:", dev.other_reports + dev.malformed_reports);
      bool first = true;
      for (const auto& [why, n] : dev.not_parsed) {
        s << (first ? " " : ", ") << n << " " << why;
        first = false;
      }
    }
    s << '\n';
  }
  return s.str();
}

Session read_drawing_file(const std::string& path) {
  if (path.size() > 6 && path.compare(path.size() - 6, 6, ".jsonl") == 0) return read_session_file(path);
  TraceReadOptions ro;
  ro.allow_missing_descriptor = true;
  auto trace = read_trace_file(path, ro);
  if (!trace) throw InputError(path, trace.error().position, trace.error().reason);
  const Decoded d = decode_trace(*trace);
  bool any = false;
  for (const auto& dev : d.devices) any = any || dev.error.empty();
  if (!any)
    throw std::runtime_error(fmt::format("{}: nothing decoded: {}", path, d.devices.empty() ? "no device" : d.devices[0].error));
  std::stringstream s;
  write_session_jsonl(s, d);
  return read_session(s, path);
}

}  // namespace sketch::hid
