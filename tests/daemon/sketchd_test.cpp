// sketchd end to end: a replayed trace on a temporary socket, real clients.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <fmt/format.h>
#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include "hid/decode.hpp"
#include "hid/settings.hpp"
#include "sketch/client.h"
#include "sketch/client.hpp"
#include "sketch/model.hpp"
#include "sketch/session.hpp"
#include "proto/wire.hpp"
#include "support/process.hpp"
#include "support/sockets.hpp"
#include "support/traces.hpp"
#include "support/hid_encoder.hpp"

using namespace sketch;
using namespace std::chrono_literals;

namespace {

const std::string kTrace = (test::bundled_traces() / "recordings" / "Wacom_PenPartner__hidrecord.hid.txt").string();
const std::string kAlmondTrace = std::string(SKETCH_SOURCE_DIR) + "/examples/almond.hid.txt";

struct Received {
  std::vector<sketch_event> samples, strokes;
  std::uint64_t dropped = 0;
  int devices = 0, removed = 0, end = 0;
};

// Reads until the daemon closes (or `stop_after` samples, or the replay's device is gone).
Received receive(sketch_client* c, long stop_after = -1, bool until_removed = false) {
  Received r;
  sketch_event ev;
  while ((r.end = sketch_client_next(c, &ev, 20000)) == 1) {
    switch (ev.type) {
      case SKETCH_EVENT_SAMPLE: r.samples.push_back(ev); break;
      case SKETCH_EVENT_STROKE_BEGIN:
      case SKETCH_EVENT_STROKE_END: r.strokes.push_back(ev); break;
      case SKETCH_EVENT_DROPPED: r.dropped += ev.u.dropped.count; break;
      case SKETCH_EVENT_DEVICE: ++r.devices; break;
      case SKETCH_EVENT_DEVICE_REMOVED: ++r.removed; break;
    }
    if (stop_after >= 0 && static_cast<long>(r.samples.size()) >= stop_after) break;
    if (until_removed && r.removed > 0) break;
  }
  return r;
}

hid::Decoded decode(const std::string& path) {
  auto t = hid::read_trace_file(path);
  EXPECT_TRUE(t);
  return hid::decode_trace(*t);
}

std::vector<const Sample*> decoded_samples(const hid::Decoded& d) {
  std::vector<const Sample*> out;
  for (const auto& e : d.events)
    if (const auto* s = std::get_if<Sample>(&e)) out.push_back(s);
  return out;
}

class Daemon {
 public:
  Daemon(const test::TempDir& dir, std::vector<std::string> extra)
      : socket_((dir / "run/samples.sock").string()), json_((dir / "run/samples.jsonl.sock").string()) {
    std::vector<std::string> argv = {SKETCHD_BINARY, "--socket", socket_};
    // Hermetic: the user's own tablet settings never reach a test.
    if (std::find(extra.begin(), extra.end(), "--settings-dir") == extra.end())
      argv.insert(argv.end(), {"--settings-dir", (dir / "no-settings").string()});
    argv.insert(argv.end(), extra.begin(), extra.end());
    proc_ = std::make_unique<test::Process>(argv, (dir / "sketchd.log").string());
    log_ = (dir / "sketchd.log").string();
    ready_ = test::wait_for_file(socket_) && test::wait_for_file(json_);
  }
  const std::string& socket() const { return socket_; }
  const std::string& json_socket() const { return json_; }
  bool ready() const { return ready_; }
  test::Process& process() { return *proc_; }
  std::string log() const {
    std::ifstream in(log_);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }

 private:
  std::string socket_, json_, log_;
  std::unique_ptr<test::Process> proc_;
  bool ready_ = false;
};

sketch_client* connect(const std::string& path) {
  int err = 0;
  sketch_client* c = sketch_client_connect(path.c_str(), &err);
  EXPECT_NE(c, nullptr) << sketch_client_strerror(err);
  return c;
}

using test::raw_connect;

// The next packet on `fd` read as an ERROR record: nullopt when none arrives, the packet
// is malformed, or its first record is something else.
std::optional<wire::Error> receive_error(int fd) {
  std::vector<std::uint8_t> buf(4096);
  const ssize_t n = ::recv(fd, buf.data(), buf.size(), 0);
  std::vector<wire::Record> recs;
  if (n <= 0 || !wire::records({buf.data(), static_cast<std::size_t>(n)}, recs) || recs.empty())
    return std::nullopt;
  return wire::read_error(recs.front());
}

}  // namespace

class FanOut : public ::testing::TestWithParam<int> {};

