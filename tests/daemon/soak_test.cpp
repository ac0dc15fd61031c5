// sketchd for a long while under clients that connect, read, stall, send garbage and
// vanish at random, next to one healthy client that must get every sample in order (or be
// told exactly how many it lost). sketchd's RSS and open descriptors are sampled as it
// goes; RSS grown over the second half per connection and sample, and descriptors back to where they
// were once the churn stops, decide. SKETCH_SOAK_SECONDS sets the length (default 20; a
// week-long run is the same test with a larger number). Figures: docs/reliability.md.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>
#include <vector>

#include "sketch/client.hpp"
#include "support/process.hpp"
#include "support/sockets.hpp"

using namespace sketch;
using namespace std::chrono_literals;

namespace {

const std::string kTrace = std::string(SKETCH_SOURCE_DIR) + "/examples/almond.hid.txt";

long rss_kb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  long v = -1;
  while (in >> key) {
    if (key == "VmRSS:") return in >> v, v;
    in.ignore(1 << 12, '\n');
  }
  return -1;
}

long fds(pid_t pid) {
  std::error_code ec;
  long n = 0;
  for (auto it = std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec))
    ++n;
  return n;
}

using test::raw_connect;

// Least-squares slope of y over x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) sx += x[k], sy += y[k], sxx += x[k] * x[k], sxy += x[k] * y[k];
  const double d = n * sxx - sx * sx;
  return d == 0 ? 0 : (n * sxy - sx * sy) / d;
}

}  // namespace

TEST(Soak, DaemonUnderClientChurn) {
  const char* env = std::getenv("SKETCH_SOAK_SECONDS");
  const double seconds = env && *env ? std::atof(env) : 20.0;
  test::TempDir dir;
  const std::string sock = (dir / "run/samples.sock").string(), json = (dir / "run/samples.jsonl.sock").string();
  test::Process d({SKETCHD_BINARY, "--socket", sock, "--replay", kTrace, "--speed", "20", "--loop", "--queue", "256",
                   "--settings-dir", (dir / "none").string()},
                  (dir / "sketchd.log").string());
  ASSERT_TRUE(test::wait_for_file(sock) && test::wait_for_file(json));
  const pid_t pid = d.pid();

  std::atomic<bool> stop{false};
  // The healthy client: every sample's seq follows the last one's, or a Dropped said how
  // many were skipped.
  std::atomic<std::uint64_t> healthy_samples{0}, healthy_dropped{0}, violations{0};
  std::thread healthy([&] {
    int err = 0;
    auto c = Client::connect(sock, &err);
    if (!c) return void(++violations);
    std::uint64_t last = 0, owed = 0;
    Event e;
    while (!stop) {
      const int r = c->next(e, 200);
      if (r == 0) continue;
      if (r < 0) return void(++violations);
      if (const auto* dr = std::get_if<Dropped>(&e)) owed += dr->count, healthy_dropped += dr->count;
      if (const auto* s = std::get_if<Sample>(&e)) {
        if (last != 0 && s->seq != last + 1 + owed) ++violations;
        last = s->seq, owed = 0;
        ++healthy_samples;
      }
    }
  });
  // The churn: two threads of clients that come and go.
  std::atomic<std::uint64_t> connections{0};
  auto churn = [&](unsigned seed) {
    std::mt19937 rng(seed);
    std::vector<int> stalled;
    while (!stop) {
      const int kind = static_cast<int>(rng() % 6);
      if (kind == 0) {  // a proper client that reads a little and leaves
        int err = 0;
        auto c = Client::connect(sock, &err);
        Event e;
        for (int k = 0; c && k < static_cast<int>(rng() % 50); ++k)
          if (c->next(e, 100) < 0) break;
      } else {
        const int fd = raw_connect(kind == 5 ? json : sock, kind == 5 ? SOCK_STREAM : SOCK_SEQPACKET);
        if (fd < 0) continue;
        if (kind == 1) {
          ::close(fd);  // gone at once
        } else if (kind == 2) {
          const char junk[] = "\xff\xff\x02\x00garbage";  // not a HELLO
          ::send(fd, junk, sizeof junk, MSG_NOSIGNAL);
          ::close(fd);
        } else if (kind == 3 || kind == 5) {
          stalled.push_back(fd);  // says nothing, reads nothing
        } else {
          std::vector<char> big(70000, 'x');  // larger than any packet
          ::send(fd, big.data(), big.size(), MSG_NOSIGNAL);
          ::close(fd);
        }
      }
      ++connections;
      while (stalled.size() > 40) {
        ::close(stalled.front());
        stalled.erase(stalled.begin());
      }
    }
    for (int fd : stalled) ::close(fd);
  };
  std::thread c1(churn, 1u), c2(churn, 2u);

  std::vector<double> t, rss, conns, samples;
  const long fds_before = fds(pid);
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < std::chrono::duration<double>(seconds)) {
    std::this_thread::sleep_for(250ms);
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    rss.push_back(static_cast<double>(rss_kb(pid)));
    conns.push_back(static_cast<double>(connections.load()));
    samples.push_back(static_cast<double>(healthy_samples.load()));
  }
  stop = true;
  c1.join(), c2.join(), healthy.join();
  std::this_thread::sleep_for(500ms);  // the daemon notices the last closes
  const long fds_after = fds(pid);

  const std::size_t half = t.size() / 2;
  const double kb_per_s = slope({t.begin() + static_cast<long>(half), t.end()},
                                {rss.begin() + static_cast<long>(half), rss.end()});
  // The fitted growth over the second half, per thing that happened in it.
  const double grown_kb = kb_per_s * (t.back() - t[half]);
  const double events = (conns.back() - conns[half]) + (samples.back() - samples[half]);
  const double bytes_per_event = events > 0 ? grown_kb * 1024.0 / events : 0;
  std::printf("soak: %.0f s, %llu connections, healthy client %llu samples (%llu dropped), RSS %.0f → %.0f kB, "
              "second half: slope %.2f kB/min, %.0f kB over %.0f connections and samples (%.2f B each), "
              "fds %ld → %ld\n",
              seconds, static_cast<unsigned long long>(connections.load()),
              static_cast<unsigned long long>(healthy_samples.load()),
              static_cast<unsigned long long>(healthy_dropped.load()), rss.front(), rss.back(), kb_per_s * 60,
              grown_kb, events, bytes_per_event, fds_before, fds_after);
  EXPECT_EQ(violations.load(), 0u) << "the healthy client lost or reordered samples without being told";
  EXPECT_GT(healthy_samples.load(), 100u);
  EXPECT_GT(connections.load(), 1000u);
  // Growth, once warm: a leak of one allocation per connection or per sample costs at
  // least glibc's smallest chunk, 32 bytes, each time; the bound is half that, per
  // connection and sample of the second half. RSS also steps with the peak number of
  // clients alive at once and malloc's 128 kB top pad (CI's run: 1.9 MB/min fitted over
  // 10 s from one such step, 5 B per event), so a per-minute bound on a short run judges
  // scheduling, not leaks; a long run (SKETCH_SOAK_SECONDS) divides the same steps by far
  // more events. Judged in the plain build: under ASan the allocator's own caches grow
  // with the churn, and there LeakSanitizer judges leaks instead (sketchd must exit
  // cleanly, below).
#ifndef SKETCH_SANITIZED
  EXPECT_LT(bytes_per_event, 16.0) << "RSS grows with the churn";
#endif
  EXPECT_LE(fds_after, fds_before + 2) << "descriptors leak";
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait(), 0);
}
