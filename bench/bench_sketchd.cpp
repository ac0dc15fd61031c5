// sketchd end to end: latency from the read of a report to its arrival at a client (p50,
// p99) with 1, 8 and 64 clients in replay mode; throughput to one client with
// --as-fast-as-possible; CPU used by an idle daemon with no tablet. Targets:
// p99 ≤ 100 µs with 8 clients, ≥ 1 M samples/s to one client, idle CPU ≈ 0.
#include <benchmark/benchmark.h>

#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <thread>

#include "sketch/client.h"
#include "support/process.hpp"
#include "stats.hpp"

using namespace sketch;

namespace {

const std::string kTrace = std::string(SKETCH_SOURCE_DIR) + "/examples/almond.hid.txt";

std::int64_t now_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}

using bench::percentile;

void report_latency(benchmark::State& state, const std::vector<double>& latencies_us) {
  state.counters["p50_us"] = percentile(latencies_us, 0.50);
  state.counters["p99_us"] = percentile(latencies_us, 0.99);
  state.counters["samples"] = double(latencies_us.size());
}

void BM_Latency(benchmark::State& state) {
  const int clients = static_cast<int>(state.range(0));
  std::vector<double> all;
  for (auto _ : state) {
    test::TempDir dir;
    const std::string sock = (dir / "s.sock").string();
    test::Process d({SKETCHD_BINARY, "--socket", sock, "--replay", kTrace, "--speed", "4", "--wait-clients",
                     std::to_string(clients), "--exit-when-done"});
    test::wait_for_file(sock);
    std::vector<std::vector<double>> lat(clients);
    std::vector<std::thread> threads;
    for (int i = 0; i < clients; ++i)
      threads.emplace_back([&, i] {
        sketch_client* c = sketch_client_connect(sock.c_str(), nullptr);
        if (!c) return;
        sketch_event ev;
        while (sketch_client_next(c, &ev, 20000) == 1)
          if (ev.type == SKETCH_EVENT_SAMPLE) lat[i].push_back(double(now_us() - ev.u.sample.t_us));
        sketch_client_close(c);
      });
    for (auto& t : threads) t.join();
    d.wait();
    for (auto& v : lat) all.insert(all.end(), v.begin(), v.end());
    state.SetIterationTime(1);
  }
  report_latency(state, all);
}

// The floor under BM_Latency on this machine: the least a daemon could do. A forked
// sender process (no parsing, no queues, no epoll) writes one 80-byte packet — the size of
// a sample packet — to each of N SEQPACKET socket pairs every millisecond, and N reader
// threads of this process measure arrival − send time exactly as BM_Latency does. What
// remains is the kernel's cost of N wake-ups and context switches per packet.
void BM_LatencyFloor(benchmark::State& state) {
  const int clients = static_cast<int>(state.range(0));
  constexpr int kPackets = 1671;  // as many as the almond trace has samples
  std::vector<double> all;
  for (auto _ : state) {
    std::vector<int> tx(clients), rx(clients);
    for (int i = 0; i < clients; ++i) {
      int sv[2];
      if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, sv) != 0) return state.SkipWithError("socketpair");
      tx[i] = sv[0], rx[i] = sv[1];
    }
    const pid_t pid = ::fork();
    if (pid == 0) {
      for (int fd : rx) ::close(fd);
      std::int64_t packet[10] = {};
      timespec next{};
      clock_gettime(CLOCK_MONOTONIC, &next);
      next.tv_nsec += 50'000'000;  // let the readers block first
      for (int k = 0; k <= kPackets; ++k) {
        if (next.tv_nsec >= 1'000'000'000) next.tv_sec += 1, next.tv_nsec -= 1'000'000'000;
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
        packet[0] = now_us();
        for (int fd : tx) ::send(fd, packet, k == kPackets ? 1 : sizeof packet, MSG_DONTWAIT);  // 1 byte: the end
        next.tv_nsec += 1'000'000;
      }
      ::_exit(0);
    }
    for (int fd : tx) ::close(fd);
    std::vector<std::vector<double>> lat(clients);
    std::vector<std::thread> threads;
    for (int i = 0; i < clients; ++i)
      threads.emplace_back([&, i] {
        std::int64_t packet[16];
        while (::recv(rx[i], packet, sizeof packet, 0) > 8) lat[i].push_back(double(now_us() - packet[0]));
      });
    for (auto& t : threads) t.join();
    ::waitpid(pid, nullptr, 0);
    for (int fd : rx) ::close(fd);
    for (auto& v : lat) all.insert(all.end(), v.begin(), v.end());
    state.SetIterationTime(1);
  }
  report_latency(state, all);
}

void BM_Throughput(benchmark::State& state) {
  const long want = 2'000'000;
  double rate = 0, dropped = 0;
  for (auto _ : state) {
    test::TempDir dir;
    const std::string sock = (dir / "s.sock").string();
    test::Process d({SKETCHD_BINARY, "--socket", sock, "--replay", kTrace, "--as-fast-as-possible", "--loop",
                     "--wait-clients", "1"});
    test::wait_for_file(sock);
    sketch_client* c = sketch_client_connect(sock.c_str(), nullptr);
    sketch_event ev;
    long n = 0;
    const auto t0 = std::chrono::steady_clock::now();
    while (n < want && sketch_client_next(c, &ev, 20000) == 1) {
      if (ev.type == SKETCH_EVENT_SAMPLE) ++n;
      if (ev.type == SKETCH_EVENT_DROPPED) dropped += double(ev.u.dropped.count);
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rate = n / s;
    state.SetIterationTime(s);
    sketch_client_close(c);
    d.signal(SIGTERM);
    d.wait();
  }
  state.counters["samples/s"] = rate;
  state.counters["dropped"] = dropped;
}

void BM_IdleCpu(benchmark::State& state) {
  double cpu_ms = 0;
  for (auto _ : state) {
    test::TempDir dir;
    const std::string sock = (dir / "s.sock").string();
    test::Process d({SKETCHD_BINARY, "--socket", sock});  // live mode, no tablet here
    test::wait_for_file(sock);
    auto ticks = [&] {
      std::ifstream in("/proc/" + std::to_string(d.pid()) + "/stat");
      std::string f;
      long utime = 0, stime = 0;
      for (int i = 1; i <= 15 && in >> f; ++i) {
        if (i == 14) utime = std::stol(f);
        if (i == 15) stime = std::stol(f);
      }
      return utime + stime;
    };
    const long t0 = ticks();
    std::this_thread::sleep_for(std::chrono::seconds(3));
    cpu_ms = double(ticks() - t0) * 1000.0 / double(sysconf(_SC_CLK_TCK));
    state.SetIterationTime(3);
    d.signal(SIGTERM);
    d.wait();
  }
  state.counters["cpu_ms_per_3s"] = cpu_ms;
}

}  // namespace

// Five repetitions each, the floor beside the daemon: a virtual machine's wake-up latency drifts by
// tens of microseconds between minutes, so only figures taken together compare.
BENCHMARK(BM_Latency)->Arg(1)->Arg(8)->Arg(64)->Iterations(1)->Repetitions(5)->UseManualTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_LatencyFloor)->Arg(1)->Arg(8)->Arg(64)->Iterations(1)->Repetitions(5)->UseManualTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_Throughput)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_IdleCpu)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
BENCHMARK_MAIN();
