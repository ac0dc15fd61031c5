#include "hid/settings.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace sketch::hid {

namespace {

using nlohmann::json;

// The line of `text` where "key" first appears (1 when it does not).
int line_of_key(const std::string& text, const std::string& key) {
  const auto at = text.find("\"" + key + "\"");
  if (at == std::string::npos) return 1;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

int line_of_byte(const std::string& text, std::size_t byte) {
  byte = std::min(byte, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(byte), '\n'));
}

[[noreturn]] void bad(const std::string& text, const std::string& key, const std::string& what) {
  throw std::invalid_argument(fmt::format("line {}: {}: {}", line_of_key(text, key), key, what));
}

template <std::size_t N>
std::array<double, N> numbers(const std::string& text, const std::string& key, const json& v, double lo, double hi) {
  if (!v.is_array() || v.size() != N) bad(text, key, fmt::format("must be {} numbers", N));
  std::array<double, N> out{};
  for (std::size_t k = 0; k < N; ++k) {
    if (!v[k].is_number()) bad(text, key, fmt::format("must be {} numbers", N));
    out[k] = v[k].get<double>();
    if (!(out[k] >= lo && out[k] <= hi)) bad(text, key, fmt::format("{} is outside {}..{}", out[k], lo, hi));
  }
  return out;
}

}  // namespace

namespace {

// HID keyboard usages (HUT 1.4, ch. 10) by name: a-z 0x04-0x1d, 1-9 0x1e-0x26, 0 0x27,
// F1-F12 0x3a-0x45, F13-F24 0x68-0x73, and a few that pads' key maps use.
const std::map<std::string, int, std::less<>>& key_names() {
  static const auto names = [] {
    std::map<std::string, int, std::less<>> m;
    for (int k = 0; k < 26; ++k) m[std::string(1, char('a' + k))] = 0x04 + k;
    for (int k = 1; k <= 9; ++k) m[std::to_string(k)] = 0x1d + k;
    m["0"] = 0x27;
    for (int k = 1; k <= 12; ++k) m[fmt::format("F{}", k)] = 0x39 + k;
    for (int k = 13; k <= 24; ++k) m[fmt::format("F{}", k)] = 0x68 + (k - 13);
    for (const auto& [n, u] : std::initializer_list<std::pair<const char*, int>>{
             {"enter", 0x28}, {"escape", 0x29}, {"backspace", 0x2a}, {"tab", 0x2b}, {"space", 0x2c}, {"-", 0x2d},
             {"=", 0x2e}, {"[", 0x2f}, {"]", 0x30}, {"delete", 0x4c}, {"right", 0x4f}, {"left", 0x50},
             {"down", 0x51}, {"up", 0x52}, {"keypad -", 0x56}, {"keypad +", 0x57}, {"page up", 0x4b},
             {"page down", 0x4e}, {"ctrl", 0xe0}, {"shift", 0xe1}, {"alt", 0xe2}, {"super", 0xe3}})
      m[n] = u;
    return m;
  }();
  return names;
}

}  // namespace

std::optional<PadControlName> pad_control(std::string_view name) {
  const auto space = name.find(' ');
  if (space == std::string_view::npos) return std::nullopt;
  const std::string_view kind = name.substr(0, space), rest = name.substr(space + 1);
  if (kind == "key") {
    if (auto it = key_names().find(rest); it != key_names().end()) return PadControlName{PadControlName::button, 256 + it->second};
    if (rest.size() > 2 && rest.size() <= 6 && rest.substr(0, 2) == "0x") {
      int u = 0;
      for (char c : rest.substr(2)) {
        const int d = std::isdigit(static_cast<unsigned char>(c)) ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : -1;
        if (d < 0) return std::nullopt;
        u = u * 16 + d;
      }
      if (u > 0 && u <= 0xffff) return PadControlName{PadControlName::button, 256 + u};
    }
    return std::nullopt;
  }
  int n = 0;
  if (rest.empty() || rest.size() > 3) return std::nullopt;
  for (char c : rest) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
    n = n * 10 + (c - '0');
  }
  if (n < 1 || n > (kind == "button" ? 256 : 16)) return std::nullopt;
  if (kind == "button") return PadControlName{PadControlName::button, n - 1};
  if (kind == "dial") return PadControlName{PadControlName::dial, n - 1};
  if (kind == "ring") return PadControlName{PadControlName::ring, n - 1};
  if (kind == "strip") return PadControlName{PadControlName::strip, n - 1};
  return std::nullopt;
}

std::string pad_button_name(int index) {
  if (index < 256) return fmt::format("button {}", index + 1);
  const int usage = index - 256;
  for (const auto& [n, u] : key_names())
    if (u == usage) return "key " + n;
  return fmt::format("key {:#x}", usage);
}

