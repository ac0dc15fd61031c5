#include "sketch/session.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <istream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>

namespace sketch {

std::string located(std::string_view file, std::size_t line, std::string_view reason) {
  return line > 0 ? fmt::format("{}:{}: {}", file, line, reason) : fmt::format("{}: {}", file, reason);
}

InputError::InputError(std::string file, std::size_t line, const std::string& reason)
    : std::runtime_error(located(file, line, reason)), file_(std::move(file)), line_(line), reason_(reason) {}

const DeviceInfo* Session::device(int id) const {
  for (const auto& d : devices)
    if (d.id == id) return &d;
  return nullptr;
}

// ---------------------------------------------------------------------------------------
// The recorder

Stroke& SessionRecorder::stroke_for(int device, int id, std::int64_t t_us, Tool tool) {
  const std::pair key{device, id};
  if (auto it = open_.find(key); it != open_.end()) return session_.strokes[it->second];
  Stroke s;
  s.device = device;
  s.id = id;
  s.phase = phase_;
  s.tool = tool;
  s.t_begin_us = s.t_end_us = t_us;
  session_.strokes.push_back(std::move(s));
  open_[key] = seen_[key] = session_.strokes.size() - 1;
  return session_.strokes.back();
}

std::optional<std::string> SessionRecorder::add(const Event& event) {
  struct Visitor {
    SessionRecorder& r;
    std::optional<std::string> operator()(const DeviceInfo& d) const {
      for (auto& old : r.session_.devices)
        if (old.id == d.id) return old = d, std::nullopt;
      r.session_.devices.push_back(d);
      return std::nullopt;
    }
    std::optional<std::string> operator()(const DeviceRemoved&) const { return std::nullopt; }
    std::optional<std::string> operator()(const PhaseChange& p) const {
      r.phase_ = p.phase;
      r.any_marker_ = true;
      return std::nullopt;
    }
    std::optional<std::string> operator()(const StrokeBegin& b) const {
      if (r.open_.count({b.device, b.stroke})) return fmt::format("stroke {} begins twice", b.stroke);
      r.stroke_for(b.device, b.stroke, b.t_us, Tool::pen);
      return std::nullopt;
    }
    std::optional<std::string> operator()(const StrokeEnd& e) const {
      auto it = r.open_.find({e.device, e.stroke});
      if (it == r.open_.end()) return fmt::format("stroke_end for stroke {} that is not open", e.stroke);
      Stroke& s = r.session_.strokes[it->second];
      s.t_end_us = e.t_us;
      s.ended = true;
      s.end_reason = e.reason;
      r.open_.erase(it);
      return std::nullopt;
    }
    std::optional<std::string> operator()(const Sample& s) const {
      if (!s.stroke) {
        ++r.session_.hover_samples;
        return std::nullopt;
      }
      const std::pair key{s.device, *s.stroke};
      if (!r.open_.count(key) && r.seen_.count(key))
        return fmt::format("sample for stroke {} after its stroke_end", *s.stroke);
      Stroke& st = r.stroke_for(s.device, *s.stroke, s.t_us, s.tool);
      if (st.samples.empty()) st.tool = s.tool;
      st.t_end_us = s.t_us;
      st.samples.push_back(s);
      ++r.samples_;
      return std::nullopt;
    }
    std::optional<std::string> operator()(const Proximity&) const { return std::nullopt; }
    std::optional<std::string> operator()(const PadEvent& p) const {
      r.session_.pad_events.push_back(p);
      return std::nullopt;
    }
    std::optional<std::string> operator()(const Dropped& d) const {
      if (d.device) ++r.overruns_;
      else r.dropped_ += d.count;
      return std::nullopt;
    }
  };
  return std::visit(Visitor{*this}, event);
}

Session SessionRecorder::finish() {
  Session s = std::move(session_);
  if (!any_marker_)
    for (std::size_t i = 0; i < s.strokes.size(); ++i) s.strokes[i].phase = i == 0 ? Phase::silhouette : Phase::shading;
  *this = SessionRecorder{};
  return s;
}

// ---------------------------------------------------------------------------------------
// Reading

namespace {

using nlohmann::json;

struct LineReader {
  const std::string& file;
  std::size_t line;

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

