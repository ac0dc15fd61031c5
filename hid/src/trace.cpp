#include "hid/trace.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <istream>
#include <ostream>
#include <string_view>

namespace sketch::hid {

void TraceDevice::add_event(std::int64_t t_us, std::span<const std::uint8_t> data,
                            std::uint32_t line) {
  TraceEvent e;
  e.t_us = t_us;
  e.offset = static_cast<std::uint32_t>(bytes.size());
  e.length = static_cast<std::uint16_t>(data.size());
  e.line = line;
  bytes.insert(bytes.end(), data.begin(), data.end());
  events.push_back(e);
}

std::size_t Trace::event_count() const {
  std::size_t n = 0;
  for (const auto& d : devices) n += d.events.size();
  return n;
}

TraceDevice* Trace::device(int index) {
  for (auto& d : devices)
    if (d.index == index) return &d;
  return nullptr;
}

namespace {

std::string_view strip(std::string_view s) {
  auto issp = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; };
  while (!s.empty() && issp(s.front())) s.remove_prefix(1);
  while (!s.empty() && issp(s.back())) s.remove_suffix(1);
  return s;
}

// Next whitespace-separated token.
std::string_view next_token(std::string_view& s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  std::size_t n = 0;
  while (n < s.size() && s[n] != ' ' && s[n] != '\t') ++n;
  std::string_view tok = s.substr(0, n);
  s.remove_prefix(n);
  return tok;
}

template <class T>
bool parse_int(std::string_view tok, T& out, int base = 10) {
  if (tok.empty()) return false;
  auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), out, base);
  return ec == std::errc() && ptr == tok.data() + tok.size();
}

class Reader {
 public:
  explicit Reader(const TraceReadOptions& o) : options_(o) {}

  std::optional<ParseError> line(std::string_view raw, std::uint32_t no) {
    line_no_ = no;
    std::string_view s = strip(raw);
    if (!s.empty() && s.front() == '#') {
      comment(strip(s.substr(1)));
      return std::nullopt;
    }
    if (s.empty()) return std::nullopt;
    if (s.size() < 2 || s[1] != ':') return std::nullopt;  // unknown: ignored
    const char kind = s[0];
    std::string_view rest = strip(s.substr(2));
    switch (kind) {
      case 'D': return on_device(rest);
      case 'R': return on_descriptor(rest);
      case 'N': current().name = std::string(rest); return std::nullopt;
      case 'P': current().phys = std::string(rest); return std::nullopt;
      case 'I': return on_info(rest);
      case 'E': return on_event(rest);
      default: return std::nullopt;  // B: (BPF data of the Rust recorder) and others
    }
  }

  Result<Trace> finish() {
    if (trace_.devices.empty()) return fail("no R: or E: lines: this is not a hid-recorder trace");
    return std::move(trace_);
  }

 private:
  ParseError fail(std::string why) const { return {line_no_, std::move(why)}; }

  TraceDevice& current() {
    if (!cur_) {
      if (TraceDevice* d = trace_.device(0)) {
        cur_ = d;
      } else {
        trace_.devices.emplace_back();
        cur_ = &trace_.devices.back();
      }
    }
    return *cur_;
  }

  std::optional<ParseError> on_device(std::string_view rest) {
    int idx = 0;
    if (!parse_int(rest, idx) || idx < 0 || idx > 4096) return fail("D: needs a device number");
    if (TraceDevice* d = trace_.device(idx)) {
      cur_ = d;
    } else {
      trace_.devices.emplace_back();
      trace_.devices.back().index = idx;
      // emplace_back may move the vector: refresh the pointer.
      cur_ = &trace_.devices.back();
    }
    return std::nullopt;
  }

  std::optional<ParseError> parse_bytes(std::string_view rest, const char* what,
                                        std::vector<std::uint8_t>& out) {
    std::string_view len_tok = next_token(rest);
    std::size_t declared = 0;
    if (!parse_int(len_tok, declared)) return fail(fmt::format("{} length \"{}\" is not a number", what, len_tok));
    if (declared > 65535) return fail(fmt::format("{} length {} is too large", what, declared));
    out.clear();
    while (true) {
      std::string_view tok = next_token(rest);
      if (tok.empty()) break;
      unsigned v = 0;
      if (tok.size() > 2 || !parse_int(tok, v, 16))
        return fail(fmt::format("{}: \"{}\" is not a hex byte", what, tok));
      out.push_back(static_cast<std::uint8_t>(v));
    }
    if (out.size() != declared)
      return fail(fmt::format("{} declares {} bytes but has {} (truncated line?)", what, declared,
                              out.size()));
    return std::nullopt;
  }

  std::optional<ParseError> on_descriptor(std::string_view rest) {
    TraceDevice& d = current();
    if (d.has_descriptor)
      return fail(fmt::format("second R: for device {} without a D: line between", d.index));
    if (auto e = parse_bytes(rest, "R:", d.descriptor)) return e;
    d.has_descriptor = true;
    return std::nullopt;
  }

  std::optional<ParseError> on_info(std::string_view rest) {
    std::uint32_t v[3];
    for (auto& x : v) {
      std::string_view tok = next_token(rest);
      if (!parse_int(tok, x, 16)) return fail(fmt::format("I: \"{}\" is not a hex number", tok));
    }
    if (v[1] > 0xffff || v[2] > 0xffff) return fail("I: vendor and product ids are 16-bit");
    TraceDevice& d = current();
    d.bus = v[0], d.vendor_id = v[1], d.product_id = v[2];
    return std::nullopt;
  }

