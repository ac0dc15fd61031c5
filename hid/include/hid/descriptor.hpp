// HID report descriptors (HID 1.11 §6.2.2): items → the fields of every report, and the
// pen fields of each digitizer report.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "hid/result.hpp"

namespace sketch::hid {

enum class ReportType : std::uint8_t { input, output, feature };

// Extended usages: page << 16 | id.
constexpr std::uint32_t usage(std::uint16_t page, std::uint16_t id) {
  return (std::uint32_t(page) << 16) | id;
}
namespace usages {
constexpr std::uint32_t x = usage(0x01, 0x30), y = usage(0x01, 0x31);
constexpr std::uint32_t pointer = usage(0x01, 0x01), mouse = usage(0x01, 0x02);
constexpr std::uint32_t digitizer = usage(0x0d, 0x01), pen = usage(0x0d, 0x02);
constexpr std::uint32_t stylus = usage(0x0d, 0x20);
constexpr std::uint32_t tip_pressure = usage(0x0d, 0x30), in_range = usage(0x0d, 0x32);
constexpr std::uint32_t invert = usage(0x0d, 0x3c), x_tilt = usage(0x0d, 0x3d);
constexpr std::uint32_t y_tilt = usage(0x0d, 0x3e), twist = usage(0x0d, 0x41);
constexpr std::uint32_t tip_switch = usage(0x0d, 0x42), secondary_tip = usage(0x0d, 0x43);
constexpr std::uint32_t barrel = usage(0x0d, 0x44), eraser = usage(0x0d, 0x45);
constexpr std::uint32_t secondary_barrel = usage(0x0d, 0x5a);
constexpr std::uint32_t serial = usage(0x0d, 0x5b);
// Wacom's Serial Hi (0xFF0D005C), Tool Type (0xFF0D0077) and Distance (0xFF0D0132) after
// wacom_equivalent_usage; the last is Generic Desktop Z, which counts up towards the
// surface (the kernel reports logical maximum − Z as ABS_DISTANCE).
constexpr std::uint32_t serial_hi = usage(0x0d, 0x5c), tool_type = usage(0x0d, 0x77), z = usage(0x01, 0x32);
constexpr std::uint32_t button1 = usage(0x09, 1), button2 = usage(0x09, 2), button3 = usage(0x09, 3);
// Wacom's vendor page (linuxwacom/input-wacom wacom_wac.h WACOM_HID_WD_*).
constexpr std::uint32_t wacom_sense = 0xff0d0036;
}  // namespace usages

// Maps Wacom's vendor page onto the standard usages the way the kernel's
// wacom_equivalent_usage does: 0xFF0D00xx → 0x000D00xx, 0xFF0D01xx → 0x000100xx; Sense
// (0xFF0D0036) stays itself and means proximity.
std::uint32_t wacom_equivalent_usage(std::uint32_t u);

struct Field {
  ReportType type = ReportType::input;
  std::uint8_t report_id = 0;
  std::uint32_t bit_offset = 0;  // from the first data byte after the report ID
  std::uint16_t bit_size = 0;    // a field wider than 32 bits is an opaque blob (vendor data)
  std::uint32_t usage = 0;       // extended; 0 for constant padding and unused array slots
  bool constant = false, variable = true, relative = false;
  bool is_signed = false;        // logical minimum < 0: the value is two's complement
  std::int64_t logical_min = 0, logical_max = 0;
  std::int64_t physical_min = 0, physical_max = 0;  // = logical when both are 0 (HID 6.2.2.7)
  std::uint32_t unit = 0;
  std::int8_t unit_exponent = 0;
  std::uint32_t application = 0;  // usage of the enclosing Application collection
  std::uint32_t physical = 0;     // usage of the innermost Physical/Logical collection

