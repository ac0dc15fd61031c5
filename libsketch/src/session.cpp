#include "sketch/session.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <istream>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>

namespace sketch {

const char* to_string(Tool tool) { return tool == Tool::eraser ? "eraser" : "pen"; }
const char* to_string(Phase phase) {
  return phase == Phase::shading ? "shading" : "silhouette";
}

const DeviceInfo* Session::device(int id) const {
  for (const auto& d : devices)
    if (d.id == id) return &d;
  return nullptr;
}

InputError::InputError(std::string file, int line, const std::string& what)
    : std::runtime_error(line > 0 ? fmt::format("{}:{}: {}", file, line, what)
                                  : fmt::format("{}: {}", file, what)),
      file_(std::move(file)),
      line_(line) {}

namespace {

using nlohmann::json;

struct LineReader {
  const std::string& file;
  int line;

  [[noreturn]] void fail(const std::string& what) const { throw InputError(file, line, what); }

  double number(const json& obj, const char* key, bool required, double fallback = 0.0) const {
    auto it = obj.find(key);
    if (it == obj.end() || it->is_null()) {
      if (required) fail(fmt::format("record has no \"{}\"", key));
      return fallback;
    }
    if (!it->is_number()) fail(fmt::format("\"{}\" is not a number", key));
    double v = it->get<double>();
    if (!std::isfinite(v)) fail(fmt::format("\"{}\" is not finite", key));
    return v;
  }

  std::int64_t integer(const json& obj, const char* key, bool required,
                       std::int64_t fallback = 0) const {
    auto it = obj.find(key);
    if (it == obj.end() || it->is_null()) {
      if (required) fail(fmt::format("record has no \"{}\"", key));
      return fallback;
    }
    if (!it->is_number_integer()) fail(fmt::format("\"{}\" is not an integer", key));
    return it->get<std::int64_t>();
  }

  double in_range(double v, const char* key, double lo, double hi) const {
    if (v < lo || v > hi) fail(fmt::format("\"{}\" = {} is outside [{}, {}]", key, v, lo, hi));
    return v;
  }
};

struct StrokeKey {
  int device, stroke;
  auto operator<=>(const StrokeKey&) const = default;
};

}  // namespace

Session read_session(std::istream& in, const std::string& name) {
  Session session;
  std::map<StrokeKey, std::size_t> open;  // stroke → index into session.strokes
  std::map<StrokeKey, std::size_t> seen;
  bool any_marker = false;
  Phase phase = Phase::silhouette;
  std::string text;
  int line_no = 0;

  auto stroke_for = [&](int device, int id, std::int64_t t_us, Tool tool) -> Stroke& {
    StrokeKey key{device, id};
    if (auto it = open.find(key); it != open.end()) return session.strokes[it->second];
    Stroke s;
    s.device = device;
    s.id = id;
    s.phase = phase;
    s.tool = tool;
    s.t_begin_us = s.t_end_us = t_us;
    session.strokes.push_back(std::move(s));
    open[key] = seen[key] = session.strokes.size() - 1;
    return session.strokes.back();
  };

  while (std::getline(in, text)) {
    ++line_no;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.find_first_not_of(" \t") == std::string::npos) continue;
    LineReader r{name, line_no};
    json obj = json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (obj.is_discarded()) r.fail("invalid JSON");
    if (!obj.is_object()) r.fail("record is not a JSON object");
    auto type_it = obj.find("type");
    if (type_it == obj.end() || !type_it->is_string()) r.fail("record has no string \"type\"");
    const std::string type = type_it->get<std::string>();

    if (type == "session") {
      auto v = r.integer(obj, "version", false, 1);
      if (v != 1) r.fail(fmt::format("session version {} is not supported (this reader: 1)", v));
    } else if (type == "device") {
      DeviceInfo d;
      d.id = static_cast<int>(r.integer(obj, "device", true));
      if (auto it = obj.find("name"); it != obj.end() && it->is_string()) d.name = *it;
      d.vendor_id = static_cast<int>(r.integer(obj, "vendor_id", false));
      d.product_id = static_cast<int>(r.integer(obj, "product_id", false));
      if (obj.contains("width_mm") && obj.contains("height_mm")) {
        double w = r.number(obj, "width_mm", true), h = r.number(obj, "height_mm", true);
        if (w <= 0 || h <= 0) r.fail("width_mm and height_mm must be positive");
        d.width_mm = w;
        d.height_mm = h;
      }
      d.max_pressure = static_cast<int>(r.integer(obj, "max_pressure", false));
      if (auto* old = const_cast<DeviceInfo*>(session.device(d.id)))
        *old = d;
      else
        session.devices.push_back(d);
    } else if (type == "phase") {
      auto it = obj.find("phase");
      if (it == obj.end() || !it->is_string()) r.fail("phase record has no string \"phase\"");
      if (*it == "silhouette")
        phase = Phase::silhouette;
      else if (*it == "shading")
        phase = Phase::shading;
      else
        r.fail(fmt::format("unknown phase \"{}\" (silhouette or shading)",
                           it->get<std::string>()));
      any_marker = true;
    } else if (type == "stroke_begin") {
      int device = static_cast<int>(r.integer(obj, "device", false));
      int id = static_cast<int>(r.integer(obj, "stroke", true));
      auto t = r.integer(obj, "t_us", false);
      if (open.count({device, id})) r.fail(fmt::format("stroke {} begins twice", id));
      stroke_for(device, id, t, Tool::pen);
    } else if (type == "stroke_end") {
      int device = static_cast<int>(r.integer(obj, "device", false));
      int id = static_cast<int>(r.integer(obj, "stroke", true));
      auto t = r.integer(obj, "t_us", false);
      auto it = open.find({device, id});
      if (it == open.end()) r.fail(fmt::format("stroke_end for stroke {} that is not open", id));
      Stroke& s = session.strokes[it->second];
      s.t_end_us = t;
      s.ended = true;
      open.erase(it);
    } else if (type == "sample") {
      Sample s;
      s.device = static_cast<int>(r.integer(obj, "device", false));
      if (auto it = obj.find("stroke"); it != obj.end() && !it->is_null())
        s.stroke = static_cast<int>(r.integer(obj, "stroke", true));
      s.seq = static_cast<std::uint64_t>(r.integer(obj, "seq", false));
      s.t_us = r.integer(obj, "t_us", false);
      s.x = r.in_range(r.number(obj, "x", true), "x", 0.0, 1.0);
      s.y = r.in_range(r.number(obj, "y", true), "y", 0.0, 1.0);
      s.pressure = r.in_range(r.number(obj, "pressure", false, 0.0), "pressure", 0.0, 1.0);
      s.tilt_x = r.in_range(r.number(obj, "tilt_x", false), "tilt_x", -90.0, 90.0);
      s.tilt_y = r.in_range(r.number(obj, "tilt_y", false), "tilt_y", -90.0, 90.0);
      auto buttons = r.integer(obj, "buttons", false);
      if (buttons < 0 || buttons > 0xffffffffLL) r.fail("\"buttons\" is not a 32-bit mask");
      s.buttons = static_cast<std::uint32_t>(buttons);
      if (auto it = obj.find("tool"); it != obj.end()) {
        if (*it == "pen")
          s.tool = Tool::pen;
        else if (*it == "eraser")
          s.tool = Tool::eraser;
        else
          r.fail("\"tool\" must be \"pen\" or \"eraser\"");
      }
      if (!s.stroke) {
        ++session.hover_samples;
        continue;
      }
      if (!open.count({s.device, *s.stroke}) && seen.count({s.device, *s.stroke}))
        r.fail(fmt::format("sample for stroke {} after its stroke_end", *s.stroke));
      Stroke& st = stroke_for(s.device, *s.stroke, s.t_us, s.tool);
      if (st.samples.empty()) st.tool = s.tool;
      st.t_end_us = s.t_us;
      st.samples.push_back(s);
    }
    // Unknown record types are ignored (forward compatibility).
  }
  if (in.bad()) throw InputError(name, 0, "read error");

