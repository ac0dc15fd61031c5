#include "log.hpp"

#include <cstdio>

namespace sketch::daemon {

void log_line(std::string_view message) { fmt::print(stderr, "sketchd: {}\n", message); }

bool RateLimitedLog::bug(Culprit culprit, const std::string& subject, std::string_view what, std::int64_t now_us) {
  auto [it, fresh] = last_.try_emplace(subject);
  Last& l = it->second;
  if (!fresh && now_us - l.t_us < interval_us_) {
    ++l.held;
    return false;
  }
  const char* who = culprit == Culprit::device ? "device bug" : culprit == Culprit::client ? "client bug" : "sketchd bug";
  log("{}: {}: {}{}", who, subject, what, l.held ? fmt::format(" ({} more since)", l.held) : std::string());
  l = {now_us, 0};
  return true;
}

}  // namespace sketch::daemon