  std::optional<ParseError> on_event(std::string_view rest) {
    TraceDevice& d = current();
    if (!d.has_descriptor && !options_.allow_missing_descriptor)
      return fail(fmt::format("E: before any R: for device {}", d.index));
    std::string_view ts = next_token(rest);
    auto dot = ts.find('.');
    std::int64_t sec = 0, usec = 0;
    if (dot == std::string_view::npos || !parse_int(ts.substr(0, dot), sec) ||
        !parse_int(ts.substr(dot + 1), usec) || ts.size() - dot - 1 > 6 || sec < 0 ||
        sec > 100'000'000'000LL)
      return fail(fmt::format("E: timestamp \"{}\" is not seconds.microseconds", ts));
    if (auto e = parse_bytes(rest, "E:", scratch_)) return e;
    d.add_event(sec * 1'000'000 + usec, scratch_, line_no_);
    return std::nullopt;
  }

  // "S C8: 13 03 70 ..." — a string descriptor recorded with the device. Anything that
  // does not parse exactly is an ordinary comment.
  void comment(std::string_view c) {
    if (c.size() < 4 || c[0] != 'S' || c[1] != ' ') return;
    c.remove_prefix(2);
    auto colon = c.find(':');
    if (colon == std::string_view::npos) return;
    int index = 0;
    if (!parse_int(c.substr(0, colon), index, 16) || index < 0 || index > 255) return;
    std::string_view rest = c.substr(colon + 1);
    std::vector<std::uint8_t> bytes;
    while (true) {
      std::string_view tok = next_token(rest);
      if (tok.empty()) break;
      unsigned v = 0;
      if (tok.size() > 2 || !parse_int(tok, v, 16)) return;
      bytes.push_back(static_cast<std::uint8_t>(v));
    }
    if (!bytes.empty()) current().strings[index] = std::move(bytes);
  }

  const TraceReadOptions& options_;
  Trace trace_;
  TraceDevice* cur_ = nullptr;
  std::uint32_t line_no_ = 0;
  std::vector<std::uint8_t> scratch_;
};

}  // namespace

Result<Trace> read_trace(std::istream& in, const TraceReadOptions& options) {
  Reader reader(options);
  std::string text;
  std::uint32_t no = 0;
  while (std::getline(in, text)) {
    ++no;
    if (text.find('\0') != std::string::npos) return ParseError{no, "binary data: not a text trace"};
    if (auto e = reader.line(text, no)) return *e;
  }
  if (in.bad()) return ParseError{no, "read error"};
  return reader.finish();
}

Result<Trace> read_trace_file(const std::string& path, const TraceReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return ParseError{0, "cannot open file"};
  return read_trace(in, options);
}

namespace {

void write_hex(std::ostream& out, std::span<const std::uint8_t> bytes) {
  std::string s;
  s.reserve(bytes.size() * 3);
  static const char* hex = "0123456789abcdef";
  for (std::uint8_t b : bytes) {
    s.push_back(' ');
    s.push_back(hex[b >> 4]);
    s.push_back(hex[b & 15]);
  }
  out << s;
}

}  // namespace

void write_trace_header(std::ostream& out, const DeviceDescription& d) {
  out << "# " << (d.name.empty() ? "unknown device" : d.name) << '\n';
  for (const auto& [index, bytes] : d.strings) {
    out << fmt::format("#   S {:02X}:", index);
    for (std::uint8_t b : bytes) out << fmt::format(" {:02X}", b);
    out << '\n';
  }
  out << "R: " << d.descriptor.size();
  write_hex(out, d.descriptor);
  out << '\n';
  out << "N: " << d.name << '\n';
  if (!d.phys.empty()) out << "P: " << d.phys << '\n';
  out << fmt::format("I: {:x} {:04x} {:04x}\n", d.bus.value_or(3), d.vendor_id.value_or(0), d.product_id.value_or(0));
}

void write_trace_event(std::ostream& out, std::int64_t t_us, std::span<const std::uint8_t> data) {
  const std::int64_t t = std::max<std::int64_t>(0, t_us);
  out << fmt::format("E: {:06d}.{:06d} {}", t / 1'000'000, t % 1'000'000, data.size());
  write_hex(out, data);
  out << '\n';
}

void write_trace(std::ostream& out, const Trace& trace) {
  const bool multi = trace.devices.size() > 1;
  for (const auto& d : trace.devices) {
    if (multi) out << "D: " << d.index << '\n';
    write_trace_header(out, d);
  }
  // Merge events of all devices by time, stable per device.
  struct Ref {
    std::int64_t t;
    std::size_t dev, ev;
  };
  std::vector<Ref> order;
  order.reserve(trace.event_count());
  for (std::size_t i = 0; i < trace.devices.size(); ++i)
    for (std::size_t k = 0; k < trace.devices[i].events.size(); ++k)
      order.push_back({trace.devices[i].events[k].t_us, i, k});
  std::stable_sort(order.begin(), order.end(), [](const Ref& a, const Ref& b) { return a.t < b.t; });
  std::size_t last_dev = multi ? trace.devices.size() : 0;
  for (const Ref& r : order) {
    const TraceDevice& d = trace.devices[r.dev];
    if (multi && r.dev != last_dev) out << "D: " << d.index << '\n';
    last_dev = r.dev;
    const TraceEvent& e = d.events[r.ev];
    write_trace_event(out, e.t_us, d.data(e));
  }
}

}  // namespace sketch::hid