PenSettings parse_settings(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(fmt::format("line {}: not JSON: {}", line_of_byte(text, e.byte ? e.byte - 1 : 0),
                                            std::string(e.what()).substr(std::string(e.what()).find(':') + 2)));
  } catch (const json::exception& e) {  // a number too large for any type (found by fuzz_settings)
    throw std::invalid_argument(fmt::format("line 1: not JSON we can read: {}",
                                            std::string(e.what()).substr(std::string(e.what()).find(']') + 2)));
  }
  if (!j.is_object()) throw std::invalid_argument("line 1: the settings must be a JSON object");
  PenSettings s;
  for (const auto& [key, v] : j.items()) {
    if (key == "pressure_curve") {
      s.pressure_curve = numbers<4>(text, key, v, 0, 100);
    } else if (key == "tip_threshold") {
      if (!v.is_number() || !(v.get<double>() >= 0 && v.get<double>() < 1)) bad(text, key, "must be a number in 0..1 (a fraction of full pressure)");
      s.tip_threshold = v.get<double>();
    } else if (key == "worn_tip_offset") {
      if (!v.is_boolean()) bad(text, key, "must be true or false");
      s.worn_tip_offset = v.get<bool>();
    } else if (key == "area") {
      s.area = numbers<4>(text, key, v, 0, 1);
      if (!(s.area[2] > s.area[0] && s.area[3] > s.area[1])) bad(text, key, "must be x0, y0, x1, y1 with x1 > x0 and y1 > y0");
    } else if (key == "rotation") {
      if (!v.is_number_integer() || v.get<std::int64_t>() % 90 != 0 || v.get<std::int64_t>() < 0 ||
          v.get<std::int64_t>() > 270)
        bad(text, key, "must be 0, 90, 180 or 270 (degrees clockwise)");
      s.rotation = static_cast<int>(v.get<std::int64_t>());
    } else if (key == "left_handed") {
      if (!v.is_boolean()) bad(text, key, "must be true or false");
      s.left_handed = v.get<bool>();
    } else if (key == "smoothing") {
      if (v.is_null() || (v.is_boolean() && !v.get<bool>())) {
        s.smoothing.reset();
        continue;
      }
      if (v.is_boolean()) {
        s.smoothing = PenSettings::OneEuro{};
        continue;
      }
      if (!v.is_object()) bad(text, key, "must be false, true or {\"filter\": \"one-euro\", \"min_cutoff\": Hz, \"beta\": …, \"d_cutoff\": Hz}");
      PenSettings::OneEuro e;
      for (const auto& [k, x] : v.items()) {
        if (k == "filter") {
          if (x != "one-euro") bad(text, key, "the only filter is \"one-euro\"");
        } else if (k == "min_cutoff" || k == "beta" || k == "d_cutoff") {
          if (!x.is_number() || !(x.get<double>() >= 0 && x.get<double>() <= 1000) || (k != "beta" && x.get<double>() == 0))
            bad(text, key, k + " must be a number in 0..1000 (cutoffs above 0)");
          (k == "min_cutoff" ? e.min_cutoff : k == "beta" ? e.beta : e.d_cutoff) = x.get<double>();
        } else {
          bad(text, key, "\"" + k + "\" is not one of filter, min_cutoff, beta, d_cutoff");
        }
      }
      s.smoothing = e;
    } else if (key == "monitor") {
      if (!v.is_string()) bad(text, key, "must be the monitor's output name as xrandr lists it (\"DP-1\")");
      const std::string m = v.get<std::string>();
      if (m.empty() || m.size() > 63 ||
          std::any_of(m.begin(), m.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
        bad(text, key, "must be 1-63 printable characters (the output name, \"DP-1\")");
      s.monitor = m;
    } else if (key == "pad") {
      if (!v.is_object()) bad(text, key, "must be an object of control: action (\"button 1\": \"undo\")");
      for (const auto& [control, action] : v.items()) {
        const auto c = pad_control(control);
        if (!c)
          bad(text, key, "\"" + control + "\" is not a control (button N, key z, key F17, key 0x1d, dial N, ring N, strip N)");
        if (!action.is_string()) bad(text, key, control + ": the action must be a string");
        const std::string a = action.get<std::string>();
        const bool turns = c->kind != PadControlName::button;
        const auto& names = turns ? std::vector<std::string_view>(kPadTurnActions.begin(), kPadTurnActions.end())
                                  : std::vector<std::string_view>(kPadButtonActions.begin(), kPadButtonActions.end());
        if (std::find(names.begin(), names.end(), a) == names.end()) {
          std::string list;
          for (auto n : names) list += (list.empty() ? "" : ", ") + std::string(n);
          bad(text, key, fmt::format("{}: \"{}\" is not an action of a {} ({})", control, a, turns ? "dial, ring or strip" : "button", list));
        }
        s.pad[control] = a;
      }
    } else if (key == "comment" || key.rfind("_", 0) == 0) {
      // free text for the user
    } else {
      bad(text, key, "not a setting (pressure_curve, tip_threshold, worn_tip_offset, area, rotation, left_handed, smoothing, monitor, pad)");
    }
  }
  return s;
}

std::string settings_json(const PenSettings& s) {
  json j;
  j["pressure_curve"] = s.pressure_curve;
  if (s.tip_threshold) j["tip_threshold"] = *s.tip_threshold;
  j["worn_tip_offset"] = s.worn_tip_offset;
  j["area"] = s.area;
  j["rotation"] = s.rotation;
  j["left_handed"] = s.left_handed;
  if (s.smoothing)
    j["smoothing"] = {{"filter", "one-euro"}, {"min_cutoff", s.smoothing->min_cutoff}, {"beta", s.smoothing->beta},
                      {"d_cutoff", s.smoothing->d_cutoff}};
  if (!s.monitor.empty()) j["monitor"] = s.monitor;
  if (!s.pad.empty()) j["pad"] = s.pad;
  return j.dump();
}

std::optional<std::string> settings_file(const std::string& dir, std::uint16_t vid, std::uint16_t pid) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const std::string& name : {fmt::format("{:04x}-{:04x}.json", vid, pid), std::string("default.json")}) {
    const fs::path p = fs::path(dir) / name;
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  return std::nullopt;
}

