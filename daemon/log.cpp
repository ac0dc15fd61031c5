#include "log.hpp"

#include <cstdio>

namespace sketch::daemon {

void log_line(std::string_view message) { fmt::print(stderr, "sketchd: {}\n", message); }

// Whether the subject's message is held back now; else the count held since the last.
bool RateLimitedLog::held(const std::string& subject, std::int64_t now_us, std::size_t& before) {
  auto [it, fresh] = last_.try_emplace(subject);
  Last& l = it->second;
  if (!fresh && now_us - l.t_us < interval_us_) {
    ++l.held;
    return true;
  }
  before = l.held;
  l = {now_us, 0};
  return false;
}

bool RateLimitedLog::bug(Culprit culprit, const std::string& subject, std::string_view what, std::int64_t now_us) {
  std::size_t before = 0;
  if (held(subject, now_us, before)) return false;
  const char* who = culprit == Culprit::device ? "device bug" : culprit == Culprit::client ? "client bug" : "sketchd bug";
  log("{}: {}: {}{}", who, subject, what, before ? fmt::format(" ({} more since)", before) : std::string());
  return true;
}

bool RateLimitedLog::note(const std::string& subject, std::string_view what, std::int64_t now_us) {
  std::size_t before = 0;
  if (held(subject, now_us, before)) return false;
  log("{}: {}{}", subject, what, before ? fmt::format(" ({} more since)", before) : std::string());
  return true;
}

}  // namespace sketch::daemon