// 1, 8 and 64 clients each receive exactly the sample sequence `sketch decode` produces,
// in order, with strictly increasing seq.
TEST_P(FanOut, EveryClientGetsExactlyTheDecodedSamples) {
  const int n = GetParam();
  test::TempDir dir;
  Daemon d(dir, {"--replay", kTrace, "--speed", "25", "--wait-clients", std::to_string(n), "--exit-when-done"});
  ASSERT_TRUE(d.ready()) << d.log();
  const hid::Decoded want = decode(kTrace);
  const auto expected = decoded_samples(want);
  std::vector<Received> got(n);
  std::vector<std::thread> threads;
  for (int i = 0; i < n; ++i)
    threads.emplace_back([&, i] {
      sketch_client* c = connect(d.socket());
      if (!c) return;
      got[i] = receive(c);
      sketch_client_close(c);
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(d.process().wait(), 0) << d.log();
  for (int i = 0; i < n; ++i) {
    const Received& r = got[i];
    EXPECT_EQ(r.end, -SKETCH_CLIENT_ECLOSED);
    EXPECT_EQ(r.dropped, 0u);
    EXPECT_EQ(r.devices, 1);
    EXPECT_EQ(r.removed, 1);
    ASSERT_EQ(r.samples.size(), expected.size()) << "client " << i;
    for (std::size_t k = 0; k < expected.size(); ++k) {
      const auto& s = r.samples[k].u.sample;
      const auto& e = *expected[k];
      ASSERT_EQ(s.seq, e.seq);
      ASSERT_EQ(s.x, e.x);
      ASSERT_EQ(s.y, e.y);
      ASSERT_EQ(s.pressure, e.pressure);
      ASSERT_EQ(s.stroke, e.stroke ? static_cast<std::uint32_t>(*e.stroke) : 0u);
      ASSERT_EQ(s.tool, e.tool == Tool::eraser ? 1 : 0);
      ASSERT_EQ(s.buttons, e.buttons);
      if (k) {
        ASSERT_GT(s.seq, r.samples[k - 1].u.sample.seq);
        ASSERT_GE(s.t_us, r.samples[k - 1].u.sample.t_us);
      }
    }
    EXPECT_EQ(r.strokes.size(), 2 * want.devices[0].stats.strokes);
  }
}

INSTANTIATE_TEST_SUITE_P(Clients, FanOut, ::testing::Values(1, 8, 64));

// sketch_client_next waits inside one blocking recvmmsg bounded by SO_RCVTIMEO; a timeout
// still returns 0 after (not before) the time asked, 0 ms still only polls, and a socket
// the application made non-blocking (for its own poll loop) still waits and still reads
// every sample.
TEST(Sketchd, ClientTimeoutsHoldWithBlockingAndNonBlockingSockets) {
  using clock = std::chrono::steady_clock;
  test::TempDir dir;
  Daemon idle(dir, {});  // live mode, no tablet: nothing will come
  ASSERT_TRUE(idle.ready()) << idle.log();
  sketch_client* c = connect(idle.socket());
  ASSERT_NE(c, nullptr);
  sketch_event ev;
  for (bool nonblocking : {false, true}) {
    if (nonblocking) {
      const int fd = sketch_client_fd(c);
      ASSERT_EQ(::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK), 0);
    }
    auto t0 = clock::now();
    EXPECT_EQ(sketch_client_next(c, &ev, 0), 0);
    EXPECT_LT(clock::now() - t0, 1s);
    for (int ms : {120, 40}) {  // a changed timeout is a changed SO_RCVTIMEO
      t0 = clock::now();
      EXPECT_EQ(sketch_client_next(c, &ev, ms), 0) << "nonblocking " << nonblocking;
      const auto waited = clock::now() - t0;
      EXPECT_GE(waited, std::chrono::milliseconds(ms)) << "nonblocking " << nonblocking;
      EXPECT_LT(waited, std::chrono::milliseconds(ms) + 2s);
    }
  }
  sketch_client_close(c);
  idle.process().signal(SIGTERM);
  EXPECT_EQ(idle.process().wait(), 0);

  test::TempDir dir2;
  Daemon d(dir2, {"--replay", kTrace, "--speed", "25", "--wait-clients", "1", "--exit-when-done"});
  ASSERT_TRUE(d.ready()) << d.log();
  c = connect(d.socket());
  ASSERT_NE(c, nullptr);
  const int fd = sketch_client_fd(c);
  ASSERT_EQ(::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK), 0);
  const Received r = receive(c);
  EXPECT_EQ(r.end, -SKETCH_CLIENT_ECLOSED);
  EXPECT_EQ(r.samples.size(), decoded_samples(decode(kTrace)).size());
  sketch_client_close(c);
  EXPECT_EQ(d.process().wait(), 0) << d.log();
}

