// Two threads for the two halves of a loop: the caller and one helper thread, kept for
// the life of the object (one Poisson solve), so each step costs a hand-over, not a thread
// start. run(job) calls job(0) here and job(1) on the helper and returns when both are
// done. A waiting side spins briefly, then sleeps on the atomic (a futex): on a busy
// machine (tests in parallel, sanitizers) it gives up its turn instead of burning it.
// Where no thread can be started, run() does both halves itself, in order.
#pragma once

#include <atomic>
#include <cstdint>
#include <system_error>
#include <thread>
#include <utility>

namespace sketch {

class Halves {
 public:
  explicit Halves(bool two) {
    if (!two) return;
    try {
      thread_ = std::thread([this] { helper(); });
    } catch (const std::system_error&) {
      // one thread does both halves
    }
  }
  ~Halves() {
    if (!thread_.joinable()) return;
    stop_.store(true, std::memory_order_relaxed);
    start_.fetch_add(1, std::memory_order_release);
    start_.notify_one();
    thread_.join();
  }
  Halves(const Halves&) = delete;
  Halves& operator=(const Halves&) = delete;

  bool two() const { return thread_.joinable(); }

  // `job` must not throw: it runs on the helper too.
  template <class F>
  void run(F& job) {
    if (!thread_.joinable()) {
      job(0);
      job(1);
      return;
    }
    job_ = &job;
    call_ = [](void* j, int half) { (*static_cast<F*>(j))(half); };
    const std::uint32_t round = start_.load(std::memory_order_relaxed) + 1;
    start_.store(round, std::memory_order_release);
    start_.notify_one();
    job(0);
    wait_while(done_, round - 1);
  }

 private:
  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
  // Until `a` is no longer `old`.
  static void wait_while(const std::atomic<std::uint32_t>& a, std::uint32_t old) {
    for (int spin = 0; spin < 4000; ++spin) {
      if (a.load(std::memory_order_acquire) != old) return;
      pause();
    }
    while (a.load(std::memory_order_acquire) == old) a.wait(old, std::memory_order_acquire);
  }
  void helper() {
    std::uint32_t seen = 0;
    for (;;) {
      wait_while(start_, seen);
      seen = start_.load(std::memory_order_acquire);
      if (stop_.load(std::memory_order_relaxed)) return;
      call_(job_, 1);
      done_.store(seen, std::memory_order_release);
      done_.notify_one();
    }
  }

  std::thread thread_;
  std::atomic<std::uint32_t> start_{0}, done_{0};
  std::atomic<bool> stop_{false};
  void (*call_)(void*, int) = nullptr;
  void* job_ = nullptr;
};

// job(0) and job(1): on team's two threads when `split` (work worth a hand-over), else
// here, in order.
template <class F>
void run_halves(Halves& team, bool split, F& job) {
  if (split && team.two()) {
    team.run(job);
  } else {
    job(0);
    job(1);
  }
}

// Entries [k0, k1) of n for one half (half 0 the first n / 2).
template <class T>
std::pair<T, T> half_of(T n, int half) {
  return half == 0 ? std::pair(T(0), n / 2) : std::pair(n / 2, n);
}

}  // namespace sketch
