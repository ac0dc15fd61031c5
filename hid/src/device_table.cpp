#include "hid/device_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <stdexcept>

#include "hid/descriptor.hpp"

namespace sketch::hid {

extern const char* const kDeviceTableJson;  // generated from hid/data/devices.json

namespace {

using nlohmann::json;

std::uint16_t hex16(const json& j, const char* key, const std::string& who) {
  if (!j.contains(key) || !j[key].is_string())
    throw std::runtime_error(fmt::format("device table: {}: \"{}\" must be a hex string", who, key));
  const std::string s = j[key];
  std::size_t used = 0;
  unsigned long v = 0;
  try {
    v = std::stoul(s, &used, 16);
  } catch (const std::exception&) {
    used = 0;
  }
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
    unsigned long v = 0;
    try {
      v = std::stoul(s.substr(i, 2), &used, 16);
    } catch (const std::exception&) {
      used = 0;
    }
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

std::vector<DeviceEntry> entries_of(const json& doc) {
  const int version = doc.value("version", 0);
  if (version != 1 && version != 2) throw std::runtime_error("device table: version must be 1 or 2");
  std::vector<DeviceEntry> out;
  for (const json& d : doc.at("devices")) {
    DeviceEntry e;
    e.name = d.at("name").get<std::string>();
    e.vendor_id = hex16(d, "vendor_id", e.name);
    e.product_id = hex16(d, "product_id", e.name);
    e.protocol = d.value("protocol", "generic");
    e.vendor_protocol = d.value("vendor_protocol", "");
    e.aux = d.value("role", "pen") == "aux";
    e.source = d.value("source", "");
    e.interface = d.value("interface", -1);
    e.input_report_length = d.value("input_report_length", 0);
    e.output_report_length = d.value("output_report_length", 0);
    if (d.contains("device_strings")) {
      for (const auto& [index, pattern] : d["device_strings"].items()) {
        std::size_t used = 0;
        int i = -1;
        try {
          i = std::stoi(index, &used);
        } catch (const std::exception&) {
        }
        if (used != index.size() || i < 0 || i > 255)
          throw std::runtime_error(fmt::format("device table: {}: device string index \"{}\" is not 0-255", e.name, index));
        e.device_strings.emplace_back(i, pattern.get<std::string>());
      }
    }
    e.pen_buttons = d.value("pen_buttons", 0);
    e.aux_buttons = d.value("aux_buttons", 0);
    e.wheels = d.value("wheels", 0);
    e.strips = d.value("strips", 0);
    e.touch = d.value("touch", false);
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
      e.quirks.invert_at_entry_is_eraser = q.value("invert_at_entry_is_eraser", false);
      e.quirks.drop_false_releases = q.value("drop_false_releases", false);
      e.quirks.coil_height_mm = q.value("coil_height_mm", 0.0);
      e.quirks.ring_reversed = q.value("ring_reversed", false);
      if (q.contains("ring_origin")) {
        const auto turn = q["ring_origin"].get<std::vector<int>>();
        if (turn.size() != 2 || turn[1] <= 0 || turn[0] < 0 || turn[0] >= turn[1])
          throw std::runtime_error(fmt::format("device table: {}: ring_origin is [n, d], a fraction of a turn", e.name));
        e.quirks.ring_origin[0] = turn[0], e.quirks.ring_origin[1] = turn[1];
      }
      if (!(e.quirks.coil_height_mm >= 0 && e.quirks.coil_height_mm < 100))
        throw std::runtime_error(fmt::format("device table: {}: coil_height_mm is not a height in mm", e.name));
      e.quirks.prefer_protocol = q.value("prefer_protocol", false);
      if (q.contains("in_range_polarity_learned_reports"))
        e.quirks.in_range_polarity_learned_reports = q["in_range_polarity_learned_reports"].get<std::vector<int>>();
      if (q.contains("report_scale"))
        for (const json& r : q["report_scale"])
          e.quirks.report_scale.push_back({r.at("report_id").get<std::uint8_t>(), r.at("x_max").get<std::int64_t>(),
                                           r.at("y_max").get<std::int64_t>()});
      opt(q, "pressure_max", e.quirks.pressure_max);
      opt(q, "x_max", e.quirks.x_max);
      opt(q, "y_max", e.quirks.y_max);
      if (q.contains("pad_encoder_buttons")) {
        e.quirks.pad_encoder_buttons = q["pad_encoder_buttons"].get<std::vector<int>>();
        if (e.quirks.pad_encoder_buttons.size() != 2)
          throw std::runtime_error(fmt::format("device table: {}: pad_encoder_buttons names two buttons", e.name));
      }
      if (q.contains("pen_descriptor")) e.quirks.pen_descriptor = hex_bytes(q["pen_descriptor"], e.name);
      if (q.contains("frame_descriptor")) {
        e.quirks.frame_descriptor = hex_bytes(q["frame_descriptor"], e.name);
        e.quirks.frame_interface = q.value("frame_interface", -1);
      }
    }
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace

// The table's own errors name the entry; the JSON library's (not JSON, a field of the
// wrong type, a missing one) come out the same way: "device table: ...", without the
// library's "[json.exception...]" tag.
std::vector<DeviceEntry> parse_device_table(const std::string& text) {
  try {
    const json doc = json::parse(text);
    // The table reads its numbers as integers, and a float beyond an integer's range
    // does not convert (undefined behaviour; found by fuzz_device_table: "version":
    // 3.7e25). No value in a device table comes near 1e9.
    std::vector<const json*> todo{&doc};
    while (!todo.empty()) {
      const json* j = todo.back();
      todo.pop_back();
      if (j->is_number_float() && !(std::abs(j->get<double>()) <= 1e9))
        throw std::runtime_error("device table: a number out of range");
      if (j->is_structured())
        for (const json& v : *j) todo.push_back(&v);
    }
    return entries_of(doc);
  } catch (const json::exception& e) {
    const std::string what = e.what();
    const auto tag = what.find("] ");
    throw std::runtime_error("device table: " + (tag == std::string::npos ? what : what.substr(tag + 2)));
  }
}

const std::vector<DeviceEntry>& device_table() {
  static const std::vector<DeviceEntry> table = [] {
    const json doc = json::parse(kDeviceTableJson);  // once: the entries and the vendor list
    for (const auto& v : doc.at("tablet_vendors"))
      vendors().push_back(static_cast<std::uint16_t>(std::stoul(v.get<std::string>(), nullptr, 16)));
    return entries_of(doc);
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

std::string string_descriptor_text(const std::vector<std::uint8_t>& raw) {
  std::string out;
  for (std::size_t i = 2; i + 1 < raw.size(); i += 2) {
    const unsigned c = raw[i] | (unsigned(raw[i + 1]) << 8);
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else if (c < 0x800) {
      out += static_cast<char>(0xc0 | (c >> 6)), out += static_cast<char>(0x80 | (c & 0x3f));
    } else {  // surrogates pass through as their code units; no regex of the table needs them
      out += static_cast<char>(0xe0 | (c >> 12)), out += static_cast<char>(0x80 | ((c >> 6) & 0x3f));
      out += static_cast<char>(0x80 | (c & 0x3f));
    }
  }
  return out;
}

namespace {

// Compiled device-string patterns, by pattern text (compiled on first use).
const std::regex& pattern(const std::string& text) {
  static std::mutex mu;
  static std::map<std::string, std::regex> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(text);
  if (it == cache.end()) it = cache.emplace(text, std::regex(text, std::regex::ECMAScript)).first;
  return it->second;
}

// The longest input report the descriptor declares, its ID byte included (what
// OpenTabletDriver's InputReportLength counts); 0 without a descriptor.
int longest_input_report(const DeviceDescription& d) {
  if (!d.has_descriptor) return 0;
  auto desc = parse_descriptor(d.descriptor);
  if (!desc) return 0;
  std::uint32_t bits = 0;
  for (const auto& r : desc->reports)
    if (r.type == ReportType::input) bits = std::max(bits, r.size_bits);
  return static_cast<int>((bits + 7) / 8 + (desc->uses_report_ids ? 1 : 0));
}

}  // namespace

DeviceMatch match_device(std::uint16_t vid, std::uint16_t pid, const DeviceDescription& d) {
  DeviceMatch best;
  int best_score = -1;
  int longest = -1;  // computed when an entry asks
  for (const auto& e : device_table()) {
    if (e.vendor_id != vid || e.product_id != pid) continue;
    ++best.candidates;
    int score = e.aux ? 0 : 1000;
    std::string why = fmt::format("{:04x}:{:04x}", vid, pid);
    bool fits = true;
    for (const auto& [index, regex] : e.device_strings) {
      auto s = d.strings.find(index);
      if (s == d.strings.end()) {
        fits = false;  // cannot be told apart without that string
        break;
      }
      const std::string text = string_descriptor_text(s->second);
      if (!std::regex_search(text, pattern(regex))) {
        fits = false;
        break;
      }
      score += 100;
      why += fmt::format(", string {} \"{}\" matches {}", index, text, regex);
    }
    if (!fits) continue;
    if (e.input_report_length > 0) {
      if (longest < 0) longest = longest_input_report(d);
      if (longest == e.input_report_length) {
        score += 10;
        why += fmt::format(", input reports of {} bytes", longest);
      }
    }
    if (e.interface >= 0 && e.interface == d.interface) score += 2, why += fmt::format(", interface {}", e.interface);
    if (e.source.rfind("overlay", 0) == 0) score += 20;  // ours: curated, they win over a matching length
    if (score > best_score) {
      best_score = score;
      best.entry = &e;
      best.why = why;
    }
  }
  return best;
}

std::vector<int> identifying_strings(std::uint16_t vid, std::uint16_t pid) {
  std::set<int> out;
  for (const auto& e : device_table())
    if (e.vendor_id == vid && e.product_id == pid)
      for (const auto& [index, regex] : e.device_strings) out.insert(index);
  return {out.begin(), out.end()};
}

}  // namespace sketch::hid
