// hid-recorder traces: the text format of the Linux HID community's tools (hid-tools'
// hid-recorder/hid-replay, the C hid-replay and the Rust hid-recorder). See
// ../shared/docs/hid-protocols.md §2 and docs/hid.md.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hid/device.hpp"
#include "hid/result.hpp"

namespace sketch::hid {

struct TraceEvent {
  std::int64_t t_us = 0;     // sec.usec of the E: line, in microseconds
  std::uint32_t offset = 0;  // into TraceDevice::bytes
  std::uint16_t length = 0;
  std::uint32_t line = 0;    // 1-based line of the E: line in the file (0 when made in memory)
};

// A device of a trace: its description (R:, N:, P:, I: lines and the "#   S C8: 13 03 ..."
// comment lines of string descriptors), then its reports.
struct TraceDevice : DeviceDescription {
  int index = 0;  // the D: number (0 when the file has none)
  std::vector<TraceEvent> events;
  std::vector<std::uint8_t> bytes;  // all event payloads, back to back

  std::span<const std::uint8_t> data(const TraceEvent& e) const {
    return {bytes.data() + e.offset, e.length};
  }
  void add_event(std::int64_t t_us, std::span<const std::uint8_t> data, std::uint32_t line = 0);
};

struct Trace {
  std::vector<TraceDevice> devices;
  std::size_t event_count() const;
  TraceDevice* device(int index);
};

struct TraceReadOptions {
  // Accept E: lines for a device that has no R: line (captures without a descriptor,
  // decoded from their ids and the device table, or with a chosen protocol; sketch decode
  // and sketchd --replay do). Off by default: an E: before any R: is an error, as in
  // hid-replay.
  bool allow_missing_descriptor = false;
};

// Parses a trace. Errors name the 1-based line: a length that disagrees with the bytes,
// bad hex, an E: before any R:, a truncated line, an unterminated file, numbers out of
// range. Lines are stripped; # comments and unknown prefixes (B:, ...) are ignored.
Result<Trace> read_trace(std::istream& in, const TraceReadOptions& options = {});
Result<Trace> read_trace_file(const std::string& path, const TraceReadOptions& options = {});

// Writes the format hid-tools writes (hidtools/hidraw.py): `# name`, `R: len bytes`,
// `N:`, `P:` when known, `I: bus vid pid` in hex, `E: ssssss.uuuuuu len bytes`, and
// `D: n` lines when there is more than one device. Timestamps are written as given (the
// recorders make them relative to the first event). Device order follows `devices`;
// events of several devices are merged by time.
void write_trace(std::ostream& out, const Trace& trace);

// The pieces, for recorders that write as they go: a device's header lines (without
// its events) and one E: line.
void write_trace_header(std::ostream& out, const DeviceDescription& device);
void write_trace_event(std::ostream& out, std::int64_t t_us, std::span<const std::uint8_t> data);

}  // namespace sketch::hid
