#include "hid/device_table.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace sketch::hid {

extern const char* const kDeviceTableJson;  // generated from hid/data/devices.json

namespace {

using nlohmann::json;

std::uint16_t hex16(const json& j, const char* key, const std::string& who) {
  if (!j.contains(key) || !j[key].is_string())
    throw std::runtime_error(fmt::format("device table: {}: \"{}\" must be a hex string", who, key));
  const std::string s = j[key];
  std::size_t used = 0;
  unsigned long v = std::stoul(s, &used, 16);
  if (used != s.size() || s.size() != 4 || v > 0xffff)
    throw std::runtime_error(fmt::format("device table: {}: \"{}\" = \"{}\" is not 4 hex digits", who, key, s));
  return static_cast<std::uint16_t>(v);
}

std::vector<std::uint8_t> hex_bytes(const std::string& s, const std::string& who) {
  std::vector<std::uint8_t> out;
  std::size_t i = 0;
  while (i < s.size()) {
    if (s[i] == ' ') {
      ++i;
      continue;
    }
    std::size_t used = 0;
    unsigned long v = std::stoul(s.substr(i, 2), &used, 16);
    if (used != 2) throw std::runtime_error(fmt::format("device table: {}: bad hex \"{}\"", who, s));
    out.push_back(static_cast<std::uint8_t>(v));
    i += 2;
  }
  return out;
}

template <class T>
void opt(const json& j, const char* key, std::optional<T>& out) {
  if (j.contains(key)) out = j[key].get<T>();
}

std::vector<std::uint16_t>& vendors() {
  static std::vector<std::uint16_t> v;
  return v;
}

}  // namespace

std::vector<DeviceEntry> parse_device_table(const std::string& text) {
  json doc = json::parse(text);
  if (doc.value("version", 0) != 1) throw std::runtime_error("device table: version must be 1");
  std::vector<DeviceEntry> out;
  for (const json& d : doc.at("devices")) {
    DeviceEntry e;
    e.name = d.at("name").get<std::string>();
    e.vendor_id = hex16(d, "vendor_id", e.name);
    e.product_id = hex16(d, "product_id", e.name);
    e.protocol = d.value("protocol", "generic");
    e.vendor_protocol = d.value("vendor_protocol", "");
    opt(d, "x_max", e.x_max);
    opt(d, "y_max", e.y_max);
    opt(d, "pressure_max", e.pressure_max);
    opt(d, "width_mm", e.width_mm);
    opt(d, "height_mm", e.height_mm);
    switch (d.value("param_string", 0)) {
      case 0: break;
      case string_index(ParamString::uclogic_v1): e.param_string = ParamString::uclogic_v1; break;
      case string_index(ParamString::uclogic_v2): e.param_string = ParamString::uclogic_v2; break;
      default: throw std::runtime_error(fmt::format("device table: {}: \"param_string\" must be 100 or 200", e.name));
    }
    e.libwacom = d.value("libwacom", "");
    if (d.contains("init")) {
      for (const json& s : d["init"]) {
        InitStep st{};
        const std::string kind = s.at("kind");
        if (kind == "feature_report")
          st.kind = InitStep::Kind::feature_report;
        else if (kind == "output_report")
          st.kind = InitStep::Kind::output_report;
        else if (kind == "read_string")
          st.kind = InitStep::Kind::read_string;
        else
          throw std::runtime_error(fmt::format("device table: {}: unknown init kind \"{}\"", e.name, kind));
        st.interface = s.value("interface", -1);
        if (s.contains("bytes")) st.bytes = hex_bytes(s["bytes"], e.name);
        st.string_index = s.value("string_index", 0);
        e.init.push_back(st);
      }
    }
    if (d.contains("quirks")) {
      const json& q = d["quirks"];
      e.quirks.in_range_inverted = q.value("in_range_inverted", false);
      if (q.contains("in_range_inverted_reports"))
        e.quirks.in_range_inverted_reports = q["in_range_inverted_reports"].get<std::vector<int>>();
      e.quirks.eraser_is_button2 = q.value("eraser_is_button2", false);
      e.quirks.secondary_tip_is_button2 = q.value("secondary_tip_is_button2", false);
      e.quirks.invert_is_button3 = q.value("invert_is_button3", false);
      e.quirks.tilt_y_inverted = q.value("tilt_y_inverted", false);
      opt(q, "pressure_max", e.quirks.pressure_max);
      opt(q, "x_max", e.quirks.x_max);
      opt(q, "y_max", e.quirks.y_max);
    }
    out.push_back(std::move(e));
  }
  return out;
}

const std::vector<DeviceEntry>& device_table() {
  static const std::vector<DeviceEntry> table = [] {
    auto t = parse_device_table(kDeviceTableJson);
    const json doc = json::parse(kDeviceTableJson);  // named: a range-for over a temporary's member dangles
    for (const auto& v : doc.at("tablet_vendors"))
      vendors().push_back(static_cast<std::uint16_t>(std::stoul(v.get<std::string>(), nullptr, 16)));
    return t;
  }();
  return table;
}

const DeviceEntry* find_device(std::uint16_t vid, std::uint16_t pid) {
  for (const auto& e : device_table())
    if (e.vendor_id == vid && e.product_id == pid) return &e;
  return nullptr;
}

bool is_tablet_vendor(std::uint16_t vid) {
  device_table();
  for (auto v : vendors())
    if (v == vid) return true;
  return false;
}

}  // namespace sketch::hid
