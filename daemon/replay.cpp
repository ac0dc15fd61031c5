#include "replay.hpp"
#include "settings.hpp"

#include <sys/timerfd.h>
#include <unistd.h>

#include <algorithm>
#include <fmt/format.h>
#include <stdexcept>

namespace sketch::daemon {

ReplaySource::ReplaySource(Loop& loop, Publisher& pub, hid::Trace trace, ReplayOptions o, int& next_id)
    : loop_(loop), pub_(pub), trace_(std::move(trace)), opt_(std::move(o)), next_id_(next_id) {
  if (!(opt_.speed > 0)) throw std::runtime_error("--speed must be > 0");
  // Each device's reports keep their file order; a clock that restarts (excerpts) goes on
  // 1 µs after the last time, as the segmenter does. Devices are then merged by time.
  for (std::uint32_t d = 0; d < trace_.devices.size(); ++d) {
    std::int64_t offset = 0, last = INT64_MIN;
    for (std::uint32_t k = 0; k < trace_.devices[d].events.size(); ++k) {
      std::int64_t t = trace_.devices[d].events[k].t_us + offset;
      if (t < last) offset += last + 1 - t, t = last + 1;
      last = t;
      order_.push_back({t, d, k});
    }
  }
  std::stable_sort(order_.begin(), order_.end(), [](const Ref& a, const Ref& b) { return a.t_us < b.t_us; });
  // Fail now, not at the first report, when nothing can be decoded.
  std::string why;
  bool any = false;
  for (const auto& d : trace_.devices) any = any || hid::DeviceDecoder::create(d, 0, opt_.decode, why) != nullptr;
  if (!any) throw std::runtime_error(fmt::format("nothing in the trace can be decoded: {}", why));
  timer_fd_ = ::timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
  loop_.add(timer_fd_, EPOLLIN, [this](std::uint32_t) {
    std::uint64_t expirations;
    [[maybe_unused]] auto r = ::read(timer_fd_, &expirations, sizeof expirations);
    if (running_ && !opt_.as_fast_as_possible) {
      if (!step(monotonic_us(), SIZE_MAX)) return;
      pub_.flush_all();  // send before re-arming: the timer syscall is not on the latency path
      arm_timer();
    }
  });
}

ReplaySource::~ReplaySource() {
  loop_.remove(timer_fd_);
  ::close(timer_fd_);
}

void ReplaySource::begin_pass() {
  decoders_.clear();
  for (const auto& d : trace_.devices) {
    std::string why;
    auto dec = hid::DeviceDecoder::create(d, next_id_, opt_.decode, why);
    if (dec) {
      ++next_id_;
      if (opt_.settings)
        dec->set_settings(opt_.settings->for_device(static_cast<std::uint16_t>(dec->info().vendor_id),
                                                    static_cast<std::uint16_t>(dec->info().product_id)));
      pub_.add_device(dec->info());
    }
    decoders_.push_back(std::move(dec));
  }
  pos_ = 0;
  pass_us_ = monotonic_us();
  base_us_ = pass_us_ - (order_.empty() ? 0 : static_cast<std::int64_t>(order_.front().t_us / opt_.speed));
}

void ReplaySource::end_pass(StrokeEndReason why) {
  const std::int64_t now = std::max(monotonic_us(), last_fed_us_);
  for (auto& dec : decoders_) {
    if (!dec) continue;
    events_.clear();
    dec->finish(now, why, events_);
    pub_.publish(events_);
    pub_.remove_device(dec->info().id);
  }
  decoders_.clear();
}

void ReplaySource::start() {
  if (running_) return;
  running_ = true;
  begin_pass();
  if (opt_.as_fast_as_possible) {
    // As fast as the slowest client reads: pause while one is backlogged (the loop then
    // sleeps until its socket drains), so a fast replay loses nothing.
    loop_.set_idle([this] {
      if (!running_) return false;
      if (pub_.backlogged()) return false;
      return step(monotonic_us(), 256);
    });
  } else {
    arm_timer();
  }
}

bool ReplaySource::step(std::int64_t now, std::size_t budget) {
  while (budget-- > 0) {
    if (pos_ == order_.size()) {
      end_pass(StrokeEndReason::end_of_input);
      if (opt_.loop && !order_.empty()) {
        begin_pass();
        return true;
      }
      running_ = false;
      finished_ = true;
      if (on_finished) on_finished();
      return false;
    }
    const Ref& r = order_[pos_];
    const std::int64_t due = opt_.as_fast_as_possible ? now : base_us_ + static_cast<std::int64_t>(r.t_us / opt_.speed);
    if (due > now) return true;
    ++pos_;
    auto& dec = decoders_[r.device];
    if (!dec) continue;
    const hid::TraceDevice& d = trace_.devices[r.device];
    events_.clear();
    // Paced, the report is "read" now: like a live device, its samples carry the monotonic
    // time taken at this read (the timer wakes us at the recorded spacing, within its
    // slack). Unpaced, the read time says nothing, so the decoder gets the recorded time on
    // the pass's own clock: what depends on time (a key tapped or held) comes out as the
    // tablet made it, and as `sketch decode` reads it.
    const std::int64_t t = opt_.as_fast_as_possible ? pass_us_ + (r.t_us - order_.front().t_us) : monotonic_us();
    last_fed_us_ = std::max(last_fed_us_, t);
    dec->feed(d.data(d.events[r.event]), t, events_);
    ++reports_;
    pub_.publish(events_);
  }
  return true;
}

void ReplaySource::arm_timer() {
  if (!running_ || pos_ >= order_.size()) {
    // Nothing scheduled: let the end of the pass happen on the next wake-up.
    if (running_) {
      itimerspec t{};
      t.it_value.tv_nsec = 1;
      ::timerfd_settime(timer_fd_, 0, &t, nullptr);
    }
    return;
  }
  const std::int64_t due = base_us_ + static_cast<std::int64_t>(order_[pos_].t_us / opt_.speed);
  itimerspec t{};
  t.it_value.tv_sec = due / 1'000'000;
  t.it_value.tv_nsec = (due % 1'000'000) * 1000;
  if (t.it_value.tv_sec == 0 && t.it_value.tv_nsec == 0) t.it_value.tv_nsec = 1;
  ::timerfd_settime(timer_fd_, TFD_TIMER_ABSTIME, &t, nullptr);
}

void ReplaySource::stop(StrokeEndReason why) {
  if (!running_) return;
  running_ = false;
  end_pass(why);
}

void ReplaySource::apply_settings() {
  if (!opt_.settings) return;
  for (auto& dec : decoders_) {
    if (!dec) continue;
    const std::string monitor = dec->info().monitor;
    dec->set_settings(opt_.settings->for_device(static_cast<std::uint16_t>(dec->info().vendor_id),
                                                static_cast<std::uint16_t>(dec->info().product_id)));
    if (dec->info().monitor != monitor) pub_.add_device(dec->info());  // clients learn the new mapping
  }
}

}  // namespace sketch::daemon
