// The device table for people and for the system: `sketch devices` prints it as text,
// JSON or Markdown (docs/devices.md is this Markdown, checked by a test), and writes the
// udev rules (udev/70-sketchd.rules is its output, committed and checked against it by
// tests/install/udev_rules_test.cpp).
#pragma once

#include <string>
#include <vector>

#include "hid/device_table.hpp"

namespace sketch::hid {

// One line per entry: "256c:006d  Huion H640P  huion-v2 (UC-Logic/Huion)  32000 x 20000, pressure 8191 ...".
std::string devices_text(const std::vector<DeviceEntry>& entries);
// The entries as a JSON array (the fields of devices.json plus each protocol's family).
std::string devices_json(const std::vector<DeviceEntry>& entries);
// docs/devices.md: per family, every model with ids, protocol, ranges, strings, init.
std::string devices_markdown(const std::vector<DeviceEntry>& entries);
// udev rules granting the seat's user (uaccess) access to every vendor:product of the
// entries, hidraw and USB device nodes; a commented group variant for kiosks; never 0666.
std::string udev_rules(const std::vector<DeviceEntry>& entries);

}  // namespace sketch::hid
