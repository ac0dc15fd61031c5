// One live device's recording (sketchd --record): a hid-recorder trace written as the
// reports arrive, to NAME.hid.txt.part and renamed to NAME.hid.txt when the device goes
// (or sketchd stops) — a name without .part is always a whole trace. A write that fails
// (a full or read-only disk) is told once, the file is cut back to its last whole line and
// closed under its final name, publishing goes on, and the recording resumes in a new
// segment (NAME-2.hid.txt, ...) once writing works again.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "hid/device.hpp"

namespace sketch::daemon {

class Recorder {
 public:
  // `base`: the path without ".hid.txt" (NAME.2, NAME.3, … when another recording has
  // it). Nothing is written until the first report.
  Recorder(std::string base, hid::DeviceDescription device, std::int64_t retry_us = 10'000'000);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // One report read at `t_us` (the trace's time is relative to the first report).
  void report(std::int64_t t_us, std::span<const std::uint8_t> data);
  // Ends the segment: the .part file gets its final name.
  void close();

  std::size_t segments() const { return segment_; }
  std::size_t reports_lost() const { return lost_; }

 private:
  bool open(std::int64_t now_us);
  void fail(const std::string& what, std::int64_t now_us);

  std::string base_;
  hid::DeviceDescription device_;
  std::int64_t retry_us_;
  int fd_ = -1;
  std::string part_, final_;
  std::size_t segment_ = 0, lost_ = 0;
  std::int64_t first_us_ = -1, failed_at_ = -1;
  bool told_ = false;
};

}  // namespace sketch::daemon