// A client that never reads neither slows nor breaks the others; it loses motion samples,
// never stroke begin/end, and is told how many it lost.
TEST(Sketchd, StalledClientLosesSamplesAndIsTold) {
  test::TempDir dir;
  Daemon d(dir, {"--replay", kTrace, "--speed", "25", "--queue", "64", "--wait-clients", "2", "--exit-when-done", "-v"});
  ASSERT_TRUE(d.ready()) << d.log();
  const auto want = decode(kTrace);
  const std::size_t total = decoded_samples(want).size();
  sketch_client* stalled = connect(d.socket());
  sketch_client* reader = connect(d.socket());
  ASSERT_TRUE(stalled && reader);
  // The kernel holds only net.unix.max_dgram_qlen packets for a client (10 by default),
  // so with --queue 64 the daemon starts dropping after ~74 packets (of 874), while the
  // reader has room to spare even on a loaded machine.
  // The reader gets everything while the other one sleeps (the daemon then waits for the
  // stalled queue to drain before it exits, so read up to the end of the replay only).
  Received r = receive(reader, -1, true);
  EXPECT_EQ(r.end, 1) << sketch_client_strerror(r.end) << d.log();
  EXPECT_EQ(r.samples.size(), total);
  EXPECT_EQ(r.dropped, 0u);
  std::this_thread::sleep_for(200ms);
  Received s = receive(stalled);  // it finally reads
  EXPECT_EQ(s.end, -SKETCH_CLIENT_ECLOSED) << sketch_client_strerror(s.end);
  EXPECT_GT(s.dropped, 0u);
  EXPECT_EQ(s.samples.size() + s.dropped, total);
  EXPECT_EQ(s.strokes.size(), r.strokes.size());  // stroke begin/end all there
  sketch_client_close(stalled);
  sketch_client_close(reader);
  EXPECT_EQ(d.process().wait(), 0) << d.log();
}

TEST(Sketchd, LateClientLearnsTheDevicesAlreadyPresent) {
  test::TempDir dir;
  Daemon d(dir, {"--replay", kTrace, "--speed", "1", "--loop"});
  ASSERT_TRUE(d.ready());
  std::this_thread::sleep_for(100ms);  // the replay (and its device) started before we came
  sketch_client* c = connect(d.socket());
  ASSERT_NE(c, nullptr);
  sketch_event ev;
  ASSERT_EQ(sketch_client_next(c, &ev, 5000), 1);
  EXPECT_EQ(ev.type, SKETCH_EVENT_DEVICE);
  EXPECT_STREQ(ev.u.device.name, "Wacom PenStation2");
  EXPECT_EQ(ev.u.device.vendor_id, 0x056a);
  EXPECT_EQ(ev.u.device.x_max, 3250);
  sketch_client_close(c);
  d.process().signal(SIGTERM);
  EXPECT_EQ(d.process().wait(), 0);
}

TEST(Sketchd, ClientKilledMidStreamCostsNothing) {
  test::TempDir dir;
  Daemon d(dir, {"--replay", kTrace, "--speed", "25", "--wait-clients", "2", "--exit-when-done"});
  ASSERT_TRUE(d.ready());
  sketch_client* quitter = connect(d.socket());
  sketch_client* reader = connect(d.socket());
  Received q = receive(quitter, 20);
  EXPECT_EQ(q.samples.size(), 20u);
  sketch_client_close(quitter);  // gone mid-stream
  Received r = receive(reader);
  EXPECT_EQ(r.samples.size(), decoded_samples(decode(kTrace)).size());
  sketch_client_close(reader);
  EXPECT_EQ(d.process().wait(), 0) << d.log();
}

TEST(Sketchd, SecondDaemonOnTheSameSocketRefuses) {
  test::TempDir dir;
  Daemon first(dir, {"--replay", kTrace, "--wait-clients", "1"});
  ASSERT_TRUE(first.ready());
  test::Process second({SKETCHD_BINARY, "--socket", first.socket(), "--replay", kTrace}, (dir / "second.log").string());
  EXPECT_EQ(second.wait(), 1);
  std::ifstream log(dir / "second.log");
  std::string line;
  std::getline(log, line);
  EXPECT_THAT(line, ::testing::HasSubstr("already running on"));
  first.process().signal(SIGTERM);
  EXPECT_EQ(first.process().wait(), 0);
}

