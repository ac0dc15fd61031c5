// sketchd --replay: a hid-recorder trace published through exactly the same parser,
// segmenter and socket path as a live device, with its original timing (× speed), as
// fast as possible, or looping (kiosk attract mode).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hid/decode.hpp"
#include "loop.hpp"
#include "publisher.hpp"

namespace sketch::daemon {

class SettingsStore;

struct ReplayOptions {
  double speed = 1.0;
  bool as_fast_as_possible = false;
  bool loop = false;
  hid::DecodeOptions decode;
  SettingsStore* settings = nullptr;  // the tablets' settings files (none: defaults)
};

class ReplaySource {
 public:
  // Throws std::runtime_error when the trace has no decodable device.
  ReplaySource(Loop& loop, Publisher& publisher, hid::Trace trace, ReplayOptions options, int& next_device_id);
  ~ReplaySource();

  void start();
  // Every device takes its settings again (the files changed).
  void apply_settings();
  // Ends open strokes (end of input), removes the devices.
  void stop(StrokeEndReason why = StrokeEndReason::end_of_input);
  bool finished() const { return finished_; }
  std::function<void()> on_finished;  // the trace was published (not with --loop)
  std::size_t reports_published() const { return reports_; }

 private:
  void begin_pass();
  void end_pass(StrokeEndReason why);
  // Publishes everything due by `now_us`; returns false when the pass is over.
  bool step(std::int64_t now_us, std::size_t budget);
  void arm_timer();

  struct Ref {
    std::int64_t t_us;
    std::uint32_t device, event;
  };
  Loop& loop_;
  Publisher& pub_;
  hid::Trace trace_;
  ReplayOptions opt_;
  int& next_id_;
  std::vector<Ref> order_;
  std::vector<std::unique_ptr<hid::DeviceDecoder>> decoders_;
  std::size_t pos_ = 0, reports_ = 0;
  std::int64_t base_us_ = 0;      // monotonic time of the trace's first report
  std::int64_t pass_us_ = 0;      // monotonic time the pass began
  std::int64_t last_fed_us_ = 0;  // the latest time a decoder was given
  int timer_fd_ = -1;
  bool running_ = false, finished_ = false;
  std::vector<TabletEvent> events_;
};

}  // namespace sketch::daemon