  if (!any_marker) {
    for (std::size_t i = 0; i < session.strokes.size(); ++i)
      session.strokes[i].phase = i == 0 ? Phase::silhouette : Phase::shading;
  }
  return session;
}

Session read_session_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  return read_session(in, path);
}

std::string session_header_json() { return R"({"type":"session","version":1})"; }

std::string device_json(const DeviceInfo& d) {
  nlohmann::ordered_json j = {{"type", "device"},  {"device", d.id},
                      {"name", d.name},           {"vendor_id", d.vendor_id},
                      {"product_id", d.product_id}};
  if (d.width_mm && d.height_mm) {
    j["width_mm"] = *d.width_mm;
    j["height_mm"] = *d.height_mm;
  }
  j["max_pressure"] = d.max_pressure;
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::string stroke_begin_json(int device, int stroke, std::int64_t t_us) {
  return fmt::format(R"({{"type":"stroke_begin","device":{},"stroke":{},"t_us":{}}})", device,
                     stroke, t_us);
}

std::string stroke_end_json(int device, int stroke, std::int64_t t_us) {
  return fmt::format(R"({{"type":"stroke_end","device":{},"stroke":{},"t_us":{}}})", device,
                     stroke, t_us);
}

std::string sample_json(const Sample& s) {
  std::string stroke = s.stroke ? fmt::format("{}", *s.stroke) : "null";
  return fmt::format(
      R"({{"type":"sample","device":{},"stroke":{},"seq":{},"t_us":{},"x":{},"y":{},"pressure":{},"tilt_x":{},"tilt_y":{},"buttons":{},"tool":"{}"}})",
      s.device, stroke, s.seq, s.t_us, s.x, s.y, s.pressure, s.tilt_x, s.tilt_y, s.buttons,
      to_string(s.tool));
}

std::string phase_json(Phase phase) {
  return fmt::format(R"({{"type":"phase","phase":"{}"}})", to_string(phase));
}

void write_session(std::ostream& out, const Session& session) {
  out << session_header_json() << '\n';
  for (const auto& d : session.devices) out << device_json(d) << '\n';
  std::optional<Phase> phase;
  for (const auto& st : session.strokes) {
    if (phase != st.phase) {
      out << phase_json(st.phase) << '\n';
      phase = st.phase;
    }
    out << stroke_begin_json(st.device, st.id, st.t_begin_us) << '\n';
    for (const auto& s : st.samples) out << sample_json(s) << '\n';
    out << stroke_end_json(st.device, st.id, st.t_end_us) << '\n';
  }
}

}  // namespace sketch
