// `sketch devices`: the tablets Sketchform supports (the device table), like
// libwacom-list-devices; as text, JSON, Markdown (docs/devices.md) or udev rules.
#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <regex>

#include "commands.hpp"
#include "hid/device_docs.hpp"
#include "hid/parser.hpp"
#include "hid/usb_id.hpp"

namespace sketch::tools {

namespace {

struct DevicesOptions {
  bool json = false, markdown = false, udev = false, list_protocols = false;
  std::string vendor, protocol, name, output;
};

int run_devices(const DevicesOptions& o) {
  if (int(o.json) + int(o.markdown) + int(o.udev) + int(o.list_protocols) > 1)
    throw std::invalid_argument("give at most one of --json, --markdown, --udev-rules, --protocols");
  std::string text;
  if (o.list_protocols) {
    for (const hid::Protocol& p : hid::protocols()) text += fmt::format("{:<22} {:<15} {}\n", p.name, p.family, p.summary);
  } else {
    std::vector<hid::DeviceEntry> chosen;
    std::optional<std::uint16_t> vendor;
    if (!o.vendor.empty()) {
      const auto id = hid::parse_usb_id(o.vendor + ":0000");
      if (!id) throw std::invalid_argument(fmt::format("--vendor \"{}\" must be 4 hex digits", o.vendor));
      vendor = id->vendor_id;
    }
    if (!o.protocol.empty() && !hid::find_protocol(o.protocol))
      throw std::invalid_argument(fmt::format("--protocol \"{}\" is none of {}", o.protocol, hid::protocol_list()));
    const std::regex name(o.name, std::regex::icase);
    for (const auto& e : hid::device_table()) {
      if (vendor && e.vendor_id != *vendor) continue;
      if (!o.protocol.empty() && e.protocol != o.protocol && e.vendor_protocol != o.protocol) continue;
      if (!o.name.empty() && !std::regex_search(e.name, name)) continue;
      chosen.push_back(e);
    }
    text = o.json ? hid::devices_json(chosen)
           : o.markdown ? hid::devices_markdown(chosen)
           : o.udev     ? hid::udev_rules(chosen)
                        : hid::devices_text(chosen);
    if (!o.json && !o.markdown && !o.udev) text += fmt::format("{} entries\n", chosen.size());
  }
  if (o.output.empty() || o.output == "-") {
    std::cout << text;
    return 0;
  }
  // Written whole or not at all (the build writes the udev rules this way).
  const std::string tmp = o.output + ".tmp";
  std::ofstream out(tmp, std::ios::binary);
  out << text;
  out.close();
  if (!out || std::rename(tmp.c_str(), o.output.c_str()) != 0)
    throw std::runtime_error(fmt::format("{}: cannot write", o.output));
  return 0;
}

}  // namespace

Command add_devices(CLI::App& app) {
  auto o = std::make_shared<DevicesOptions>();
  CLI::App* sub = app.add_subcommand("devices", "List the supported tablets (the device table)");
  sub->add_flag("--json", o->json, "As a JSON array");
  sub->add_flag("--markdown", o->markdown, "As Markdown (docs/devices.md)");
  sub->add_flag("--udev-rules", o->udev, "As udev rules granting the seat's user access (70-sketchd.rules)");
  sub->add_flag("--protocols", o->list_protocols, "List the protocol families instead");
  sub->add_option("--vendor", o->vendor, "Only this USB vendor id (hex, e.g. 256c)");
  sub->add_option("--protocol", o->protocol, "Only entries decoded by this protocol");
  sub->add_option("--name", o->name, "Only models whose name matches this regular expression (case-insensitive)");
  sub->add_option("-o,--output", o->output, "Write to this file instead of standard output");
  return {sub, [o] { return run_devices(*o); }};
}

}  // namespace sketch::tools
