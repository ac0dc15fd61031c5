#include "sketch/wire.hpp"

#include <algorithm>
#include <bit>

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
void Writer::device(const Device& m) {
  auto at = begin(Type::device);
  put(m.device), put(m.vendor_id), put(m.product_id), put(m.width_mm), put(m.height_mm);
  put(m.x_max), put(m.y_max), put(m.pressure_max);
  const std::size_t n = std::min<std::size_t>(m.name.size(), 255);
  put(static_cast<std::uint16_t>(n));
  buf_.insert(buf_.end(), m.name.begin(), m.name.begin() + static_cast<long>(n));
  end(at);
}
void Writer::device_removed(const DeviceRemoved& m) {
  auto at = begin(Type::device_removed);
  put(m.device);
  end(at);
}
void Writer::sample(const Sample& m) {
  auto at = begin(Type::sample);
  put(m.device), put(m.stroke), put(m.seq), put(m.t_us), put(m.x), put(m.y), put(m.pressure);
  put(m.pressure_raw), put(m.tilt_x), put(m.tilt_y), put(m.buttons), put(m.tool);
  put(std::uint8_t(0)), put(std::uint16_t(0)), put(m.flags);
  end(at);
}
void Writer::stroke_begin(const StrokeBegin& m) {
  auto at = begin(Type::stroke_begin);
  put(m.device), put(m.stroke), put(m.t_us);
  end(at);
}
void Writer::stroke_end(const StrokeEnd& m) {
  auto at = begin(Type::stroke_end);
  put(m.device), put(m.stroke), put(m.t_us), put(m.reason), put(std::uint8_t(0)), put(std::uint16_t(0));
  end(at);
}
void Writer::dropped(const Dropped& m) {
  auto at = begin(Type::dropped);
  put(m.count);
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
std::optional<Device> read_device(const Record& r) {
  Device m;
  std::uint16_t n;
  Reader in(r.body);
  if (!is(r, Type::device) || !in.get(m.device) || !in.get(m.vendor_id) || !in.get(m.product_id) ||
      !in.get(m.width_mm) || !in.get(m.height_mm) || !in.get(m.x_max) || !in.get(m.y_max) ||
      !in.get(m.pressure_max) || !in.get(n))
    return std::nullopt;
  auto rest = in.rest();
  if (rest.size() < n) return std::nullopt;
  m.name.assign(rest.begin(), rest.begin() + n);
  return m;
}
std::optional<DeviceRemoved> read_device_removed(const Record& r) {
  DeviceRemoved m;
  Reader in(r.body);
  if (!is(r, Type::device_removed) || !in.get(m.device)) return std::nullopt;
  return m;
}
std::optional<Sample> read_sample(const Record& r) {
  Sample m;
  std::uint8_t pad8;
  std::uint16_t pad16;
  Reader in(r.body);
  if (!is(r, Type::sample) || !in.get(m.device) || !in.get(m.stroke) || !in.get(m.seq) || !in.get(m.t_us) ||
      !in.get(m.x) || !in.get(m.y) || !in.get(m.pressure) || !in.get(m.pressure_raw) || !in.get(m.tilt_x) ||
      !in.get(m.tilt_y) || !in.get(m.buttons) || !in.get(m.tool) || !in.get(pad8) || !in.get(pad16) ||
      !in.get(m.flags))
    return std::nullopt;
  return m;
}
std::optional<StrokeBegin> read_stroke_begin(const Record& r) {
  StrokeBegin m;
  Reader in(r.body);
  if (!is(r, Type::stroke_begin) || !in.get(m.device) || !in.get(m.stroke) || !in.get(m.t_us)) return std::nullopt;
  return m;
}
std::optional<StrokeEnd> read_stroke_end(const Record& r) {
  StrokeEnd m;
  Reader in(r.body);
  if (!is(r, Type::stroke_end) || !in.get(m.device) || !in.get(m.stroke) || !in.get(m.t_us) || !in.get(m.reason))
    return std::nullopt;
  return m;
}
std::optional<Dropped> read_dropped(const Record& r) {
  Dropped m;
  Reader in(r.body);
  if (!is(r, Type::dropped) || !in.get(m.count)) return std::nullopt;
  return m;
}

}  // namespace sketch::wire
