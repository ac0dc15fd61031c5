#include "hid/device_docs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "hid/parser.hpp"

namespace sketch::hid {

namespace {

std::string id_of(const DeviceEntry& e) { return fmt::format("{:04x}:{:04x}", e.vendor_id, e.product_id); }

std::string family_of(const DeviceEntry& e) {
  if (e.aux) return "pad/touch interface";  // no pen reports: nothing to parse
  const std::string& name = !e.vendor_protocol.empty() ? e.vendor_protocol : e.protocol;
  const Protocol* p = find_protocol(name);
  return p ? std::string(p->family) : "?";
}

std::string protocol_of(const DeviceEntry& e) {
  if (e.vendor_protocol.empty()) return e.protocol;
  return fmt::format("{} → {}", e.protocol, e.vendor_protocol);
}

std::string ranges_of(const DeviceEntry& e) {
  std::string s;
  if (e.x_max && e.y_max) s = fmt::format("{} × {}", *e.x_max, *e.y_max);
  if (e.pressure_max) s += fmt::format("{}pressure {}", s.empty() ? "" : ", ", *e.pressure_max);
  if (e.width_mm && e.height_mm) s += fmt::format("{}{:g} × {:g} mm", s.empty() ? "" : ", ", *e.width_mm, *e.height_mm);
  if (s.empty()) s = e.param_string != ParamString::none ? "from its parameter string" : "from its descriptor";
  return s;
}

std::string strings_of(const DeviceEntry& e) {
  std::string s;
  for (const auto& [index, regex] : e.device_strings) s += fmt::format("{}{} ~ `{}`", s.empty() ? "" : "; ", index, regex);
  return s;
}

std::string hex(const std::vector<std::uint8_t>& b) {
  std::string s;
  for (std::uint8_t x : b) s += fmt::format("{}{:02x}", s.empty() ? "" : " ", x);
  return s;
}

std::string init_of(const DeviceEntry& e) {
  std::string s;
  for (const InitStep& st : e.init) {
    if (!s.empty()) s += "; ";
    switch (st.kind) {
      case InitStep::Kind::read_string: s += fmt::format("read string {}", st.string_index); break;
      case InitStep::Kind::feature_report: s += fmt::format("feature {}", hex(st.bytes)); break;
      case InitStep::Kind::output_report: s += fmt::format("output {}", hex(st.bytes)); break;
    }
    if (st.interface >= 0) s += fmt::format(" (interface {})", st.interface);
  }
  return s;
}

// The USB vendor, by id (the names of the usb.ids database, shortened), for grouping.
std::string vendor_label(std::uint16_t vid) {
  static const std::map<std::uint16_t, const char*> names = {
      {0x056a, "Wacom"},        {0x256c, "Huion (and Gaomon, on UC-Logic firmware)"},
      {0x28bd, "XP-Pen (UGEE)"}, {0x5543, "UC-Logic"},
      {0x0458, "KYE Systems (Genius)"}, {0x172f, "Waltop"},
      {0x2feb, "VEIKK"},        {0x0483, "STMicroelectronics (Parblo and others)"},
      {0x0543, "ViewSonic"},    {0x0531, "Wacom"},
      {0x2d80, "XENX"},         {0x2179, "UGTizer"},
      {0x0a12, "Cambridge Silicon Radio (FlooGoo)"}, {0x08ca, "Aiptek (LifeTec)"},
      {0x0b57, "Hanvon (Parblo)"}};
  const auto it = names.find(vid);
  return it != names.end() ? fmt::format("{} — {:04x}", it->second, vid) : fmt::format("Vendor {:04x}", vid);
}

std::string anchor(const std::string& title) {
  std::string a;
  for (char c : title) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u)) a += static_cast<char>(std::tolower(u));
    else if (c == ' ' || c == '-') a += '-';
  }
  return a;
}

// Markdown table cells: no pipes or newlines.
std::string cell(std::string s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : c == '\n' ? std::string(" ") : std::string(1, c);
  return out;
}

}  // namespace

