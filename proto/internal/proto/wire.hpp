// The sketchd binary protocol (docs/protocol.md): SOCK_SEQPACKET, one packet per hardware
// frame, each packet a sequence of records {u16 type, u16 length, fields...}, little-endian.
// Readers skip records of unknown type and fields beyond those they know (minor versions
// add fields at the end), so both sides can evolve. The events are the vocabulary's own
// types (sketch/events.hpp); only the handshake has messages of its own. Internal: the
// installed API is sketch/client.h.
#pragma once

#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sketch/events.hpp"

namespace sketch::wire {

constexpr std::uint16_t kMajor = 1, kMinor = 4;
constexpr std::size_t kMaxPacket = 65536;

enum class Type : std::uint16_t {
  hello = 0x01,           // client → daemon
  welcome = 0x02,         // daemon → client
  error = 0x03,           // daemon → client, then the daemon closes
  device = 0x10,          // a device is (or already was) present
  device_removed = 0x11,  // a device is gone; its open stroke was ended before this
  sample = 0x20,
  stroke_begin = 0x21,
  stroke_end = 0x22,
  proximity = 0x23,
  dropped = 0x30,  // this client lost `count` motion samples (it read too slowly)
  pad = 0x40,
};

// HELLO feature bits (wanted) / WELCOME (granted).
enum Feature : std::uint32_t { kHoverSamples = 1u << 0 };

enum class ErrorCode : std::uint16_t { bad_hello = 1, version = 2, too_slow = 3, shutdown = 4, refused = 5 };

struct Hello {
  std::uint16_t major = kMajor, minor = kMinor;
  std::uint32_t features = kHoverSamples;
};
struct Welcome {
  std::uint16_t major = kMajor, minor = kMinor;
  std::uint32_t features = 0;
  std::uint32_t clock = 1;  // 1 = CLOCK_MONOTONIC, the clock of every t_us
  std::int64_t now_us = 0;
};
struct Error {
  ErrorCode code = ErrorCode::bad_hello;
  std::string message;
};

// Appends records to a packet.
class Writer {
 public:
  void hello(const Hello& m);
  void welcome(const Welcome& m);
  void error(const Error& m);
  void event(const Event& e);  // any event of the vocabulary but PhaseChange (not sent)
  void device(const DeviceInfo& m);
  void device_removed(const DeviceRemoved& m);
  void sample(const Sample& m);
  void stroke_begin(const StrokeBegin& m);
  void stroke_end(const StrokeEnd& m);
  void proximity(const Proximity& m);
  void pad(const PadEvent& m);
  void dropped(const Dropped& m);

  const std::vector<std::uint8_t>& bytes() const { return buf_; }
  std::vector<std::uint8_t>& bytes() { return buf_; }
  bool empty() const { return buf_.empty(); }
  void clear() { buf_.clear(); }

 private:
  std::size_t begin(Type t);
  void end(std::size_t at);
  template <class T>
  void put(T v) {
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));  // little-endian host (checked in wire.cpp)
    buf_.insert(buf_.end(), b, b + sizeof(T));
  }
  std::vector<std::uint8_t> buf_;
};

// One record of a packet.
struct Record {
  std::uint16_t type = 0;
  std::span<const std::uint8_t> body;  // after the 4-byte header
};

// Splits a packet into records. Returns false (and stops) on a malformed record: a
// length shorter than the header or running past the end.
bool records(std::span<const std::uint8_t> packet, std::vector<Record>& out);

// Decoders accept a body at least as long as the fields they know; extra bytes (fields of
// a newer minor version) are ignored. nullopt when the body is too short.
std::optional<Hello> read_hello(const Record& r);
std::optional<Welcome> read_welcome(const Record& r);
std::optional<Error> read_error(const Record& r);

// An event record → the event. `known` is false for a record type this reader does not
// know (skip it); nullopt with known = true is a malformed record.
std::optional<Event> read_event(const Record& r, bool& known);

}  // namespace sketch::wire