  // Extracts the raw value from a report (with or without its report ID byte, see
  // `data_offset`); sign-extended when is_signed. Returns nullopt when the report is short.
  std::optional<std::int64_t> extract(std::span<const std::uint8_t> data, std::size_t data_offset) const;
  // Physical extent in millimetres (length units only: cm or inch), if the unit allows.
  std::optional<double> physical_extent_mm() const;
};

struct ReportInfo {
  std::uint8_t id = 0;
  ReportType type = ReportType::input;
  std::uint32_t size_bits = 0;  // without the report ID byte
};

struct ReportDescriptor {
  std::vector<Field> fields;
  std::vector<ReportInfo> reports;
  bool uses_report_ids = false;

  const ReportInfo* report(std::uint8_t id, ReportType type = ReportType::input) const;
  // The first field of `report_id` with `usage` (after the Wacom mapping when asked).
  const Field* find(std::uint8_t report_id, std::uint32_t usage, ReportType type = ReportType::input) const;
};

// Parses every item: main (Input/Output/Feature/Collection/End Collection), global (incl.
// Push/Pop, Report ID), local (Usage with 1–4 byte data, Usage Minimum/Maximum); long
// items are skipped. When a Main item has more fields than usages, the last usage
// repeats. Errors carry the byte offset: a truncated item, Pop without Push, unbalanced
// collections, Report Size 0 or > 32 on data fields, reports over 64 KiB.
Result<ReportDescriptor> parse_descriptor(std::span<const std::uint8_t> bytes);

// The pen fields of one input report: the digitizer usages a tablet uses.
struct PenFields {
  std::uint8_t report_id = 0;
  const Field *x = nullptr, *y = nullptr, *pressure = nullptr, *in_range = nullptr;
  const Field *tip = nullptr, *barrel = nullptr, *secondary_barrel = nullptr;
  const Field *eraser = nullptr, *invert = nullptr, *x_tilt = nullptr, *y_tilt = nullptr;
  const Field *twist = nullptr, *serial = nullptr, *sense = nullptr;
  const Field *serial_hi = nullptr, *tool_type = nullptr, *z = nullptr;
  const Field *secondary_tip = nullptr;
  const Field *button1 = nullptr, *button2 = nullptr, *button3 = nullptr;  // mouse-mode pens
  bool in_digitizer = false;  // inside a Digitizer/Pen application collection
  bool is_touch = false;      // a finger/touch report: never a pen
};

// All input reports that carry X and Y plus a tip (Tip Switch or Tip Pressure) — the pen
// reports. Wacom vendor-page usages are mapped first. Digitizer-collection reports come
// first, mouse-emulation reports with pressure after them.
std::vector<PenFields> find_pen_reports(const ReportDescriptor& descriptor);

// The pad fields of one input report: express keys, a touch ring and a touch strip.
// Buttons are the Button page inside a Tablet Function Keys collection (HID Usage Tables
// 16.6, usage 0x0D 0x39, Wacom's 0xFF0D0039 too) and Wacom's ExpressKey (0xFF0D0910..)
// and Button (0xFF0D0990..) usages, numbered in descriptor order; Wacom's capacitive key
// sensors (0xFF0D0940..) are not buttons. The ring is Wacom's TouchRing (0xFF0D0138, with
// TouchRingStatus 0xFF0D0139 saying a finger is on it) or a Wheel inside Tablet Function
// Keys; the strip is Wacom's TouchStrip (0xFF0D0136) (linuxwacom/input-wacom wacom_wac.h
// WACOM_HID_WD_*).
struct PadFields {
  std::uint8_t report_id = 0;
  std::vector<const Field*> buttons;  // button k (0-based)
  const Field *ring = nullptr, *ring_status = nullptr, *strip = nullptr, *strip2 = nullptr;
  bool empty() const { return buttons.empty() && !ring && !strip; }
};

// Every input report with pad fields that is not a pen report.
std::vector<PadFields> find_pad_reports(const ReportDescriptor& descriptor);

}  // namespace sketch::hid