std::string devices_text(const std::vector<DeviceEntry>& entries) {
  std::string out;
  for (const auto& e : entries) {
    out += fmt::format("{}  {}  {} ({})  {}", id_of(e), e.name, protocol_of(e), family_of(e), ranges_of(e));
    if (!e.device_strings.empty()) out += "  strings " + strings_of(e);
    if (e.aux) out += "  [pad/touch interface]";
    out += "\n";
  }
  return out;
}

std::string devices_json(const std::vector<DeviceEntry>& entries) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const auto& e : entries) {
    nlohmann::ordered_json j;
    j["name"] = e.name;
    j["vendor_id"] = fmt::format("{:04x}", e.vendor_id);
    j["product_id"] = fmt::format("{:04x}", e.product_id);
    j["protocol"] = e.protocol;
    if (!e.vendor_protocol.empty()) j["vendor_protocol"] = e.vendor_protocol;
    j["family"] = family_of(e);
    if (e.aux) j["aux"] = true;
    if (e.interface >= 0) j["interface"] = e.interface;
    if (!e.device_strings.empty()) {
      nlohmann::ordered_json s;
      for (const auto& [index, regex] : e.device_strings) s[std::to_string(index)] = regex;
      j["device_strings"] = s;
    }
    if (e.x_max) j["x_max"] = *e.x_max;
    if (e.y_max) j["y_max"] = *e.y_max;
    if (e.pressure_max) j["pressure_max"] = *e.pressure_max;
    if (e.width_mm) j["width_mm"] = *e.width_mm;
    if (e.height_mm) j["height_mm"] = *e.height_mm;
    if (e.pen_buttons) j["pen_buttons"] = e.pen_buttons;
    if (e.aux_buttons) j["aux_buttons"] = e.aux_buttons;
    if (e.wheels) j["wheels"] = e.wheels;
    if (e.strips) j["strips"] = e.strips;
    if (!e.init.empty()) j["init"] = init_of(e);
    if (!e.libwacom.empty()) j["libwacom"] = e.libwacom;
    j["source"] = e.source;
    a.push_back(std::move(j));
  }
  return a.dump(1) + "\n";
}

// "2 pen buttons, 8 pad buttons, 1 wheel" (the table's counts; "—" where it gives none).
static std::string controls_of(const DeviceEntry& e) {
  std::string out;
  auto add = [&](int n, const char* one, const char* many) {
    if (n > 0) out += fmt::format("{}{} {}", out.empty() ? "" : ", ", n, n == 1 ? one : many);
  };
  add(e.pen_buttons, "pen button", "pen buttons");
  add(e.aux_buttons, "pad button", "pad buttons");
  add(e.wheels, "wheel", "wheels");
  add(e.strips, "strip", "strips");
  return out.empty() ? "—" : out;
}

std::string devices_markdown(const std::vector<DeviceEntry>& entries) {
  std::map<std::uint16_t, std::vector<const DeviceEntry*>> by_vendor;
  std::set<std::string> ids;
  for (const auto& e : entries) by_vendor[e.vendor_id].push_back(&e), ids.insert(id_of(e));
  std::string out = fmt::format(R"(# Supported tablets

Generated from the device table (`hid/data/devices.json`) by `sketch devices --markdown`;
do not edit (a test fails when this page and the table differ). {} entries, {} USB ids.
The table is made by `scripts/import-devices.py` from OpenTabletDriver's tablet
configurations (LGPL-3.0, `hid/data/opentabletdriver/`) and our overlay
(`hid/data/overlay.json`: quirks and layouts from the Linux drivers hid-uclogic, hid-kye,
hid-waltop and wacom). A tablet that is not here still works when its report descriptor
describes a HID digitizer pen, and libwacom names it when it knows it.

Columns: the protocol is the family's parser (`a → b`: `b` once the vendor init switched
the tablet to its vendor reports; `generic` reads what the report descriptor describes);
ranges are device units (the tablet's own parameter string, where it has one, wins);
strings are USB string descriptors (index ~ regular expression) that tell models sharing
one id apart; init is what sketchd sends first.

)",
                                entries.size(), ids.size());
  for (const auto& [vid, list] : by_vendor)
    out += fmt::format("- [{}](#{}) — {} entries\n", vendor_label(vid), anchor(vendor_label(vid)), list.size());
  for (const auto& [vid, list] : by_vendor) {
    out += fmt::format(
        "\n## {}\n\n| model | id | protocol (family) | ranges | controls | strings | init |\n|---|---|---|---|---|---|---|\n",
        vendor_label(vid));
    for (const DeviceEntry* e : list)
      out += fmt::format("| {}{} | {} | {} ({}) | {} | {} | {} | {} |\n", cell(e->name), e->aux ? " (pad/touch)" : "",
                         id_of(*e), cell(protocol_of(*e)), family_of(*e), cell(ranges_of(*e)), controls_of(*e),
                         cell(strings_of(*e)), cell(init_of(*e)));
  }
  out += "\n## Protocols\n\nWhat each protocol reads of the pen, and of the pad beside it (the events are PadEvents: "
         "buttons pressed and released, dial steps, ring and strip positions; docs/protocol.md).\n\n"
         "| protocol | family | what | pad controls |\n|---|---|---|---|\n";
  for (const Protocol& p : protocols()) {
    const std::string pad(pad_controls(p.name));
    out += fmt::format("| `{}` | {} | {} | {} |\n", p.name, p.family, cell(std::string(p.summary)),
                       pad.empty() ? "—" : cell(pad));
  }
  return out;
}