  std::int64_t integer(const json& obj, const char* key, bool required, std::int64_t fallback = 0) const {
    auto it = obj.find(key);
    if (it == obj.end() || it->is_null()) {
      if (required) fail(fmt::format("record has no \"{}\"", key));
      return fallback;
    }
    if (!it->is_number_integer()) fail(fmt::format("\"{}\" is not an integer", key));
    return it->get<std::int64_t>();
  }

  std::uint64_t u64(const json& obj, const char* key, bool required) const {
    auto it = obj.find(key);
    if (it == obj.end() || it->is_null()) {
      if (required) fail(fmt::format("record has no \"{}\"", key));
      return 0;
    }
    if (it->is_number_unsigned()) return it->get<std::uint64_t>();
    if (it->is_number_integer() && it->get<std::int64_t>() >= 0) return static_cast<std::uint64_t>(it->get<std::int64_t>());
    fail(fmt::format("\"{}\" is not a 64-bit count", key));
  }

  std::uint32_t u32(const json& obj, const char* key, const char* what) const {
    const auto v = integer(obj, key, false);
    if (v < 0 || v > 0xffffffffLL) fail(fmt::format("\"{}\" is not {}", key, what));
    return static_cast<std::uint32_t>(v);
  }

  double in_range(double v, const char* key, double lo, double hi) const {
    if (v < lo || v > hi) fail(fmt::format("\"{}\" = {} is outside [{}, {}]", key, v, lo, hi));
    return v;
  }