TEST(Sketchd, StaleSocketIsRecovered) {
  test::TempDir dir;
  std::filesystem::create_directories(dir / "run");
  const std::string path = (dir / "run/samples.sock").string();
  {  // a socket file nobody listens on: what a crashed daemon leaves behind
    int fd = ::socket(AF_UNIX, SOCK_SEQPACKET, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strcpy(a.sun_path, path.c_str());
    ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    ::close(fd);
  }
  ASSERT_TRUE(std::filesystem::exists(path));
  Daemon d(dir, {"--replay", kTrace, "--speed", "50", "--wait-clients", "1", "--exit-when-done"});
  ASSERT_TRUE(d.ready());
  sketch_client* c = connect(d.socket());
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(receive(c).samples.empty());
  sketch_client_close(c);
  EXPECT_EQ(d.process().wait(), 0) << d.log();
}

TEST(Sketchd, SigtermMidStrokeEndsTheStrokeAndRemovesTheSocket) {
  test::TempDir dir;
  Daemon d(dir, {"--replay", kTrace, "--speed", "1", "--wait-clients", "1"});
  ASSERT_TRUE(d.ready());
  sketch_client* c = connect(d.socket());
  ASSERT_NE(c, nullptr);
  sketch_event ev;
  bool in_stroke = false;
  while (!in_stroke && sketch_client_next(c, &ev, 20000) == 1) in_stroke = ev.type == SKETCH_EVENT_STROKE_BEGIN;
  ASSERT_TRUE(in_stroke);
  d.process().signal(SIGTERM);
  bool ended = false;
  int removed = 0, r;
  while ((r = sketch_client_next(c, &ev, 20000)) == 1) {
    if (ev.type == SKETCH_EVENT_STROKE_END) {
      ended = true;
      EXPECT_EQ(ev.u.stroke.reason, SKETCH_STROKE_END_END_OF_INPUT);
    }
    if (ev.type == SKETCH_EVENT_DEVICE_REMOVED) {
      EXPECT_TRUE(ended) << "stroke_end must come before device_removed";
      ++removed;
    }
  }
  EXPECT_TRUE(ended);
  EXPECT_EQ(removed, 1);
  EXPECT_EQ(r, -SKETCH_CLIENT_ECLOSED);
  sketch_client_close(c);
  EXPECT_EQ(d.process().wait(), 0) << d.log();
  EXPECT_FALSE(std::filesystem::exists(d.socket()));
  EXPECT_FALSE(std::filesystem::exists(d.json_socket()));
}

TEST(Sketchd, MalformedHelloGetsAClearErrorAndAClosedConnection) {
  test::TempDir dir;
  Daemon d(dir, {"--replay", kTrace, "--speed", "50", "--wait-clients", "1", "--exit-when-done"});
  ASSERT_TRUE(d.ready());
  for (std::string junk : {std::string("hello?"), std::string("\x01\x00\x02\x00", 4), std::string(3, '\0')}) {
    int fd = raw_connect(d.socket(), SOCK_SEQPACKET);
    ASSERT_GE(fd, 0);
    ASSERT_GT(::send(fd, junk.data(), junk.size(), 0), 0);
    auto err = receive_error(fd);
    ASSERT_TRUE(err);
    EXPECT_THAT(err->message, ::testing::HasSubstr("HELLO"));
    char byte;
    EXPECT_EQ(::recv(fd, &byte, 1, 0), 0);  // then closed
    ::close(fd);
  }
  // A wrong major version is refused by name.
  {
    int fd = raw_connect(d.socket(), SOCK_SEQPACKET);
    wire::Writer w;
    w.hello({9, 0, 0});
    ::send(fd, w.bytes().data(), w.bytes().size(), 0);
    auto err = receive_error(fd);
    ASSERT_TRUE(err);
    EXPECT_THAT(err->message, ::testing::HasSubstr("9.0 is not supported"));
    ::close(fd);
  }
  // The daemon is unharmed and serves a real client.
  sketch_client* c = connect(d.socket());
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(receive(c).samples.empty());
  sketch_client_close(c);
  EXPECT_EQ(d.process().wait(), 0) << d.log();
}

// A settings file in force: left-handed (the tablet turned round) and a soft pressure
// curve. What sketchd publishes is what `sketch decode --settings` gives, and against the
// plain decode every point is mirrored (x → 1 − x, y → 1 − y) and every pressure is the
// curve's value of the plain one.
TEST(Sketchd, SettingsFileIsApplied) {
  test::TempDir dir;
  std::filesystem::create_directories(dir / "settings");
  const std::string text =
      R"({"left_handed": true, "pressure_curve": [0, 40, 60, 100], "worn_tip_offset": false, "monitor": "HDMI-A-1"})";
  std::ofstream(dir / "settings/default.json") << text;
  Daemon d(dir, {"--replay", kAlmondTrace, "--as-fast-as-possible", "--wait-clients", "1", "--exit-when-done",
                 "--settings-dir", (dir / "settings").string()});
  ASSERT_TRUE(d.ready()) << d.log();
  int err = 0;
  auto c = Client::connect(d.socket(), &err);
  ASSERT_NE(c, nullptr) << sketch_client_strerror(err);
  std::vector<Sample> got;
  std::vector<DeviceInfo> devices;
  Event ev;
  while (c->next(ev, 20000) == 1) {
    if (const auto* s = std::get_if<Sample>(&ev)) got.push_back(*s);
    if (const auto* di = std::get_if<DeviceInfo>(&ev)) devices.push_back(*di);
  }
  c.reset();
  ASSERT_EQ(devices.size(), 1u);
  EXPECT_EQ(devices[0].monitor, "HDMI-A-1");  // the pen display's monitor, for the clients to map onto
  EXPECT_EQ(d.process().wait(), 0) << d.log();

  auto t = hid::read_trace_file(kAlmondTrace);
  ASSERT_TRUE(t);
  hid::DecodeOptions o;
  o.settings = hid::parse_settings(text);
  const hid::Decoded with = hid::decode_trace(*t, o);
  o.settings = hid::PenSettings{};
  o.settings->worn_tip_offset = false;
  const hid::Decoded plain = hid::decode_trace(*t, o);
  const auto a = decoded_samples(with), b = decoded_samples(plain);
  ASSERT_EQ(got.size(), a.size());
  ASSERT_EQ(a.size(), b.size());
  std::size_t pressed = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(got[k].x, a[k]->x);
    EXPECT_EQ(got[k].pressure, a[k]->pressure);
    EXPECT_NEAR(a[k]->x, 1 - b[k]->x, 1e-15);
    EXPECT_NEAR(a[k]->y, 1 - b[k]->y, 1e-15);
    EXPECT_NEAR(a[k]->pressure, hid::apply_pressure_curve({0, 40, 60, 100}, b[k]->pressure), 1e-15);
    pressed += b[k]->pressure > 0.05 && a[k]->pressure > b[k]->pressure;  // soft: reads heavier
  }
  EXPECT_GT(pressed, a.size() / 4);
}