std::string udev_rules(const std::vector<DeviceEntry>& entries) {
  std::string out = R"(# Generated from hid/data/devices.json by `sketch devices --udev-rules`. Do not edit.
#
# Gives the user at the seat access to the tablets Sketchform supports: their hidraw
# nodes (sketchd reads them) and their USB device nodes (libusb reads the string
# descriptors that tell models sharing an id apart and that switch UC-Logic/Huion tablets
# to their vendor reports). The file is numbered 70 so it sorts before systemd's
# 73-seat-late.rules, which turns the uaccess tag into an ACL; after it, the tag would
# silently do nothing.
#
# Kiosk machines where nobody is logged in: use the commented GROUP/MODE lines instead
# (create the group first: groupadd --system sketchd), and run sketchd as that group.
# Never MODE="0666".

ACTION=="remove", GOTO="sketchd_end"
)";
  // One block per vendor:product, naming every model that shares it.
  std::map<std::pair<std::uint16_t, std::uint16_t>, std::vector<std::string>> ids;
  std::vector<std::pair<std::uint16_t, std::uint16_t>> order;
  for (const auto& e : entries) {
    auto key = std::make_pair(e.vendor_id, e.product_id);
    auto& names = ids[key];
    if (names.empty()) order.push_back(key);
    if (std::find(names.begin(), names.end(), e.name) == names.end()) names.push_back(e.name);
  }
  for (const auto& key : order) {
    const auto& names = ids[key];
    std::string label;
    for (std::size_t k = 0; k < names.size() && k < 4; ++k) label += (k ? ", " : "") + names[k];
    if (names.size() > 4) label += fmt::format(" and {} more", names.size() - 4);
    const auto [vid, pid] = key;
    out += fmt::format(R"(
# {}
SUBSYSTEM=="hidraw", KERNELS=="*:{:04X}:{:04X}.*", TAG+="uaccess"
SUBSYSTEM=="usb", ENV{{DEVTYPE}}=="usb_device", ATTR{{idVendor}}=="{:04x}", ATTR{{idProduct}}=="{:04x}", TAG+="uaccess"
# kiosk: SUBSYSTEM=="hidraw", KERNELS=="*:{:04X}:{:04X}.*", GROUP="sketchd", MODE="0660"
# kiosk: SUBSYSTEM=="usb", ENV{{DEVTYPE}}=="usb_device", ATTR{{idVendor}}=="{:04x}", ATTR{{idProduct}}=="{:04x}", GROUP="sketchd", MODE="0660"
)",
                       label, vid, pid, vid, pid, vid, pid, vid, pid);
  }
  out += "\nLABEL=\"sketchd_end\"\n";
  return out;
}

}  // namespace sketch::hid