  std::string text(const json& obj, const char* key, const char* record) const {
    auto it = obj.find(key);
    if (it == obj.end() || !it->is_string()) fail(fmt::format("{} record has no string \"{}\"", record, key));
    return it->get<std::string>();
  }
};

DeviceInfo read_device(const LineReader& r, const json& obj) {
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
  d.x_max = r.integer(obj, "x_max", false);
  d.y_max = r.integer(obj, "y_max", false);
  if (auto it = obj.find("protocol"); it != obj.end() && it->is_string()) d.protocol = *it;
  if (auto it = obj.find("ranges_estimated"); it != obj.end() && it->is_boolean()) d.ranges_estimated = *it;
  auto count = [&](const char* key) {
    const std::int64_t v = r.integer(obj, key, false);
    if (v < 0 || v > 255) r.fail(fmt::format("{} must be 0-255", key));
    return static_cast<int>(v);
  };
  d.pen_buttons = count("pen_buttons"), d.pad_buttons = count("pad_buttons");
  d.pad_wheels = count("pad_wheels"), d.pad_strips = count("pad_strips");
  if (auto it = obj.find("monitor"); it != obj.end()) {
    if (!it->is_string() || it->get<std::string>().size() > 63) r.fail("\"monitor\" must be an output name of at most 63 bytes");
    d.monitor = *it;
  }
  return d;
}

Sample read_sample(const LineReader& r, const json& obj) {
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
  s.buttons = r.u32(obj, "buttons", "a 32-bit mask");
  if (auto it = obj.find("tool"); it != obj.end()) {
    const auto tool = it->is_string() ? parse_tool(it->get<std::string>()) : std::nullopt;
    if (!tool) r.fail("\"tool\" must be \"pen\" or \"eraser\"");
    s.tool = *tool;
  }
  s.pressure_raw = r.u32(obj, "pressure_raw", "a 32-bit count");
  s.flags = r.u32(obj, "flags", "a 32-bit mask");
  if (s.flags & kSmoothed) {
    s.raw_x = r.in_range(r.number(obj, "raw_x", true), "raw_x", 0.0, 1.0);
    s.raw_y = r.in_range(r.number(obj, "raw_y", true), "raw_y", 0.0, 1.0);
  }
  if (s.flags & kDistance) s.distance = r.in_range(r.number(obj, "distance", true), "distance", 0.0, 1.0);
  if (s.flags & kToolId) {
    s.tool_serial = r.u64(obj, "tool_serial", true);
    s.tool_type = r.u32(obj, "tool_type", "a 32-bit id");
  }
  return s;
}

// One line → the event it records; nullopt for the header and for unknown record types
// (forward compatibility).
std::optional<Event> parse_record(const LineReader& r, const json& obj, const std::string& type) {
  if (type == "session") {
    auto v = r.integer(obj, "version", false, 1);
    if (v != 1) r.fail(fmt::format("session version {} is not supported (this reader: 1)", v));
    return std::nullopt;
  }
  if (type == "device") return read_device(r, obj);
  if (type == "phase") {
    const std::string name = r.text(obj, "phase", "phase");
    const auto phase = parse_phase(name);
    if (!phase) r.fail(fmt::format("unknown phase \"{}\" (silhouette or shading)", name));
    return PhaseChange{*phase};
  }
  if (type == "stroke_begin")
    return StrokeBegin{static_cast<int>(r.integer(obj, "device", false)), static_cast<int>(r.integer(obj, "stroke", true)),
                       r.integer(obj, "t_us", false)};
  if (type == "stroke_end") {
    StrokeEnd e{static_cast<int>(r.integer(obj, "device", false)), static_cast<int>(r.integer(obj, "stroke", true)),
                r.integer(obj, "t_us", false)};
    // A reason this reader does not know (a newer writer) reads as the plain default.
    if (auto it = obj.find("reason"); it != obj.end() && it->is_string())
      e.reason = parse_stroke_end_reason(it->get<std::string>()).value_or(StrokeEndReason::tip_up);
    return e;
  }
  if (type == "sample") return read_sample(r, obj);
  if (type == "pad") {
    PadEvent p;
    p.device = static_cast<int>(r.integer(obj, "device", false));
    p.t_us = r.integer(obj, "t_us", false);
    const std::string name = r.text(obj, "control", "pad");
    const auto control = parse_pad_control(name);
    if (!control) r.fail(fmt::format("unknown pad control \"{}\" (button, ring, strip or dial)", name));
    p.control = *control;
    p.index = static_cast<int>(r.integer(obj, "index", false));
    p.value = static_cast<std::int32_t>(r.integer(obj, "value", false));
    p.max = static_cast<std::int32_t>(r.integer(obj, "max", false));
    return p;
  }
  return std::nullopt;
}

}  // namespace

Session read_session(std::istream& in, const std::string& name) {
  SessionRecorder recorder;
  std::string text;
  std::size_t line_no = 0;
  // Strokes whose stroke_end gave no reason (older files, drawings saved by the viewer):
  // they ended, and nobody said why.
  std::set<std::pair<int, int>> unexplained;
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
    const auto event = parse_record(r, obj, type_it->get<std::string>());
    if (!event) continue;
    if (auto problem = recorder.add(*event)) r.fail(*problem);
    if (const auto* end = std::get_if<StrokeEnd>(&*event); end && !obj.contains("reason"))
      unexplained.emplace(end->device, end->stroke);
  }
  if (in.bad()) throw InputError(name, 0, "read error");
  Session s = recorder.finish();
  for (Stroke& st : s.strokes)
    if (unexplained.count({st.device, st.id}))
      st.end_reason.reset();
  return s;
}

Session read_session_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  return read_session(in, path);
}

// ---------------------------------------------------------------------------------------
// Writing

std::string session_header_json() { return R"({"type":"session","version":1})"; }

