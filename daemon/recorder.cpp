#include "recorder.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string_view>

#include "hid/trace.hpp"
#include "log.hpp"

namespace sketch::daemon {

namespace {

// All of `s`, or false (errno set).
bool write_all(int fd, const std::string& s) {
  std::size_t done = 0;
  while (done < s.size()) {
    const ssize_t n = ::write(fd, s.data() + done, s.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

Recorder::Recorder(std::string base, hid::DeviceDescription device, std::int64_t retry_us)
    : base_(std::move(base)), device_(std::move(device)), retry_us_(retry_us) {}

Recorder::~Recorder() { close(); }

bool Recorder::open(std::int64_t now) {
  // A name another recording has (a second tablet of the same model on the same node in
  // the same second): this one becomes NAME.2, NAME.3, … — never over the other.
  auto taken = [](const std::string& b) {
    return ::access((b + ".hid.txt").c_str(), F_OK) == 0 || ::access((b + ".hid.txt.part").c_str(), F_OK) == 0;
  };
  if (segment_ == 0 && taken(base_)) {
    std::string b;
    for (int n = 2; taken(b = fmt::format("{}.{}", base_, n)); ++n) {
    }
    base_ = b;
  }
  ++segment_;
  final_ = segment_ > 1 ? fmt::format("{}-{}.hid.txt", base_, segment_) : fmt::format("{}.hid.txt", base_);
  part_ = fmt::format("{}.part", final_);
  fd_ = ::open(part_.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);  // read too: the cut-back
  if (fd_ < 0) {
    fail(std::strerror(errno), now);
    return false;
  }
  std::ostringstream header;
  hid::write_trace_header(header, device_);
  if (!write_all(fd_, header.str())) {
    fail(std::strerror(errno), now);
    return false;
  }
  if (told_) log("recording {}: writing again", final_);
  told_ = false;
  return true;
}

void Recorder::fail(const std::string& what, std::int64_t now) {
  if (!told_)
    log("recording {}: {}; the tablet is still published, the recording goes on when writing works again", part_,
        what);
  told_ = true;
  failed_at_ = now;
  if (fd_ >= 0) {
    // Cut back to the last whole line: what is kept parses.
    const off_t end = ::lseek(fd_, 0, SEEK_CUR);
    std::string tail(4096, '\0');
    off_t good = end;
    while (good > 0) {
      const off_t from = std::max<off_t>(0, good - static_cast<off_t>(tail.size()));
      const ssize_t n = ::pread(fd_, tail.data(), static_cast<std::size_t>(good - from), from);
      if (n <= 0) break;
      const auto nl = std::string_view(tail.data(), static_cast<std::size_t>(n)).rfind('\n');
      if (nl != std::string_view::npos) {
        good = from + static_cast<off_t>(nl) + 1;
        break;
      }
      good = from;
    }
    if (::ftruncate(fd_, good) != 0) {
    }
    ::close(fd_);
    fd_ = -1;
    if (good > 0) std::rename(part_.c_str(), final_.c_str());
    else std::remove(part_.c_str());
  }
}

void Recorder::report(std::int64_t t, std::span<const std::uint8_t> data) {
  if (first_us_ < 0) first_us_ = t;
  if (fd_ < 0) {
    if (failed_at_ >= 0 && t - failed_at_ < retry_us_) return void(++lost_);
    if (!open(t)) return void(++lost_);
  }
  std::ostringstream line;
  hid::write_trace_event(line, t - first_us_, data);
  if (!write_all(fd_, line.str())) {
    ++lost_;
    fail(std::strerror(errno), t);
  }
}

void Recorder::close() {
  if (fd_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  std::rename(part_.c_str(), final_.c_str());
}

}  // namespace sketch::daemon