// A settings file that goes bad while sketchd runs: one line naming the file, the line
// and the key, and the last good settings stay; a good one again is taken without a
// restart.
TEST(Sketchd, SettingsReloadAndBadFile) {
  test::TempDir dir;
  std::filesystem::create_directories(dir / "settings");
  const auto file = dir / "settings/default.json";
  std::ofstream(file) << R"({"rotation": 180})";
  Daemon d(dir, {"--replay", kAlmondTrace, "--loop", "-v", "--settings-dir", (dir / "settings").string()});
  ASSERT_TRUE(d.ready()) << d.log();
  auto wait_log = [&](const std::string& what) {
    for (int k = 0; k < 200; ++k) {
      if (d.log().find(what) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    return false;
  };
  // The first sample: the device is open and has read its settings. The client stays to
  // hear the device record again when the monitor mapping changes.
  int err = 0;
  auto c = Client::connect(d.socket(), &err);
  ASSERT_NE(c, nullptr) << sketch_client_strerror(err);
  Event ev;
  while (c->next(ev, 20000) == 1 && !std::holds_alternative<Sample>(ev)) {
  }
  {
    std::ofstream(file.string() + ".new") << "{\n  \"rotation\": 45\n}\n";
    std::filesystem::rename(file.string() + ".new", file);  // as editors save
  }
  EXPECT_TRUE(wait_log("settings " + file.string() + ": line 2: rotation: must be 0, 90, 180 or 270 (degrees "
                       "clockwise); keeping the last good settings"))
      << d.log();
  std::ofstream(file) << R"({"rotation": 90, "monitor": "DP-2"})";
  EXPECT_TRUE(wait_log("changed: applied")) << d.log();
  std::string monitor;
  for (int k = 0; k < 100000 && monitor.empty() && c->next(ev, 5000) == 1; ++k)
    if (const auto* di = std::get_if<DeviceInfo>(&ev)) monitor = di->monitor;
  EXPECT_EQ(monitor, "DP-2");
  c.reset();
  ::kill(d.process().pid(), SIGTERM);
  EXPECT_EQ(d.process().wait(), 0) << d.log();
}

// Another user, even where the file modes were loosened to let them reach the sockets, is
// refused by SO_PEERCRED: the binary client hears why as the answer to its HELLO, the
// JSON client as an error record. (Needs root, to become another user.)
TEST(Sketchd, RefusesAnotherUser) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to connect as another user";
  test::TempDir dir;
  Daemon d(dir, {"--replay", kAlmondTrace, "--loop"});
  ASSERT_TRUE(d.ready()) << d.log();
  for (const auto& p : {dir.path(), dir / "run"}) ::chmod(p.c_str(), 0755);
  ::chmod(d.socket().c_str(), 0666);
  ::chmod(d.json_socket().c_str(), 0666);
  const pid_t child = ::fork();
  if (child == 0) {
    if (::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(10);
    int err = 0;
    auto c = Client::connect(d.socket(), &err);
    if (c || err != SKETCH_CLIENT_EREFUSED) ::_exit(11);
    const int fd = raw_connect(d.json_socket(), SOCK_STREAM);
    if (fd < 0) ::_exit(12);
    char buf[512] = {};
    const ssize_t n = ::recv(fd, buf, sizeof buf - 1, 0);
    ::close(fd);
    if (n <= 0 || std::string(buf).find("\"type\":\"error\"") == std::string::npos ||
        std::string(buf).find("uid 65534 is not the user") == std::string::npos)
      ::_exit(13);
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "10 setuid, 11 binary not refused, 12 JSON unreachable, 13 no JSON error\n"
                                    << d.log();
  // The owner still gets in, and the refusal is in the log.
  int err = 0;
  auto c = Client::connect(d.socket(), &err);
  EXPECT_NE(c, nullptr) << sketch_client_strerror(err);
  EXPECT_NE(d.log().find("client bug: binary socket: refused: uid 65534"), std::string::npos) << d.log();
  ::kill(d.process().pid(), SIGTERM);
  EXPECT_EQ(d.process().wait(), 0) << d.log();
}

// --max-clients: the one past the limit is refused with the reason; when one leaves,
// the next gets in.
TEST(Sketchd, RefusesBeyondTheClientLimit) {
  test::TempDir dir;
  Daemon d(dir, {"--replay", kAlmondTrace, "--loop", "--max-clients", "3"});
  ASSERT_TRUE(d.ready()) << d.log();
  std::vector<std::unique_ptr<Client>> in;
  int err = 0;
  for (int k = 0; k < 3; ++k) {
    in.push_back(Client::connect(d.socket(), &err));
    ASSERT_NE(in.back(), nullptr) << k << ": " << sketch_client_strerror(err);
  }
  EXPECT_EQ(Client::connect(d.socket(), &err), nullptr);
  EXPECT_EQ(err, SKETCH_CLIENT_EREFUSED);
  in.pop_back();
  std::unique_ptr<Client> next;
  for (int k = 0; k < 100 && !next; ++k) {  // the daemon notices the close
    next = Client::connect(d.socket(), &err);
    if (!next) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_NE(next, nullptr) << sketch_client_strerror(err);
  EXPECT_NE(d.log().find("the most this sketchd takes"), std::string::npos) << d.log();
  ::kill(d.process().pid(), SIGTERM);
  EXPECT_EQ(d.process().wait(), 0) << d.log();
}

// The socket's directory is checked before use: a symlink or a directory others may
// write to (not sticky) is refused with the reason.
TEST(Sketchd, RefusesAnUnsafeSocketDirectory) {
  test::TempDir dir;
  std::filesystem::create_directories(dir / "open");
  ::chmod((dir / "open").c_str(), 0777);
  std::filesystem::create_directory_symlink(dir / "open", dir / "link");
  for (const std::string sub : {"open", "link"}) {
    test::Process p({SKETCHD_BINARY, "--socket", (dir / sub / "s.sock").string(), "--replay", kAlmondTrace,
                     "--settings-dir", (dir / "none").string()},
                    (dir / (sub + ".log")).string());
    EXPECT_EQ(p.wait(), 1) << sub;
    std::ifstream in(dir / (sub + ".log"));
    const std::string log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(log.find(sub == "open" ? "is writable by others" : "is a symbolic link"), std::string::npos) << log;
  }
}

// The JSON Lines socket: no handshake, exactly the session format, and a capture of it is
// a session file that `sketch mesh` models.
TEST(Sketchd, JsonStreamIsASessionFile) {
  test::TempDir dir;
  Daemon d(dir, {"--replay", kAlmondTrace, "--as-fast-as-possible", "--wait-clients", "1", "--exit-when-done"});
  ASSERT_TRUE(d.ready());
  const int fd = raw_connect(d.json_socket(), SOCK_STREAM);
  ASSERT_GE(fd, 0);
  std::string text;
  char buf[65536];
  ssize_t n;
  while ((n = ::recv(fd, buf, sizeof buf, 0)) > 0) text.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  EXPECT_EQ(d.process().wait(), 0) << d.log();
  EXPECT_EQ(text.rfind("{\"type\":\"session\",\"version\":1}\n", 0), 0u);
  std::istringstream in(text);
  Session s = read_session(in, "capture");
  EXPECT_EQ(s.strokes.size(), 15u);  // the almond: outline + 14 shading strokes
  // The same records as `sketch decode` writes.
  std::ostringstream dec;
  hid::write_session_jsonl(dec, decode(kAlmondTrace));
  Session offline = [&] {
    std::istringstream i(dec.str());
    return read_session(i, "decode");
  }();
  ASSERT_EQ(offline.strokes.size(), s.strokes.size());
  for (std::size_t k = 0; k < s.strokes.size(); ++k) ASSERT_EQ(offline.strokes[k].samples.size(), s.strokes[k].samples.size());
  ModelParams p;
  p.inflate.sls_px = p.inflate.tec_px = 3;
  p.inflate.ic = 0.6;
  Model m = build_model(s, p);
  EXPECT_TRUE(analyze(m.mesh).closed_manifold());
}

TEST(Sketchd, BadTraceIsAOneLineError) {
  test::TempDir dir;
  std::ofstream(dir / "bad.txt") << "R: 2 05\n";
  test::Process p({SKETCHD_BINARY, "--socket", (dir / "s.sock").string(), "--replay", (dir / "bad.txt").string()},
                  (dir / "log").string());
  EXPECT_EQ(p.wait(), 1);
  std::ifstream log(dir / "log");
  std::string all((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_THAT(all, ::testing::HasSubstr("bad.txt:1: R: declares 2 bytes"));
  EXPECT_EQ(std::count(all.begin(), all.end(), '\n'), 1);
}

// ---- decode = replay, over every recording

// `sketchd --replay` of a recording publishes what `sketch decode` of it gives: the same
// devices (ranges, protocol, whether the ranges are estimated), and per device the same
// samples (x, y, pressure, tilt, buttons, tool, stroke) and strokes, in the same order.
class ReplayOfEveryRecording : public ::testing::TestWithParam<std::filesystem::path> {};

void expect_replay_equals_decode(const std::filesystem::path& path);

TEST_P(ReplayOfEveryRecording, EqualsItsDecode) { expect_replay_equals_decode(GetParam()); }

void expect_replay_equals_decode(const std::filesystem::path& path) {
  const test::RecordingHints h = test::recording_hints(path);
  hid::DecodeOptions o;
  std::vector<std::string> args = {"--replay", path.string(), "--as-fast-as-possible", "--wait-clients", "1",
                                   "--exit-when-done"};
  if (!h.protocol.empty()) {
    o.protocol = h.protocol, o.vendor_id = h.vendor_id, o.product_id = h.product_id;
    args.insert(args.end(), {"--protocol", h.protocol, "--device", fmt::format("{:04x}:{:04x}", h.vendor_id, h.product_id)});
  }
  hid::TraceReadOptions ro;
  ro.allow_missing_descriptor = true;
  const auto trace = hid::read_trace_file(path.string(), ro);
  ASSERT_TRUE(trace);
  const hid::Decoded want = hid::decode_trace(*trace, o);

  test::TempDir dir;
  Daemon d(dir, args);
  ASSERT_TRUE(d.ready()) << d.log();
  int err = 0;
  auto c = Client::connect(d.socket(), &err);
  ASSERT_NE(c, nullptr) << sketch_client_strerror(err);
  std::vector<Event> got;
  Event ev;
  int r;
  while ((r = c->next(ev, 20000)) == 1) got.push_back(ev);
  EXPECT_EQ(r, -SKETCH_CLIENT_ECLOSED);
  c.reset();
  EXPECT_EQ(d.process().wait(), 0) << d.log();

  // Devices: every decodable one, with the same description.
  std::vector<DeviceInfo> devices;
  for (const auto& e : got)
    if (const auto* i = std::get_if<DeviceInfo>(&e)) devices.push_back(*i);
  std::vector<const hid::DeviceSummary*> decodable;
  for (const auto& s : want.devices)
    if (s.error.empty()) decodable.push_back(&s);
  ASSERT_EQ(devices.size(), decodable.size());
  for (std::size_t k = 0; k < devices.size(); ++k) {
    const DeviceInfo& a = devices[k];
    const DeviceInfo& b = decodable[k]->info;
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.vendor_id, b.vendor_id);
    EXPECT_EQ(a.product_id, b.product_id);
    EXPECT_EQ(a.max_pressure, b.max_pressure);
    EXPECT_EQ(a.x_max, b.x_max);
    EXPECT_EQ(a.y_max, b.y_max);
    EXPECT_EQ(a.protocol, b.protocol);
    EXPECT_EQ(a.ranges_estimated, b.ranges_estimated);
  }

  // Per device (replay interleaves devices by time, as decode does, but seq numbers are
  // the stream's): the same sequence of samples, stroke boundaries and pad events.
  auto per_device = [](auto&& events, int device) {
    std::vector<std::string> out;
    for (const auto& e : events) {
      std::visit(
          [&](const auto& x) {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, Sample>) {
              if (x.device != device) return;
              out.push_back(fmt::format("s {} {} {} {} {} {} {} {} {}", x.stroke.value_or(0), x.x, x.y, x.pressure,
                                        x.pressure_raw, static_cast<float>(x.tilt_x), static_cast<float>(x.tilt_y),
                                        x.buttons, static_cast<int>(x.tool)));
            } else if constexpr (std::is_same_v<T, StrokeBegin>) {
              if (x.device == device) out.push_back(fmt::format("b {}", x.stroke));
            } else if constexpr (std::is_same_v<T, StrokeEnd>) {
              if (x.device == device) out.push_back(fmt::format("e {} {}", x.stroke, static_cast<int>(x.reason)));
            } else if constexpr (std::is_same_v<T, PadEvent>) {
              if (x.device == device)
                out.push_back(fmt::format("p {} {} {} {}", static_cast<int>(x.control), x.index, x.value, x.max));
            }
          },
          e);
    }
    return out;
  };
  std::size_t total = 0;
  for (const auto* s : decodable) {
    const auto a = per_device(got, s->info.id);
    const auto b = per_device(want.events, s->info.id);
    ASSERT_EQ(a.size(), b.size()) << "device " << s->info.id << ": replayed " << ::testing::PrintToString(a)
                                   << ", decoded " << ::testing::PrintToString(b);
    for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]) << "device " << s->info.id << ", event " << k;
    total += a.size();
  }
  EXPECT_GT(total, 0u);
}

INSTANTIATE_TEST_SUITE_P(Shared, ReplayOfEveryRecording, ::testing::ValuesIn(test::all_recordings()),
                         test::param_name);
// The pads' captures too: their pad events, replayed, are what decode gives.
INSTANTIATE_TEST_SUITE_P(Pad, ReplayOfEveryRecording, ::testing::ValuesIn(test::all_pad_captures()),
                         test::param_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ReplayOfEveryRecording);

// A few of the kernel's tablet-test sequences (tests/hid/kernel_tablet_test.cpp checks
// their decode against what Linux emits) through sketchd: a pen comes in, touches, moves,
// lifts, leaves, comes back with its eraser end, erases, lifts and leaves — each report
// built from the device's descriptor — and the replay publishes what their decode gives,
// eraser strokes included.
TEST(KernelSequences, ThroughSketchdAsDecoded) {
  namespace enc = sketch::test::hidenc;
  struct Pen {
    bool range, tip, invert, eraser;
    std::int64_t x, y, pressure;
  };
  const std::vector<Pen> steps = {
      {false, false, false, false, 0, 0, 0},     {true, false, false, false, 100, 200, 0},
      {true, true, false, false, 101, 199, 40},  {true, true, false, false, 120, 180, 60},
      {true, false, false, false, 121, 179, 0},  {false, false, false, false, 0, 0, 0},
      {true, false, true, false, 300, 300, 0},   {false, false, false, true, 301, 299, 50},
      {false, false, false, true, 320, 280, 55}, {true, false, true, false, 321, 279, 0},
      {false, false, false, false, 0, 0, 0}};
  test::TempDir dir;
  int traces = 0;
  for (const char* name : {"n_trig_1b96_0c01", "GXTP_27c6_0113", "Goodix_27c6_0e00", "Elan_04f3_2A49",
                           "Huion_Kamvas_Pro_19_256c_006b"}) {
    SCOPED_TRACE(name);
    auto t = hid::read_trace_file(std::string(SKETCH_SOURCE_DIR) + "/tests/data/kernel-tablets/" + name + ".hid.txt");
    ASSERT_TRUE(t);
    hid::TraceDevice& d = t->devices.front();
    const auto reports = enc::input_reports(d.descriptor);
    const enc::Report* pen = nullptr;
    for (const auto& r : reports)
      for (const auto& f : r.fields)
        if (f.usage == 0x0d0042 && (r.application == 0x0d0002 || r.application == 0x0d0020) && !pen) pen = &r;
    ASSERT_NE(pen, nullptr);
    std::int64_t time = 0;
    for (const Pen& p : steps) {
      const auto bytes = enc::encode(*pen, [&](std::uint32_t u) -> std::int64_t {
        switch (u) {
          case 0x010030: return p.x;
          case 0x010031: return p.y;
          case 0x0d0030: return p.pressure;
          case 0x0d0032: return p.range;
          case 0x0d0042: return p.tip;
          case 0x0d003c: return p.invert;
          case 0x0d0045: return p.eraser;
          default: return 0;
        }
      });
      d.add_event(time += 7000, bytes);
    }
    const auto path = dir / (std::string(name) + ".hid.txt");
    {
      std::ofstream out(path);
      hid::write_trace(out, *t);
    }
    // The decode has the two strokes: the pen's and the eraser's.
    const hid::Decoded want = hid::decode_trace(*t);
    std::vector<Tool> stroke_tools;
    bool open = false;
    for (const auto& e : want.events)
      if (const auto* smp = std::get_if<Sample>(&e)) {
        if (smp->stroke && !open) stroke_tools.push_back(smp->tool);
        open = smp->stroke.has_value();
      }
    EXPECT_EQ(stroke_tools, (std::vector<Tool>{Tool::pen, Tool::eraser}));
    expect_replay_equals_decode(path);
    ++traces;
  }
  EXPECT_EQ(traces, 5);
}
