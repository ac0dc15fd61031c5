// Pen reports → pen frames: one parser per protocol family (hid/src/parsers/<family>.cpp),
// found by name in one registry, chosen from the device table.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hid/descriptor.hpp"
#include "hid/device_table.hpp"
#include "sketch/events.hpp"

namespace sketch::hid {

// What one report said about the pen, in device units.
struct PenFrame {
  bool in_range = false;  // in proximity (hovering or touching)
  bool tip = false;       // tip switch (or pressure above threshold where there is none)
  bool has_tip_bit = true;
  bool barrel = false, barrel2 = false, barrel3 = false;
  bool eraser = false;    // the eraser end (Eraser or Invert)
  std::int64_t x = 0, y = 0, pressure = 0;
  // When not 0, x and y are in a full scale of their own (a firmware mode that normalizes
  // to 0..32767), not in the device's ranges.
  std::int64_t x_scale = 0, y_scale = 0;
  double tilt_x_deg = 0, tilt_y_deg = 0;
  // The tool's identity where the tablet reports it (Wacom: the pen's serial number and
  // tool id, 0 when not reported) and its hover distance (device units, 0 nearest, up to
  // distance_max; −1 when not reported).
  std::uint64_t serial = 0;
  std::uint32_t tool_type = 0;
  std::int32_t distance = -1, distance_max = 0;
};

// What one pad report said: the state of the express keys, a touch strip's or ring's
// position, a dial's turn. Device units; the decoder turns changes into PadEvents.
struct PadFrame {
  bool has_buttons = false;
  std::uint32_t buttons = 0;  // bit k: button k (0-based) is down
  int strip = -1;             // which strip or ring reported (-1: none in this report)
  PadControl strip_kind = PadControl::strip;
  std::int32_t strip_value = -1;  // its position, −1 when the finger left
  std::int32_t strip_max = 0;     // 0: not known
  int strip2 = -1;                // a second strip of the same kind and range in the same report
  std::int32_t strip2_value = -1;
  int dial = -1;                  // which dial turned (-1: none)
  std::int32_t dial_steps = 0;    // detents, + clockwise
  int dial2 = -1;                 // a second dial that turned in the same report
  std::int32_t dial2_steps = 0;
  // Controls the firmware sends as keys (its keyboard interface, or a key bitmap): the
  // HID keyboard usages (page 0x07: 0x04 'a' … 0xE7 right GUI, modifiers included) held
  // down in this report. Each key is a pad button numbered kKeyButtons + its usage, the
  // same whatever other keys the tablet has, so a binding stays put.
  bool has_keys = false;
  std::uint8_t key_count = 0;
  std::array<std::uint16_t, 16> keys{};
};

// The first pad-button number of controls sent as keys (PadFrame::keys).
constexpr int kKeyButtons = 256;

enum class ReportKind {
  pen,       // a pen frame was produced
  pad,       // a pad frame was produced (PenParser::pad_frame)
  other,     // a report of this device that is neither (mouse mode, an unknown sub-report, ...)
  malformed  // a pen report that cannot be right (too short, garbage); see reason
};

struct ReportResult {
  ReportKind kind = ReportKind::other;
  const char* reason = "";  // static string: why a report was not a pen frame
};

struct PenRanges {
  std::int64_t x_min = 0, x_max = 0, y_min = 0, y_max = 0, pressure_max = 0;
  std::optional<double> width_mm, height_mm;
  std::string source;  // where the ranges came from: "device table", "parameter string", ...
  bool known() const { return x_max > x_min && y_max > y_min && pressure_max > 0; }
};

class PenParser {
 public:
  virtual ~PenParser() = default;
  // `report` includes the report ID byte when the protocol uses report IDs.
  virtual ReportResult parse(std::span<const std::uint8_t> report, PenFrame& out) = 0;
  virtual const char* protocol() const = 0;
  // Ranges as far as the protocol/descriptor knows them (may be unknown).
  virtual PenRanges native_ranges() const = 0;
  // The pad frame of the last report parse() returned ReportKind::pad for.
  const PadFrame& pad_frame() const { return pad_; }

 protected:
  PadFrame pad_;
};

// One protocol of the registry: its name (as --protocol and the device table spell it),
// what it is, the pen report's IDs and shortest length, and how to make its parser.
struct Protocol {
  std::string_view name;
  std::string_view family;             // "Wacom", "UC-Logic/Huion", "XP-Pen", "KYE/Genius", ...
  std::string_view summary;            // one line, for --help and docs/devices.md
  std::vector<std::uint8_t> report_ids;  // the pen reports' IDs (empty: from the descriptor)
  std::size_t min_length = 0;            // shortest pen report, ID byte included
  std::string short_reason;              // "... shorter than N bytes"
  // Vendor protocols: a parser for reports in device units of `ranges`, with the device's
  // quirks. Empty for the descriptor-driven generic protocol.
  std::unique_ptr<PenParser> (*make)(const Protocol& self, const PenRanges& ranges, const Quirks& quirks) = nullptr;
};

const std::vector<Protocol>& protocols();
// What a protocol reads of the pad beside the pen ("" when nothing): for docs/devices.md
// and `sketch devices`.
std::string_view pad_controls(std::string_view protocol);
// By name; "xppen-v2" is the old name of "xppen".
const Protocol* find_protocol(std::string_view name);
// "generic, wacom-bpt, ..." for messages and --help.
std::string protocol_list();

// The pad's emulated controls on an interface (frame.cpp): from its descriptor, or from
// the table's replacement for the pad's interface (Quirks::frame_descriptor) when it has
// none of its own. nullptr when neither describes keys, buttons or a wheel.
// The table's pen_descriptor parser (Quirks::pen_descriptor), or nullptr.
std::unique_ptr<PenParser> make_table_pen_parser(const DeviceEntry* entry);
std::unique_ptr<PenParser> make_frame_parser(const DeviceEntry* entry, std::span<const std::uint8_t> descriptor,
                                             bool has_descriptor, int interface);

// Chooses and builds the parser for a device: a descriptor with a digitizer pen report
// gets the generic parser (with the entry's quirks); an opaque one gets the protocol of
// the device-table entry. Returns nullptr with `why` filled when nothing fits.
std::unique_ptr<PenParser> make_pen_parser(const DeviceEntry* entry, std::span<const std::uint8_t> descriptor,
                                           bool has_descriptor, const std::string& forced_protocol, std::string& why);

// Ranges in order of trust: the device table's quirks (measured firmware lies), the
// tablet's own parameter string, the table's nominal ranges, what the descriptor declares.
PenRanges resolve_ranges(const PenRanges& native, const DeviceEntry* entry, const std::optional<PenRanges>& param_string,
                         std::string_view parser_protocol);

// The ranges a UC-Logic/Huion parameter string gives (hid-uclogic-params.c): the v1
// layout of string 100 (le16 X, Y, pressure, resolution at 2, 4, 8, 10) or the v2
// layout of string 200 (le24 X @2, le24 Y @5, le16 pressure @8, le16 resolution @10).
// `raw` is the whole descriptor: bLength, 0x03, data. nullopt when it does not parse.
std::optional<PenRanges> parse_param_string(ParamString layout, std::span<const std::uint8_t> raw);

}  // namespace sketch::hid
