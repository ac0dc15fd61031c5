// A device's reports → the vocabulary's events (sketch/events.hpp). The same decoder runs
// in `sketch decode` (a whole trace), `sketchd --replay` and a live device.
#pragma once

#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hid/device.hpp"
#include "hid/parser.hpp"
#include "hid/settings.hpp"
#include "hid/strokes.hpp"
#include "hid/trace.hpp"
#include "sketch/events.hpp"
#include "sketch/session.hpp"

namespace sketch::hid {

struct DecodeOptions {
  std::string protocol;                    // force a protocol (traces without a descriptor)
  std::optional<std::uint16_t> vendor_id;  // override or supply the ids
  std::optional<std::uint16_t> product_id;
  bool use_libwacom = true;
  std::optional<PenSettings> settings;  // the user's settings for every device (default: PenSettings{})
  // An interface with no pen but pad controls (keys, buttons, a wheel) is decoded as the
  // pad when its tablet is in the device table — and, with this, whatever its ids (a
  // trace is of a tablet: decode reads every interface it recorded).
  bool pads_of_unknown_tablets = true;
};

// Whether one interface (one hidraw node) of a device carries the pen, decided before any
// report arrives: a tablet exposes several nodes (pen, pad keys as a keyboard, a mouse
// mode), and only the pen's is opened. `entry` is the table entry the device matched.
struct InterfaceVerdict {
  bool pen = false;
  // Not the pen, but the pad of a tablet in the table: its keys, buttons or wheel as the
  // firmware emulates them (a keyboard or button interface). Opened for its pad events.
  bool pad = false;
  std::string why;  // "declares digitizer pen report 7", "declares no pen report (...)"
  // Set when the node is the pen but a kernel without the vendor's driver will not hand
  // its reports on: the descriptor declares none of the report IDs the table's layout
  // reads, and the kernel drops reports of undeclared IDs before hidraw.
  std::string caveat;
};
InterfaceVerdict pen_interface(const DeviceDescription& device, const DeviceEntry* entry);

// One device, ready to turn its reports into events.
class DeviceDecoder {
 public:
  // Returns nullptr with `why` when no parser fits the device.
  static std::unique_ptr<DeviceDecoder> create(const DeviceDescription& device, int device_id,
                                               const DecodeOptions& options, std::string& why);

  // One report read at t_us → events appended to `out`.
  ReportResult feed(std::span<const std::uint8_t> report, std::int64_t t_us, std::vector<TabletEvent>& out) {
    PenFrame frame;
    ReportResult r = parser_->parse(report, frame);
    if (r.kind == ReportKind::pen) {
      segmenter_->feed(frame, t_us, out);
    } else if (r.kind == ReportKind::pad) {
      pad_.feed(parser_->pad_frame(), segmenter_->monotonic(t_us), out);
    } else if (frame_ && r.kind == ReportKind::other) {
      // Not the pen's: the pad's emulated controls, on the same interface (XP-Pen's
      // keyboard report beside its pen report).
      const ReportResult f = frame_->parse(report, frame);
      if (f.kind == ReportKind::pad) pad_.feed(frame_->pad_frame(), segmenter_->monotonic(t_us), out);
      if (f.kind != ReportKind::other) return f;
    }
    return r;
  }
  void finish(std::int64_t t_us, StrokeEndReason why, std::vector<TabletEvent>& out) {
    segmenter_->finish(t_us, why, out);
  }

  const DeviceInfo& info() const { return info_; }
  const PenRanges& ranges() const { return segmenter_->ranges(); }
  const char* protocol() const { return parser_->protocol(); }
  std::string_view family() const;
  // Which table entry the device matched and why (or that it is not in the table).
  const std::string& match_why() const { return match_why_; }
  const SegmenterStats& stats() const { return segmenter_->stats(); }
  // The user's settings for this tablet (hid/settings.hpp), from the next report on; the
  // monitor a pen display maps to goes into the device record.
  void set_settings(const PenSettings& s) {
    segmenter_->set_settings(s);
    info_.monitor = s.monitor;
  }
  const PenSettings& settings() const { return segmenter_->settings(); }
  std::size_t pad_events() const { return pad_.events(); }

 private:
  std::unique_ptr<PenParser> parser_;
  std::unique_ptr<PenParser> frame_;  // the pad's emulated controls beside the pen (or none)
  std::unique_ptr<StrokeSegmenter> segmenter_;
  PadTracker pad_{0};
  DeviceInfo info_;
  std::string match_why_;
};

struct DeviceSummary {
  DeviceInfo info;
  std::string protocol, family, ranges_source, match;
  std::size_t reports = 0, pen_reports = 0, pad_reports = 0, pad_events = 0, other_reports = 0, malformed_reports = 0;
  std::map<std::string, std::size_t> not_parsed;  // reason → count (other and malformed)
  SegmenterStats stats;
  std::string error;  // set when the device could not be decoded at all
};

struct Decoded {
  std::vector<DeviceSummary> devices;
  // Events of all devices in time order; samples carry their stream seq (1, 2, ...).
  std::vector<TabletEvent> events;
};

Decoded decode_trace(const Trace& trace, const DecodeOptions& options = {});

// Session-format JSON Lines of a decoded trace: header, device records, then stroke and
// sample records in time order (hover samples have "stroke": null).
void write_session_jsonl(std::ostream& out, const Decoded& decoded);

// One line per device: reports, samples, strokes, and what could not be parsed and why.
std::string summary_text(const Decoded& decoded);

// A drawing from a file: a session (.jsonl) as it is, or a hid-recorder trace decoded into
// one (every decodable device). Throws InputError for a file that does not read, and
// std::runtime_error "PATH: nothing decoded: WHY" for a trace without a decodable device.
Session read_drawing_file(const std::string& path);

}  // namespace sketch::hid