namespace {

std::string device_json(const DeviceInfo& d) {
  nlohmann::ordered_json j = {{"type", "device"},         {"device", d.id},
                              {"name", d.name},           {"vendor_id", d.vendor_id},
                              {"product_id", d.product_id}};
  if (d.width_mm && d.height_mm) {
    j["width_mm"] = *d.width_mm;
    j["height_mm"] = *d.height_mm;
  }
  j["max_pressure"] = d.max_pressure;
  if (d.x_max > 0 && d.y_max > 0) {
    j["x_max"] = d.x_max;
    j["y_max"] = d.y_max;
  }
  if (!d.protocol.empty()) j["protocol"] = d.protocol;
  if (d.ranges_estimated) j["ranges_estimated"] = true;
  if (d.pen_buttons > 0) j["pen_buttons"] = d.pen_buttons;
  if (d.pad_buttons > 0) j["pad_buttons"] = d.pad_buttons;
  if (d.pad_wheels > 0) j["pad_wheels"] = d.pad_wheels;
  if (d.pad_strips > 0) j["pad_strips"] = d.pad_strips;
  if (!d.monitor.empty()) j["monitor"] = d.monitor;
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::string sample_json(const Sample& s) {
  std::string stroke = s.stroke ? fmt::format("{}", *s.stroke) : "null";
  std::string out = fmt::format(
      R"({{"type":"sample","device":{},"stroke":{},"seq":{},"t_us":{},"x":{},"y":{},"pressure":{},"tilt_x":{},"tilt_y":{},"buttons":{},"tool":"{}")",
      s.device, stroke, s.seq, s.t_us, s.x, s.y, s.pressure, s.tilt_x, s.tilt_y, s.buttons, to_string(s.tool));
  // The raw pressure and the state flags, where they say something.
  if (s.pressure_raw) out += fmt::format(R"(,"pressure_raw":{})", s.pressure_raw);
  if (s.flags) out += fmt::format(R"(,"flags":{})", s.flags);
  if (s.flags & kSmoothed) out += fmt::format(R"(,"raw_x":{},"raw_y":{})", s.raw_x, s.raw_y);
  if (s.flags & kDistance) out += fmt::format(R"(,"distance":{})", s.distance);
  if (s.flags & kToolId) out += fmt::format(R"(,"tool_serial":{},"tool_type":{})", s.tool_serial, s.tool_type);
  out += '}';
  return out;
}

}  // namespace

std::string record_json(const Event& event) {
  struct Visitor {
    std::string operator()(const DeviceInfo& d) const { return device_json(d); }
    std::string operator()(const DeviceRemoved& d) const {
      return fmt::format(R"({{"type":"device_removed","device":{}}})", d.device);
    }
    std::string operator()(const Sample& s) const { return sample_json(s); }
    std::string operator()(const StrokeBegin& b) const {
      return fmt::format(R"({{"type":"stroke_begin","device":{},"stroke":{},"t_us":{}}})", b.device, b.stroke, b.t_us);
    }
    std::string operator()(const StrokeEnd& e) const {
      return fmt::format(R"({{"type":"stroke_end","device":{},"stroke":{},"t_us":{},"reason":"{}"}})", e.device,
                         e.stroke, e.t_us, to_string(e.reason));
    }
    std::string operator()(const Proximity& p) const {
      return fmt::format(R"({{"type":"proximity","device":{},"t_us":{},"in":{}}})", p.device, p.t_us, p.in);
    }
    std::string operator()(const PadEvent& p) const {
      return fmt::format(R"({{"type":"pad","device":{},"t_us":{},"control":"{}","index":{},"value":{},"max":{}}})",
                         p.device, p.t_us, to_string(p.control), p.index, p.value, p.max);
    }
    std::string operator()(const PhaseChange& p) const {
      return fmt::format(R"({{"type":"phase","phase":"{}"}})", to_string(p.phase));
    }
    std::string operator()(const Dropped& d) const {
      return d.device ? fmt::format(R"({{"type":"dropped","count":{},"device":{}}})", d.count, d.device)
                      : fmt::format(R"({{"type":"dropped","count":{}}})", d.count);
    }
  };
  return std::visit(Visitor{}, event);
}

void write_session(std::ostream& out, const Session& session) {
  out << session_header_json() << '\n';
  for (const auto& d : session.devices) out << record_json(d) << '\n';
  std::optional<Phase> phase;
  for (const auto& st : session.strokes) {
    if (phase != st.phase) {
      out << record_json(PhaseChange{st.phase}) << '\n';
      phase = st.phase;
    }
    out << record_json(StrokeBegin{st.device, st.id, st.t_begin_us}) << '\n';
    for (const auto& s : st.samples) out << record_json(s) << '\n';
    if (st.end_reason) {
      out << record_json(StrokeEnd{st.device, st.id, st.t_end_us, *st.end_reason}) << '\n';
    } else {  // a stroke whose end nobody explained (a drawing made in the viewer)
      out << fmt::format(R"({{"type":"stroke_end","device":{},"stroke":{},"t_us":{}}})", st.device, st.id, st.t_end_us)
          << '\n';
    }
  }
  for (const auto& p : session.pad_events) out << record_json(p) << '\n';
}

}  // namespace sketch
