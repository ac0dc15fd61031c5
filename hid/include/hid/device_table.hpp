// The device table: which tablets we know, the protocol each speaks, their ranges, the
// initialization they need and the ways their firmware lies. It is data
// (hid/data/devices.json), embedded at build time; the udev rules are generated from it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sketch::hid {

// The UC-Logic/Huion parameter strings (hid-uclogic-params.c): a USB string descriptor
// whose bytes are the tablet's ranges; reading it also switches the tablet to its vendor
// reports. Each layout lives at its own string index.
enum class ParamString { none, uclogic_v1, uclogic_v2 };
constexpr int string_index(ParamString p) { return p == ParamString::uclogic_v1 ? 100 : p == ParamString::uclogic_v2 ? 200 : 0; }

struct InitStep {
  enum class Kind { feature_report, output_report, read_string } kind;
  int interface = -1;               // -1: any / the pen interface
  std::vector<std::uint8_t> bytes;  // reports
  int string_index = 0;             // read_string
};

struct Quirks {
  bool in_range_inverted = false;        // Huion v1 report 7: bit set = OUT of range
  std::vector<int> in_range_inverted_reports;  // empty: all pen reports
  bool eraser_is_button2 = false;        // XP-Pen Artist 24 / Pro 16 Gen2
  bool secondary_tip_is_button2 = false; // Huion Kamvas (Pro) firmware mode
  bool invert_is_button3 = false;        // Kamvas 13 Gen 3 firmware mode: third switch
  bool tilt_y_inverted = false;
  std::optional<std::int64_t> pressure_max, x_max, y_max;  // the truth when firmware lies
};

struct DeviceEntry {
  std::string name;
  std::uint16_t vendor_id = 0, product_id = 0;
  std::string protocol;         // protocol for opaque/absent descriptors (see pen.hpp)
  std::string vendor_protocol;  // protocol after the vendor init switched modes, if any
  std::optional<std::int64_t> x_max, y_max, pressure_max;
  std::optional<double> width_mm, height_mm;
  ParamString param_string = ParamString::none;
  std::vector<InitStep> init;
  Quirks quirks;
  std::string libwacom;         // libwacom match name, if libwacom knows the model
};

// The built-in table (parsed once; the JSON is checked by a test).
const std::vector<DeviceEntry>& device_table();
const DeviceEntry* find_device(std::uint16_t vendor_id, std::uint16_t product_id);
// Vendors whose tablets we try even when the exact product is not in the table.
bool is_tablet_vendor(std::uint16_t vendor_id);

// Parses a device table document (the built-in one or a user file); throws
// std::runtime_error naming the entry on bad data.
std::vector<DeviceEntry> parse_device_table(const std::string& json_text);

}  // namespace sketch::hid
