// A single-threaded epoll loop: fds with callbacks, plus an idle hook for work that is
// ready now (replay as fast as possible). No polling timers: with nothing to do it
// sleeps in epoll_wait.
#pragma once

#include <sys/epoll.h>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>

namespace sketch::daemon {

class Loop {
 public:
  using Callback = std::function<void(std::uint32_t events)>;
  Loop();
  ~Loop();
  Loop(const Loop&) = delete;
  Loop& operator=(const Loop&) = delete;

  void add(int fd, std::uint32_t events, Callback cb);
  void modify(int fd, std::uint32_t events);
  void remove(int fd);
  // Called once per iteration while it returns true (and the loop then does not sleep).
  void set_idle(std::function<bool()> idle) { idle_ = std::move(idle); }
  // Called after every iteration (after the callbacks and the idle hook): batched output.
  void set_after(std::function<void()> after) { after_ = std::move(after); }
  void run();
  void stop() { running_ = false; }

 private:
  int ep_;
  bool running_ = false;
  std::map<int, std::shared_ptr<Callback>> callbacks_;
  std::function<bool()> idle_;
  std::function<void()> after_;
};

// CLOCK_MONOTONIC in microseconds.
std::int64_t monotonic_us();

}  // namespace sketch::daemon
