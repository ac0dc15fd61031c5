#include "proto/wire.hpp"

#include <algorithm>
#include <bit>
#include <climits>
#include <cstdint>

namespace sketch::wire {

static_assert(std::endian::native == std::endian::little, "the wire format is little-endian");

std::size_t Writer::begin(Type t) {
  if (buf_.capacity() == 0) buf_.reserve(128);  // a frame's records: one allocation
  const std::size_t at = buf_.size();
  put(static_cast<std::uint16_t>(t));
  put(std::uint16_t(0));  // length, patched by end()
  return at;
}

void Writer::end(std::size_t at) {
  const auto len = static_cast<std::uint16_t>(buf_.size() - at);
  std::memcpy(&buf_[at + 2], &len, 2);
}

void Writer::hello(const Hello& m) {
  auto at = begin(Type::hello);
  put(m.major), put(m.minor), put(m.features);
  end(at);
}
void Writer::welcome(const Welcome& m) {
  auto at = begin(Type::welcome);
  put(m.major), put(m.minor), put(m.features), put(m.clock), put(std::uint32_t(0)), put(m.now_us);
  end(at);
}
void Writer::error(const Error& m) {
  auto at = begin(Type::error);
  put(static_cast<std::uint16_t>(m.code)), put(std::uint16_t(0));
  const std::size_t n = std::min<std::size_t>(m.message.size(), 1024);
  buf_.insert(buf_.end(), m.message.begin(), m.message.begin() + static_cast<long>(n));
  end(at);
}
void Writer::event(const Event& e) {
  struct Visitor {
    Writer& w;
    void operator()(const DeviceInfo& m) const { w.device(m); }
    void operator()(const DeviceRemoved& m) const { w.device_removed(m); }
    void operator()(const Sample& m) const { w.sample(m); }
    void operator()(const StrokeBegin& m) const { w.stroke_begin(m); }
    void operator()(const StrokeEnd& m) const { w.stroke_end(m); }
    void operator()(const Proximity& m) const { w.proximity(m); }
    void operator()(const PadEvent& m) const { w.pad(m); }
    void operator()(const PhaseChange&) const {}  // a session-file record, never sent
    void operator()(const Dropped& m) const { w.dropped(m); }
  };
  std::visit(Visitor{*this}, e);
}
void Writer::device(const DeviceInfo& m) {
  auto at = begin(Type::device);
  auto i32 = [](std::int64_t v) { return static_cast<std::int32_t>(std::clamp<std::int64_t>(v, 0, INT32_MAX)); };
  put(static_cast<std::uint32_t>(m.id)), put(static_cast<std::uint16_t>(m.vendor_id));
  put(static_cast<std::uint16_t>(m.product_id));
  put(static_cast<float>(m.width_mm.value_or(0))), put(static_cast<float>(m.height_mm.value_or(0)));
  put(i32(m.x_max)), put(i32(m.y_max)), put(i32(m.max_pressure));
  const std::size_t n = std::min<std::size_t>(m.name.size(), 255);
  put(static_cast<std::uint16_t>(n));
  buf_.insert(buf_.end(), m.name.begin(), m.name.begin() + static_cast<long>(n));
  // 1.1: the protocol and the flags (bit 0: ranges estimated).
  const std::size_t np = std::min<std::size_t>(m.protocol.size(), 63);
  put(static_cast<std::uint8_t>(np));
  buf_.insert(buf_.end(), m.protocol.begin(), m.protocol.begin() + static_cast<long>(np));
  put(static_cast<std::uint8_t>(m.ranges_estimated ? 1 : 0));
  // 1.2: what the tablet has (one byte each, 0 unknown).
  for (int v : {m.pen_buttons, m.pad_buttons, m.pad_wheels, m.pad_strips}) put(static_cast<std::uint8_t>(std::clamp(v, 0, 255)));
  // 1.3: the monitor a pen display is mapped to (empty: none).
  const std::size_t nm = std::min<std::size_t>(m.monitor.size(), 63);
  put(static_cast<std::uint8_t>(nm));
  buf_.insert(buf_.end(), m.monitor.begin(), m.monitor.begin() + static_cast<long>(nm));
  end(at);
}
void Writer::device_removed(const DeviceRemoved& m) {
  auto at = begin(Type::device_removed);
  put(static_cast<std::uint32_t>(m.device));
  end(at);
}
void Writer::sample(const Sample& m) {
  auto at = begin(Type::sample);
  put(static_cast<std::uint32_t>(m.device)), put(static_cast<std::uint32_t>(m.stroke.value_or(0))), put(m.seq);
  put(m.t_us), put(m.x), put(m.y), put(m.pressure), put(m.pressure_raw);
  put(static_cast<float>(m.tilt_x)), put(static_cast<float>(m.tilt_y)), put(m.buttons);
  put(static_cast<std::uint8_t>(m.tool));
  put(std::uint8_t(0)), put(std::uint16_t(0)), put(m.flags);
  if (m.flags & kSmoothed) put(m.raw_x), put(m.raw_y);  // appended fields (minor 1.1)
  if (m.flags & kDistance) put(m.distance);            // minor 1.3
  if (m.flags & kToolId) put(m.tool_serial), put(m.tool_type);
  end(at);
}
void Writer::stroke_begin(const StrokeBegin& m) {
  auto at = begin(Type::stroke_begin);
  put(static_cast<std::uint32_t>(m.device)), put(static_cast<std::uint32_t>(m.stroke)), put(m.t_us);
  end(at);
}
void Writer::stroke_end(const StrokeEnd& m) {
  auto at = begin(Type::stroke_end);
  put(static_cast<std::uint32_t>(m.device)), put(static_cast<std::uint32_t>(m.stroke)), put(m.t_us);
  put(static_cast<std::uint8_t>(m.reason)), put(std::uint8_t(0)), put(std::uint16_t(0));
  end(at);
}
void Writer::proximity(const Proximity& m) {
  auto at = begin(Type::proximity);
  put(static_cast<std::uint32_t>(m.device)), put(m.t_us), put(static_cast<std::uint8_t>(m.in ? 1 : 0));
  put(std::uint8_t(0)), put(std::uint16_t(0));
  end(at);
}
void Writer::pad(const PadEvent& m) {
  auto at = begin(Type::pad);
  put(static_cast<std::uint32_t>(m.device)), put(m.t_us), put(static_cast<std::uint8_t>(m.control));
  put(std::uint8_t(0)), put(static_cast<std::uint16_t>(m.index)), put(m.value), put(m.max);
  end(at);
}
void Writer::dropped(const Dropped& m) {
  auto at = begin(Type::dropped);
  put(m.count);
  put(static_cast<std::uint32_t>(m.device));  // 1.4
  end(at);
}

bool records(std::span<const std::uint8_t> p, std::vector<Record>& out) {
  out.clear();
  std::size_t pos = 0;
  while (pos < p.size()) {
    if (p.size() - pos < 4) return false;
    std::uint16_t type, len;
    std::memcpy(&type, &p[pos], 2);
    std::memcpy(&len, &p[pos + 2], 2);
    if (len < 4 || len > p.size() - pos) return false;
    out.push_back({type, p.subspan(pos + 4, len - 4u)});
    pos += len;
  }
  return true;
}

namespace {

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> b) : b_(b) {}
  template <class T>
  bool get(T& v) {
    if (b_.size() - pos_ < sizeof(T)) return false;
    std::memcpy(&v, &b_[pos_], sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  std::span<const std::uint8_t> rest() const { return b_.subspan(pos_); }

 private:
  std::span<const std::uint8_t> b_;
  std::size_t pos_ = 0;
};

bool is(const Record& r, Type t) { return r.type == static_cast<std::uint16_t>(t); }

}  // namespace

std::optional<Hello> read_hello(const Record& r) {
  Hello m;
  Reader in(r.body);
  if (!is(r, Type::hello) || !in.get(m.major) || !in.get(m.minor) || !in.get(m.features)) return std::nullopt;
  return m;
}
std::optional<Welcome> read_welcome(const Record& r) {
  Welcome m;
  std::uint32_t reserved;
  Reader in(r.body);
  if (!is(r, Type::welcome) || !in.get(m.major) || !in.get(m.minor) || !in.get(m.features) || !in.get(m.clock) ||
      !in.get(reserved) || !in.get(m.now_us))
    return std::nullopt;
  return m;
}
std::optional<Error> read_error(const Record& r) {
  Error m;
  std::uint16_t code, reserved;
  Reader in(r.body);
  if (!is(r, Type::error) || !in.get(code) || !in.get(reserved)) return std::nullopt;
  m.code = static_cast<ErrorCode>(code);
  auto rest = in.rest();
  m.message.assign(rest.begin(), rest.end());
  return m;
}
std::optional<Event> read_event(const Record& r, bool& known) {
  Reader in(r.body);
  known = true;
  switch (static_cast<Type>(r.type)) {
    case Type::device: {
      DeviceInfo m;
      std::uint32_t id;
      std::uint16_t vid, pid, n;
      float w, h;
      std::int32_t xm, ym, pm;
      if (!in.get(id) || !in.get(vid) || !in.get(pid) || !in.get(w) || !in.get(h) || !in.get(xm) || !in.get(ym) ||
          !in.get(pm) || !in.get(n))
        return std::nullopt;
      auto rest = in.rest();
      if (rest.size() < n) return std::nullopt;
      m.id = static_cast<int>(id), m.vendor_id = vid, m.product_id = pid;
      if (w > 0 && h > 0) m.width_mm = w, m.height_mm = h;
      m.x_max = xm, m.y_max = ym, m.max_pressure = pm;
      m.name.assign(rest.begin(), rest.begin() + n);
      // 1.1 fields, when the daemon is new enough to send them.
      rest = rest.subspan(n);
      if (!rest.empty() && rest.size() >= 1u + rest[0] + 1u) {
        m.protocol.assign(rest.begin() + 1, rest.begin() + 1 + rest[0]);
        m.ranges_estimated = rest[1 + rest[0]] & 1;
        rest = rest.subspan(2u + rest[0]);
        if (rest.size() >= 4) {
          m.pen_buttons = rest[0], m.pad_buttons = rest[1], m.pad_wheels = rest[2], m.pad_strips = rest[3];
          rest = rest.subspan(4);
          // 1.3: the monitor (a length the record does not hold reads as none).
          if (!rest.empty() && rest.size() >= 1u + rest[0]) m.monitor.assign(rest.begin() + 1, rest.begin() + 1 + rest[0]);
        }
      }
      return m;
    }
    case Type::device_removed: {
      std::uint32_t id;
      if (!in.get(id)) return std::nullopt;
      return DeviceRemoved{static_cast<int>(id)};
    }
    case Type::sample: {
      Sample m;
      std::uint32_t device, stroke;
      float tx, ty;
      std::uint8_t tool, pad8;
      std::uint16_t pad16;
      if (!in.get(device) || !in.get(stroke) || !in.get(m.seq) || !in.get(m.t_us) || !in.get(m.x) || !in.get(m.y) ||
          !in.get(m.pressure) || !in.get(m.pressure_raw) || !in.get(tx) || !in.get(ty) || !in.get(m.buttons) ||
          !in.get(tool) || !in.get(pad8) || !in.get(pad16) || !in.get(m.flags))
        return std::nullopt;
      m.device = static_cast<int>(device);
      if (stroke) m.stroke = static_cast<int>(stroke);
      m.tilt_x = tx, m.tilt_y = ty;
      m.tool = tool == static_cast<std::uint8_t>(Tool::eraser) ? Tool::eraser : Tool::pen;
      // Appended fields the flags announce; a record without them (a writer that set the
      // flag but not the field) loses the flag, and what follows is not read.
      if ((m.flags & kSmoothed) && !(in.get(m.raw_x) && in.get(m.raw_y)))
        m.flags &= ~std::uint32_t(kSmoothed | kDistance | kToolId);
      if ((m.flags & kDistance) && !in.get(m.distance)) m.flags &= ~std::uint32_t(kDistance | kToolId);
      if ((m.flags & kToolId) && !(in.get(m.tool_serial) && in.get(m.tool_type))) m.flags &= ~std::uint32_t(kToolId);
      return m;
    }
    case Type::stroke_begin: {
      std::uint32_t device, stroke;
      StrokeBegin m;
      if (!in.get(device) || !in.get(stroke) || !in.get(m.t_us)) return std::nullopt;
      m.device = static_cast<int>(device), m.stroke = static_cast<int>(stroke);
      return m;
    }
    case Type::stroke_end: {
      std::uint32_t device, stroke;
      std::uint8_t reason;
      StrokeEnd m;
      if (!in.get(device) || !in.get(stroke) || !in.get(m.t_us) || !in.get(reason)) return std::nullopt;
      m.device = static_cast<int>(device), m.stroke = static_cast<int>(stroke);
      m.reason = static_cast<StrokeEndReason>(reason);
      return m;
    }
    case Type::proximity: {
      std::uint32_t device;
      std::uint8_t in_range;
      Proximity m;
      if (!in.get(device) || !in.get(m.t_us) || !in.get(in_range)) return std::nullopt;
      m.device = static_cast<int>(device), m.in = in_range != 0;
      return m;
    }
    case Type::pad: {
      std::uint32_t device;
      std::uint8_t control, pad8;
      std::uint16_t index;
      PadEvent m;
      if (!in.get(device) || !in.get(m.t_us) || !in.get(control) || !in.get(pad8) || !in.get(index) ||
          !in.get(m.value) || !in.get(m.max))
        return std::nullopt;
      m.device = static_cast<int>(device), m.control = static_cast<PadControl>(control), m.index = index;
      return m;
    }
    case Type::dropped: {
      Dropped m;
      if (!in.get(m.count)) return std::nullopt;
      std::uint32_t device = 0;
      if (in.rest().size() >= sizeof device) in.get(device);  // 1.4: the tablet, when a device's queue overflowed
      m.device = static_cast<int>(device);
      return m;
    }
    default: known = false; return std::nullopt;
  }
}

}  // namespace sketch::wire
