// Pen frames → normalized samples and strokes. A stroke begins at tip down and ends at
// tip up, proximity out, tool change or device loss — always ended, never left open.
#pragma once

#include <cstdint>
#include <vector>

#include "hid/pen.hpp"
#include "sketch/session.hpp"

namespace sketch::hid {

// State changes a sample carries (also in the binary protocol, docs/protocol.md).
enum SampleFlag : std::uint32_t {
  kProximityIn = 1u << 0,
  kProximityOut = 1u << 1,
  kTipDown = 1u << 2,
  kTipUp = 1u << 3,
  kToolChange = 1u << 4,
  kButtonsChange = 1u << 5,
};

enum class StrokeEndReason : std::uint8_t { tip_up, proximity_out, tool_change, device_lost, end_of_input };
const char* to_string(StrokeEndReason r);

struct PenEvent {
  enum class Type : std::uint8_t { sample, stroke_begin, stroke_end, proximity_in, proximity_out };
  Type type = Type::sample;
  int device = 0;
  std::int64_t t_us = 0;
  int stroke = 0;                    // stroke events; samples carry sample.stroke
  StrokeEndReason end_reason = StrokeEndReason::tip_up;
  std::uint32_t flags = 0;           // samples: SampleFlag bits
  std::int64_t pressure_raw = 0;     // samples
  sketch::Sample sample;             // samples (seq is assigned by the publisher)
};

struct SegmenterStats {
  std::size_t samples = 0, strokes = 0, clamped = 0, timestamp_restarts = 0;
};

class StrokeSegmenter {
 public:
  // `tip_threshold` (fraction of full pressure) decides tip down on tablets without a tip
  // bit; 2 % is above the resting noise of every recording we have.
  StrokeSegmenter(int device_id, const PenRanges& ranges, double tip_threshold = 0.02);

  // Feeds one frame read at `t_us`. Timestamps are made monotonic: a time earlier than
  // the last one (a restarted recording) continues 1 µs after it, and is counted.
  void feed(const PenFrame& frame, std::int64_t t_us, std::vector<PenEvent>& out);
  // Ends an open stroke and leaves proximity (device loss, end of a trace, shutdown).
  void finish(std::int64_t t_us, StrokeEndReason why, std::vector<PenEvent>& out);

  const SegmenterStats& stats() const { return stats_; }
  const PenRanges& ranges() const { return ranges_; }
  bool stroke_open() const { return stroke_open_; }

 private:
  std::int64_t monotonic(std::int64_t t_us);
  // Appends an event of `type` from this device at `t`, built in place (~128 bytes each).
  PenEvent& emit(PenEvent::Type type, std::int64_t t, std::vector<PenEvent>& out) const;
  void end_stroke(std::int64_t t, StrokeEndReason why, std::vector<PenEvent>& out);
  void leave_proximity(std::int64_t t, StrokeEndReason why, std::vector<PenEvent>& out);
  double norm(std::int64_t v, std::int64_t lo, std::int64_t hi);

  int device_;
  PenRanges ranges_;
  double tip_threshold_;
  bool in_range_ = false, stroke_open_ = false, have_time_ = false;
  sketch::Tool tool_ = sketch::Tool::pen;
  std::uint32_t buttons_ = 0;
  int stroke_ = 0;
  std::int64_t last_out_ = 0, offset_ = 0;
  SegmenterStats stats_;
};

}  // namespace sketch::hid
