// sketchd: tablets (or a replayed trace) → timestamped pen samples on local sockets.
#include <signal.h>
#include <sys/signalfd.h>
#include <sys/timerfd.h>
#include <systemd/sd-daemon.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fmt/format.h>
#include <memory>

#include "hid/trace.hpp"
#include "hid/usb_id.hpp"
#include "log.hpp"
#include "live.hpp"
#include "publisher.hpp"
#include "replay.hpp"
#include "settings.hpp"
#include "proto/socket_path.hpp"
#include "sketch/errors.hpp"

using namespace sketch;
using namespace sketch::daemon;

namespace {

// One paragraph per hidraw node of a tablet: what it is, which table entry it matched and
// why, whether it is the pen, and whether sketchd can open it.
int list_tablets(SettingsStore& settings) {
  const auto found = enumerate_tablets();
  if (found.empty()) {
    fmt::print("no tablets found (hidraw devices of the device table, known to libwacom, or with a digitizer pen "
               "collection)\n");
    return 0;
  }
  for (const auto& c : found) {
    fmt::print("{}  {:04x}:{:04x}  interface {}  {}\n", c.path, c.vendor_id, c.product_id, c.interface,
               c.name.empty() ? "(no name)" : c.name);
    fmt::print("  matched: {}\n", c.match);
    fmt::print("  {}: {}\n", c.pen.pen ? "pen" : c.pen.pad ? "pad" : "not the pen", c.pen.why);
    if (!c.pen.caveat.empty()) fmt::print("  caveat: {}\n", c.pen.caveat);
    fmt::print("  {}\n", c.openable ? "can be opened" : "cannot open: " + c.problem);
    if (c.pen.pen) fmt::print("  settings: {}\n", settings.describe(c.vendor_id, c.product_id));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sketchd: pen tablets → timestamped samples for any number of clients (Sketchform)"};
  PublisherOptions pub;
  std::string group, replay_path, record_dir, protocol, device, settings_dir = hid::default_settings_dir();
  ReplayOptions replay;
  bool list = false, exit_when_done = false, verbose = false;
  std::size_t wait_clients = 0;
  app.add_option("--socket", pub.socket_path, "Binary (SOCK_SEQPACKET) socket; default $XDG_RUNTIME_DIR/sketchd/samples.sock");
  app.add_option("--json-socket", pub.json_socket_path, "JSON Lines socket; default samples.jsonl.sock beside --socket");
  app.add_option("--group", group, "Kiosk: make the sockets group-accessible (0660) for this group");
  app.add_option("--queue", pub.queue_packets, "Packets queued per client before motion samples are dropped")
      ->capture_default_str();
  app.add_option("--max-clients", pub.max_clients, "Connections at once; beyond, new ones are refused with a reason")
      ->capture_default_str();
  app.add_option("--replay", replay_path, "Publish a hid-recorder trace instead of live tablets");
  app.add_option("--speed", replay.speed, "Replay speed factor")->capture_default_str();
  app.add_flag("--as-fast-as-possible", replay.as_fast_as_possible, "Replay without timing");
  app.add_flag("--loop", replay.loop, "Replay again and again (kiosk attract loop)");
  app.add_option("--protocol", protocol, "Replay: force a protocol (traces without a descriptor)");
  app.add_option("--device", device, "Replay: USB id VID:PID when the trace has none");
  app.add_option("--wait-clients", wait_clients, "Replay: start when this many clients are connected");
  app.add_flag("--exit-when-done", exit_when_done, "Replay: exit 0 once the trace is published and delivered");
  app.add_option("--record", record_dir, "Record each live device to a hid-recorder trace in this folder");
  app.add_option("--settings-dir", settings_dir, "The tablets' settings files (VVVV-PPPP.json, default.json)")
      ->capture_default_str();
  app.add_flag("--list", list, "List the tablets found and whether they can be opened, then exit");
  app.add_flag("-v,--verbose", verbose, "Say more");
  app.set_version_flag("--version", std::string(SKETCH_VERSION));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (list) {
    SettingsStore settings(nullptr, settings_dir);
    return list_tablets(settings);
  }

  if (pub.socket_path.empty()) pub.socket_path = proto::default_socket_path();
  if (pub.json_socket_path.empty()) pub.json_socket_path = proto::json_socket_path_for(pub.socket_path);
  if (!group.empty()) pub.group = group;
  ::signal(SIGPIPE, SIG_IGN);

  try {
    Loop loop;
    // Signals as events: SIGTERM/SIGINT end open strokes, tell clients, remove the socket.
    sigset_t mask;
    sigemptyset(&mask);
    sigaddset(&mask, SIGTERM);
    sigaddset(&mask, SIGINT);
    sigprocmask(SIG_BLOCK, &mask, nullptr);
    const int sig_fd = ::signalfd(-1, &mask, SFD_NONBLOCK | SFD_CLOEXEC);

    Publisher publisher(loop, pub);
    SettingsStore settings(&loop, settings_dir);
    replay.settings = &settings;
    int next_id = 1;
    std::unique_ptr<ReplaySource> source;
    std::unique_ptr<LiveDevices> live;
    if (!replay_path.empty()) {
      hid::TraceReadOptions ro;
      ro.allow_missing_descriptor = true;  // decoded from its ids and the table, or refused by the decoder
      auto trace = hid::read_trace_file(replay_path, ro);
      if (!trace) throw InputError(replay_path, trace.error().position, trace.error().reason);
      replay.decode.protocol = protocol;
      if (!device.empty()) {
        const auto id = hid::parse_usb_id(device);
        if (!id) throw std::runtime_error("--device must be VID:PID in hex");
        replay.decode.vendor_id = id->vendor_id, replay.decode.product_id = id->product_id;
      }
      source = std::make_unique<ReplaySource>(loop, publisher, std::move(*trace), replay, next_id);
      if (wait_clients == 0) source->start();
      else publisher.on_client_ready = [&] {
        if (publisher.ready_clients() >= wait_clients) source->start();
      };
    } else {
      live = std::make_unique<LiveDevices>(loop, publisher, LiveOptions{record_dir, verbose, &settings}, next_id);
      live->scan();
    }

    settings.on_change = [&] {
      if (source) source->apply_settings();
      if (live) live->apply_settings();
      if (verbose) log("settings in {} changed: applied", settings.dir());
    };

    // --exit-when-done: once the replay finished, wait for every queue to drain. This
    // timer runs only then; an idle daemon has no timer at all.
    const int done_fd = ::timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
    int drain_ticks = 0;
    loop.add(done_fd, EPOLLIN, [&](std::uint32_t) {
      std::uint64_t x;
      [[maybe_unused]] auto r = ::read(done_fd, &x, sizeof x);
      if (publisher.flushed() || ++drain_ticks > 500) loop.stop();  // at most 10 s for stalled clients
    });
    if (source && exit_when_done) {
      source->on_finished = [&] {
        itimerspec t{};
        t.it_value.tv_nsec = t.it_interval.tv_nsec = 20'000'000;
        ::timerfd_settime(done_fd, 0, &t, nullptr);
      };
    }
    loop.add(sig_fd, EPOLLIN, [&](std::uint32_t) {
      signalfd_siginfo si;
      [[maybe_unused]] auto r = ::read(sig_fd, &si, sizeof si);
      if (verbose) log("signal {}, shutting down", si.ssi_signo);
      loop.stop();
    });
    // Readiness for systemd (Type=notify); harmless without it.
    sd_notify(0, "READY=1");
    if (verbose) log("listening on {} and {}", pub.socket_path, pub.json_socket_path);
    loop.run();

    sd_notify(0, "STOPPING=1");
    if (source) source->stop(StrokeEndReason::end_of_input);
    if (live) live->stop(StrokeEndReason::end_of_input);
    publisher.shutdown();
    ::close(done_fd);
    ::close(sig_fd);
    return 0;
  } catch (const std::exception& e) {
    log("{}", e.what());
    return 1;
  }
}