std::string default_settings_dir() {
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x) return std::string(x) + "/sketchd";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.config/sketchd";
  return ".config/sketchd";
}

double apply_pressure_curve(const std::array<double, 4>& c, double p) {
  if (!(p > 0)) return 0;  // the ends are fixed points (and NaN reads as no pressure)
  if (p >= 1) return 1;
  const double x1 = c[0] / 100, y1 = c[1] / 100, x2 = c[2] / 100, y2 = c[3] / 100;
  auto bez = [](double a, double b, double t) {  // P0 = 0, P3 = 1
    const double u = 1 - t;
    return 3 * u * u * t * a + 3 * u * t * t * b + t * t * t;
  };
  // x(t) is non-decreasing for control x in [0,1]: bisection to below 1e-12.
  double lo = 0, hi = 1;
  for (int k = 0; k < 48; ++k) {
    const double mid = 0.5 * (lo + hi);
    (bez(x1, x2, mid) < p ? lo : hi) = mid;
  }
  return std::clamp(bez(y1, y2, 0.5 * (lo + hi)), 0.0, 1.0);
}

Mapped map_point(const PenSettings& s, double x, double y, double tx, double ty) {
  Mapped m;
  const auto& a = s.area;
  double u = (x - a[0]) / (a[2] - a[0]), v = (y - a[1]) / (a[3] - a[1]);
  if (u < 0 || u > 1 || v < 0 || v > 1) m.outside = true, u = std::clamp(u, 0.0, 1.0), v = std::clamp(v, 0.0, 1.0);
  // The tablet turned clockwise by `rotation`: what the user sees as right is the
  // tablet's down (90), its left (180), its up (270).
  switch ((s.rotation + (s.left_handed ? 180 : 0)) % 360) {
    case 90: m.x = 1 - v, m.y = u, m.tilt_x = -ty, m.tilt_y = tx; break;
    case 180: m.x = 1 - u, m.y = 1 - v, m.tilt_x = -tx, m.tilt_y = -ty; break;
    case 270: m.x = v, m.y = 1 - u, m.tilt_x = ty, m.tilt_y = -tx; break;
    default: m.x = u, m.y = v, m.tilt_x = tx, m.tilt_y = ty; break;
  }
  return m;
}

double OneEuroFilter::alpha(double cutoff, double dt) {
  const double tau = 1.0 / (2 * M_PI * cutoff);
  return 1.0 / (1.0 + tau / dt);
}

double OneEuroFilter::operator()(double x, std::int64_t t) {
  if (!have_ || t <= t_) {  // the first sample (or no time passed): nothing to filter against
    if (!have_) dx_ = 0;
    have_ = true, x_ = x, t_ = t;
    return x;
  }
  const double dt = static_cast<double>(t - t_) * 1e-6;
  const double a_d = alpha(p_.d_cutoff, dt);
  dx_ = a_d * ((x - x_) / dt) + (1 - a_d) * dx_;
  const double a = alpha(p_.min_cutoff + p_.beta * std::abs(dx_), dt);
  x_ = a * x + (1 - a) * x_;
  t_ = t;
  return x_;
}

}  // namespace sketch::hid
