#include "loop.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <string>
#include <vector>

namespace sketch::daemon {

std::int64_t monotonic_us() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}

Loop::Loop() : ep_(::epoll_create1(EPOLL_CLOEXEC)) {
  if (ep_ < 0) throw std::runtime_error(std::string("epoll_create1: ") + std::strerror(errno));
}

Loop::~Loop() { ::close(ep_); }

void Loop::add(int fd, std::uint32_t events, Callback cb) {
  epoll_event ev{};
  ev.events = events;
  ev.data.fd = fd;
  if (::epoll_ctl(ep_, EPOLL_CTL_ADD, fd, &ev) != 0)
    throw std::runtime_error(std::string("epoll_ctl add: ") + std::strerror(errno));
  callbacks_[fd] = std::make_shared<Callback>(std::move(cb));
}

void Loop::modify(int fd, std::uint32_t events) {
  epoll_event ev{};
  ev.events = events;
  ev.data.fd = fd;
  ::epoll_ctl(ep_, EPOLL_CTL_MOD, fd, &ev);
}

void Loop::remove(int fd) {
  ::epoll_ctl(ep_, EPOLL_CTL_DEL, fd, nullptr);
  callbacks_.erase(fd);
}

void Loop::run() {
  running_ = true;
  std::vector<epoll_event> events(64);
  while (running_) {
    const bool busy = idle_ && idle_();
    if (after_) after_();
    if (!running_) break;
    const int n = ::epoll_wait(ep_, events.data(), static_cast<int>(events.size()), busy ? 0 : -1);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("epoll_wait: ") + std::strerror(errno));
    }
    for (int i = 0; i < n && running_; ++i) {
      auto it = callbacks_.find(events[i].data.fd);
      if (it == callbacks_.end()) continue;  // removed by an earlier callback
      auto cb = it->second;                  // keep it alive while it runs
      (*cb)(events[i].events);
    }
    if (after_) after_();
  }
}

}  // namespace sketch::daemon
