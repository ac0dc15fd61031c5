// sketchd's log: one line per message on stderr, "sketchd: ...". Messages that a device
// or a client can trigger at report rate say whose fault it is, in the manner of
// libinput's "kernel bug:" / "client bug:", and are rate-limited per subject.
#pragma once

#include <fmt/format.h>

#include <cstdint>
#include <map>
#include <string>
#include <string_view>

namespace sketch::daemon {

void log_line(std::string_view message);

template <class... Args>
void log(fmt::format_string<Args...> format, Args&&... args) {
  log_line(fmt::format(format, std::forward<Args>(args)...));
}

// Whose fault: a device that sent garbage, a client that sent something we cannot use,
// or an invariant of our own that broke.
enum class Culprit { device, client, sketchd };

// At most one message per subject per interval; the ones held back are counted and told
// with the next one that gets through.
class RateLimitedLog {
 public:
  explicit RateLimitedLog(std::int64_t interval_us = 60'000'000) : interval_us_(interval_us) {}
  // "sketchd: device bug: SUBJECT: WHAT" (plus "(N more since)"), unless this subject
  // had a message less than the interval ago. Returns whether it was printed.
  bool bug(Culprit culprit, const std::string& subject, std::string_view what, std::int64_t now_us);
  // "sketchd: SUBJECT: WHAT", the same way, for what is nobody's bug.
  bool note(const std::string& subject, std::string_view what, std::int64_t now_us);
  // Forget a subject (a device that went away).
  void forget(const std::string& subject) { last_.erase(subject); }

 private:
  struct Last {
    std::int64_t t_us = 0;
    std::size_t held = 0;
  };
  bool held(const std::string& subject, std::int64_t now_us, std::size_t& before);
  std::int64_t interval_us_;
  std::map<std::string, Last> last_;
};

}  // namespace sketch::daemon
