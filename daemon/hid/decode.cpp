#include "hid/decode.hpp"

#include <fmt/format.h>
extern "C" {  // libwacom.h has no C++ guards
#include <libwacom/libwacom.h>
}

#include <algorithm>
#include <cctype>
#include <mutex>
#include <ostream>
#include <sstream>

namespace sketch::hid {

std::optional<LibwacomInfo> libwacom_lookup(std::uint16_t vid, std::uint16_t pid) {
  // The database is loaded once (it reads a few hundred files).
  static std::mutex mu;
  static WacomDeviceDatabase* db = nullptr;
  static bool tried = false;
  std::lock_guard<std::mutex> lock(mu);
  if (!tried) {
    tried = true;
    db = libwacom_database_new();
  }
  if (!db) return std::nullopt;
  WacomError* err = libwacom_error_new();
  WacomDevice* dev = libwacom_new_from_usbid(db, vid, pid, err);
  libwacom_error_free(&err);
  if (!dev) return std::nullopt;
  LibwacomInfo info;
  if (const char* n = libwacom_get_name(dev)) info.name = n;
  info.width_mm = libwacom_get_width(dev) * 25.4;  // libwacom sizes are in inches
  info.height_mm = libwacom_get_height(dev) * 25.4;
  libwacom_destroy(dev);
  return info;
}

namespace {

// Parameter strings recorded with a trace: "#   S C8: 13 03 70 C6 ..." comment lines
// (written by sketchd --record and by the DIGImend conversions) are kept by the reader
// in TraceDevice::strings.
std::optional<PenRanges> param_ranges(const TraceDevice& d, const DeviceEntry* entry) {
  if (!entry || entry->param_string == 0) return std::nullopt;
  auto it = d.strings.find(entry->param_string);
  if (it == d.strings.end()) return std::nullopt;
  return entry->param_string == 200 ? parse_uclogic_v2_params(it->second)
                                    : parse_uclogic_v1_params(it->second);
}

}  // namespace

std::unique_ptr<DeviceDecoder> DeviceDecoder::create(const TraceDevice& device, int device_id,
                                                     const DecodeOptions& o, std::string& why) {
  const std::uint16_t vid = o.vendor_id.value_or(static_cast<std::uint16_t>(device.vendor_id.value_or(0)));
  const std::uint16_t pid = o.product_id.value_or(static_cast<std::uint16_t>(device.product_id.value_or(0)));
  const DeviceEntry* entry = find_device(vid, pid);
  auto parser = make_pen_parser(entry, device.descriptor, device.has_descriptor, o.protocol, why);
  if (!parser) return nullptr;

  // Vendor-mode Huion devices may also carry the v2 string (200) when the entry's
  // primary string is v1, so try both.
  // A v2 parameter string (200) describes vendor-mode coordinates only; a v1 string
  // (100) describes the firmware-mode report as well (Huion 580, XP-Pen Deco 01).
  std::optional<PenRanges> params = param_ranges(device, entry);
  const bool vendor_mode = std::string(parser->protocol()) != "generic";
  if (params && !vendor_mode && entry->param_string == 200) params.reset();
  PenRanges ranges = resolve_ranges(parser->native_ranges(), entry, params);

  auto dec = std::unique_ptr<DeviceDecoder>(new DeviceDecoder);
  dec->info_.id = device_id;
  dec->info_.vendor_id = vid;
  dec->info_.product_id = pid;
  dec->info_.name = entry ? entry->name : (device.name.empty() ? "unknown tablet" : device.name);
  if (o.use_libwacom && vid) {
    if (auto lw = libwacom_lookup(vid, pid)) {
      if (!entry && !lw->name.empty()) dec->info_.name = lw->name;
      if (!ranges.width_mm && lw->width_mm > 0) ranges.width_mm = lw->width_mm, ranges.height_mm = lw->height_mm;
    }
  }
  dec->info_.width_mm = ranges.width_mm;
  dec->info_.height_mm = ranges.height_mm;
  dec->info_.max_pressure = static_cast<int>(ranges.pressure_max);
  dec->parser_ = std::move(parser);
  dec->segmenter_ = std::make_unique<StrokeSegmenter>(device_id, ranges);
  return dec;
}

namespace {

// Without known ranges (a vendor-mode capture with no parameter string and no table
// entry), normalize by the extent the trace itself reaches, and say so.
void observe_ranges(const TraceDevice& d, PenParser& parser, PenRanges& r) {
  PenFrame f;
  std::int64_t xm = 0, ym = 0, pm = 0;
  for (const auto& e : d.events) {
    if (parser.parse(d.data(e), f).kind != ReportKind::pen || !f.in_range) continue;
    xm = std::max(xm, f.x), ym = std::max(ym, f.y), pm = std::max(pm, f.pressure);
  }
  if (r.x_max <= r.x_min) r.x_max = std::max<std::int64_t>(xm, 1);
  if (r.y_max <= r.y_min) r.y_max = std::max<std::int64_t>(ym, 1);
  if (r.pressure_max <= 0) r.pressure_max = std::max<std::int64_t>(pm, 1);
  r.source = "observed extent of this trace (no range known)";
}

}  // namespace

Decoded decode_trace(const Trace& trace, const DecodeOptions& o) {
  Decoded out;
  int next_id = 1;
  std::vector<std::vector<PenEvent>> per_device;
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
    if (!dec->ranges().known()) {
      // Rebuild with observed ranges (a fresh parser: parsers keep protocol state).
      std::string ignored;
      const DeviceEntry* entry = find_device(dec->info().vendor_id, dec->info().product_id);
      auto probe = make_pen_parser(entry, d.descriptor, d.has_descriptor, o.protocol, ignored);
      PenRanges r = dec->ranges();
      if (probe) observe_ranges(d, *probe, r);
      dec->set_ranges(r);
    }
    ++next_id;
    std::vector<PenEvent> events;
    events.reserve(d.events.size() + 16);
    for (const TraceEvent& e : d.events) {
      ReportResult r = dec->feed(d.data(e), e.t_us, events);
      if (r.kind == ReportKind::pen) {
        ++sum.pen_reports;
      } else {
        (r.kind == ReportKind::other ? sum.other_reports : sum.malformed_reports)++;
        ++sum.not_parsed[r.reason];
      }
    }
    dec->finish(d.events.empty() ? 0 : d.events.back().t_us, StrokeEndReason::end_of_input, events);
    sum.info = dec->info();
    sum.protocol = dec->protocol();
    sum.ranges_source = dec->ranges().source;
    sum.stats = dec->stats();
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
                     [](const PenEvent& a, const PenEvent& b) { return a.t_us < b.t_us; });
  std::uint64_t seq = 0;
  for (auto& e : out.events)
    if (e.type == PenEvent::Type::sample) e.sample.seq = ++seq;
  return out;
}

void write_session_jsonl(std::ostream& out, const Decoded& d) {
  out << sketch::session_header_json() << '\n';
  for (const auto& dev : d.devices)
    if (dev.error.empty()) out << sketch::device_json(dev.info) << '\n';
  for (const auto& e : d.events) {
    switch (e.type) {
      case PenEvent::Type::sample: out << sketch::sample_json(e.sample) << '\n'; break;
      case PenEvent::Type::stroke_begin:
        out << sketch::stroke_begin_json(e.device, e.stroke, e.t_us) << '\n';
        break;
      case PenEvent::Type::stroke_end:
        out << sketch::stroke_end_json(e.device, e.stroke, e.t_us) << '\n';
        break;
      default: break;  // proximity has no session record: hover samples show it
    }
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
    s << fmt::format("device {} ({}, {:04x}:{:04x}, {}): {} reports, {} samples, {} strokes; ranges from {}",
                     dev.info.id, dev.info.name, dev.info.vendor_id, dev.info.product_id, dev.protocol,
                     dev.reports, dev.stats.samples, dev.stats.strokes, dev.ranges_source);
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

}  // namespace sketch::hid
