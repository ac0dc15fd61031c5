// Pen frames → the vocabulary's samples and strokes (sketch/events.hpp), normalized. A
// stroke begins at tip down and ends at tip up, proximity out, tool change or device loss
// — always ended, never left open.
#pragma once

#include <cstdint>
#include <vector>

#include "hid/parser.hpp"
#include "hid/settings.hpp"
#include "sketch/events.hpp"

namespace sketch::hid {

struct SegmenterStats {
  std::size_t samples = 0, strokes = 0, clamped = 0, timestamp_restarts = 0;
  std::size_t outside_area = 0;  // samples outside the settings' area (clamped to its edge)
};

class StrokeSegmenter {
 public:
  // `tip_threshold` (fraction of full pressure) decides tip down on tablets without a tip
  // bit; 2 % is above the resting noise of every recording we have. Ranges that are not
  // known() are estimated: the extent of the values so far, widened as they grow.
  StrokeSegmenter(int device_id, const PenRanges& ranges, double tip_threshold = 0.02);

  // Feeds one frame read at `t_us`. Timestamps are made monotonic: a time earlier than
  // the last one (a restarted recording) continues 1 µs after it, and is counted.
  void feed(const PenFrame& frame, std::int64_t t_us, std::vector<TabletEvent>& out);
  // Ends an open stroke and leaves proximity (device loss, end of a trace, shutdown).
  void finish(std::int64_t t_us, StrokeEndReason why, std::vector<TabletEvent>& out);

  // The user's settings (hid/settings.hpp); they take effect from the next frame.
  void set_settings(const PenSettings& settings) {
    settings_ = settings;
    smooth_x_ = OneEuroFilter(settings.smoothing.value_or(PenSettings::OneEuro{}));
    smooth_y_ = smooth_x_;
  }
  const PenSettings& settings() const { return settings_; }
  // The worn-tip offset found so far (fraction of full pressure; 0: none).
  double pressure_offset() const { return offset_p_; }

  const SegmenterStats& stats() const { return stats_; }
  const PenRanges& ranges() const { return ranges_; }
  bool stroke_open() const { return stroke_open_; }
  // The device's clock made monotonic (as feed does): the pad's reports share it.
  std::int64_t monotonic(std::int64_t t_us);

 private:
  void end_stroke(std::int64_t t, StrokeEndReason why, std::vector<TabletEvent>& out);
  void leave_proximity(std::int64_t t, StrokeEndReason why, std::vector<TabletEvent>& out);
  double norm(std::int64_t v, std::int64_t lo, std::int64_t hi);

  int device_;
  PenRanges ranges_;
  PenSettings settings_;
  OneEuroFilter smooth_x_, smooth_y_;
  double offset_p_ = 0;
  bool offset_known_ = false;
  double tip_threshold_;
  bool estimate_;
  bool in_range_ = false, stroke_open_ = false, have_time_ = false;
  Tool tool_ = Tool::pen;
  std::uint32_t buttons_ = 0;
  int stroke_ = 0;
  std::int64_t last_out_ = 0, offset_ = 0;
  SegmenterStats stats_;
};

// Pad frames → PadEvents for what changed: a button pressed or released (the firmware's
// auto-repeat of a held button says nothing new), a strip or ring moved or let go, a
// dial turned.
class PadTracker {
 public:
  explicit PadTracker(int device_id) : device_(device_id) {}
  void set_device(int device_id) { device_ = device_id; }
  void feed(const PadFrame& frame, std::int64_t t_us, std::vector<TabletEvent>& out);
  std::size_t events() const { return events_; }

  // A dial the firmware sends as keys (XP-Pen's Ctrl+'−' / Ctrl+'='): a key of a
  // direction ('=', '+', ']', an arrow, Page Up/Down, '−', '[') released within this long
  // of its press was a detent, not a finger on a button — no one holds a button 30 ms.
  static constexpr std::int64_t kDetentUs = 30'000;
  // +1 or −1 for the keys a dial is sent as, else 0.
  static int key_direction(std::uint16_t key);

 private:
  void keys(const PadFrame& f, std::int64_t t, std::vector<TabletEvent>& out);

  int device_;
  std::uint32_t buttons_ = 0;
  std::vector<std::int32_t> strips_;  // last position per strip (−1: untouched)
  struct Held {
    std::uint16_t key;
    std::int64_t since;
    bool told;  // its press went out (a key of no direction, or one held past a detent)
  };
  std::vector<Held> held_;
  std::size_t events_ = 0;
};

}  // namespace sketch::hid
