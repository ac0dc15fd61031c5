// uhid-replay: plays a hid-recorder trace through the kernel as a virtual HID device
// (/dev/uhid), the way hid-tools' hid-replay does, so that sketchd reads it from a real
// hidraw node: enumeration, the sysfs descriptor, feature reports, reads, and an unplug.
// Test helper for tests/live (runs inside the QEMU guest); not installed.
//
//   uhid-replay TRACE [--id VID:PID] [--speed X] [--unplug-after N] [--hold-ms MS]
//               [--wait-file PATH] [--burst-end N] [--cycles N] [--flood-ms MS --flood-rate HZ]
//               [--vanish-on-init]
//
// Waits until someone opens the hidraw node (UHID_OPEN) and, with --wait-file, until PATH
// exists (the test's clients are connected), then sends the trace's reports
// at their recorded spacing divided by --speed. --unplug-after N destroys the device right
// after the N-th report (mid-stroke, if the trace is in a stroke there); otherwise the
// device stays --hold-ms after the last report, then goes. Feature and output reports the
// host sends are printed ("SET_REPORT 02 02") and acknowledged; GET_REPORT is answered
// with an error, as a device without that report would. --burst-end N writes the last N
// reports (before the end or the unplug) back to back: they are still queued in the
// kernel when the device goes, and must not be lost.
//
// The hostile devices of the live test: --cycles N plugs and unplugs the device N times
// (each time a new device, its reports as above: with --unplug-after, mid-stroke);
// --flood-ms MS sends the trace's reports round and round at --flood-rate per second for
// MS milliseconds instead of at their spacing ("FLOOD n reports in ms ms", the rate it
// reached); --vanish-on-init destroys the device the moment the host sends it a feature
// or output report (its vendor initialization), without answering ("VANISHED");
// --silent-init never answers the host's feature reports and stays ("IGNORED SET_REPORT").
// --wait-added FILE holds each device's reports until FILE (the output of `sketch listen`,
// text or JSON) announces one device of its ids more than before the device was made: the
// daemon, not merely someone, has opened it (the kernel's own input handlers may open a
// node too), and not another replay's tablet announced meanwhile.
#include <fcntl.h>
#include <fmt/format.h>
#include <linux/uhid.h>
#include <poll.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <span>
#include <string>

#include "hid/trace.hpp"
#include "hid/usb_id.hpp"
#include "sketch/errors.hpp"

namespace {

std::int64_t now_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}

bool write_event(int fd, const uhid_event& ev) {
  const ssize_t n = ::write(fd, &ev, sizeof ev);
  if (n != static_cast<ssize_t>(sizeof ev)) {
    std::fprintf(stderr, "uhid-replay: write to /dev/uhid failed: %s\n",
                 n < 0 ? std::strerror(errno) : "short write");
    return false;
  }
  return true;
}

bool vanish_on_init = false, vanished = false, silent_init = false;
long open_timeout_ms = 30000;

// Handles what the kernel sends; returns false when the device can no longer be used.
bool handle(int fd, bool& opened) {
  uhid_event ev{};
  const ssize_t n = ::read(fd, &ev, sizeof ev);
  if (n < 0) return errno == EAGAIN || errno == EINTR;
  switch (ev.type) {
    case UHID_OPEN:
      opened = true;
      break;
    case UHID_CLOSE:
      opened = false;
      break;
    case UHID_OUTPUT:
      if (vanish_on_init) return vanished = true, false;
      fmt::print("OUTPUT {:02x}\n",
                 fmt::join(ev.u.output.data, ev.u.output.data + ev.u.output.size, " "));
      break;
    case UHID_SET_REPORT: {
      if (vanish_on_init) return vanished = true, false;
      if (silent_init) {  // never answered: the host waits for the kernel's timeout
        fmt::print("IGNORED SET_REPORT {:02x}\n", fmt::join(ev.u.set_report.data, ev.u.set_report.data + ev.u.set_report.size, " "));
        std::fflush(stdout);
        break;
      }
      fmt::print("SET_REPORT {:02x}\n",
                 fmt::join(ev.u.set_report.data, ev.u.set_report.data + ev.u.set_report.size, " "));
      uhid_event r{};
      r.type = UHID_SET_REPORT_REPLY;
      r.u.set_report_reply.id = ev.u.set_report.id;
      r.u.set_report_reply.err = 0;
      if (!write_event(fd, r)) return false;
      break;
    }
    case UHID_GET_REPORT: {
      uhid_event r{};
      r.type = UHID_GET_REPORT_REPLY;
      r.u.get_report_reply.id = ev.u.get_report.id;
      r.u.get_report_reply.err = EIO;
      if (!write_event(fd, r)) return false;
      break;
    }
    default:
      break;  // START, STOP
  }
  std::fflush(stdout);
  return true;
}

// Polls the uhid fd until `until_us` (or, with until_us < 0, until the node is opened).
bool serve(int fd, bool& opened, std::int64_t until_us) {
  while (true) {
    const std::int64_t now = now_us();
    if (until_us >= 0 && now >= until_us) return true;
    if (until_us < 0 && opened) return true;
    pollfd p{fd, POLLIN, 0};
    const int timeout = until_us < 0 ? static_cast<int>(open_timeout_ms) : static_cast<int>((until_us - now + 999) / 1000);
    const int r = ::poll(&p, 1, timeout);
    if (r < 0 && errno != EINTR) return false;
    if (r == 0 && until_us < 0) {
      std::printf("NOT OPENED in %ld ms\n", open_timeout_ms);
      std::fflush(stdout);
      return false;
    }
    if (r > 0 && !handle(fd, opened)) return false;
  }
}

// Later than this, a report's time is moved: the replay was not running.
constexpr std::int64_t kStallUs = 4000;

struct Run {
  double speed = 1;
  long unplug_after = -1, hold_ms = 300, burst_end = 0, flood_ms = 0, flood_rate = 10000;
  long vid = -1, pid = -1;
  std::string wait_file, wait_added;
};

// Devices of these ids FILE announces so far: "device N added: NAME (vvvv:pppp)" lines of
// `sketch listen`, or its JSON device records. Only this device's ids count: another
// replay's tablet, announced while this one waits (its init not answered yet), is not it.
long announced(const std::string& file, unsigned vid, unsigned pid) {
  FILE* f = std::fopen(file.c_str(), "r");
  if (!f) return 0;
  long n = 0;
  char line[4096];
  const std::string text_id = fmt::format("({:04x}:{:04x})", vid, pid);
  const std::string json_id = fmt::format("\"vendor_id\":{},\"product_id\":{}", vid, pid);
  while (std::fgets(line, sizeof line, f))
    if ((std::strstr(line, " added: ") && std::strstr(line, text_id.c_str())) ||
        (std::strstr(line, "\"type\":\"device\"") && std::strstr(line, json_id.c_str())))
      ++n;
  std::fclose(f);
  return n;
}

// One device from creation to destruction; returns the reports sent, or −1.
long run_once(const sketch::hid::TraceDevice& d, const Run& o) {
  const unsigned vid = static_cast<unsigned>(o.vid >= 0 ? o.vid : d.vendor_id.value_or(0));
  const unsigned pid = static_cast<unsigned>(o.pid >= 0 ? o.pid : d.product_id.value_or(0));
  const long before = o.wait_added.empty() ? 0 : announced(o.wait_added, vid, pid);
  const int fd = ::open("/dev/uhid", O_RDWR | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return std::fprintf(stderr, "uhid-replay: /dev/uhid: %s\n", std::strerror(errno)), -1;
  uhid_event create{};
  create.type = UHID_CREATE2;
  std::snprintf(reinterpret_cast<char*>(create.u.create2.name), sizeof create.u.create2.name, "%s",
                d.name.empty() ? "uhid-replay" : d.name.c_str());
  std::snprintf(reinterpret_cast<char*>(create.u.create2.phys), sizeof create.u.create2.phys,
                "uhid-replay/input0");
  create.u.create2.rd_size = static_cast<__u16>(d.descriptor.size());
  create.u.create2.bus = static_cast<__u16>(d.bus.value_or(3));
  create.u.create2.vendor = static_cast<__u32>(o.vid >= 0 ? o.vid : d.vendor_id.value_or(0));
  create.u.create2.product = static_cast<__u32>(o.pid >= 0 ? o.pid : d.product_id.value_or(0));
  std::memcpy(create.u.create2.rd_data, d.descriptor.data(), d.descriptor.size());
  if (!write_event(fd, create)) return ::close(fd), -1;
  auto destroy = [&] {
    uhid_event ev{};
    ev.type = UHID_DESTROY;
    write_event(fd, ev);
    ::close(fd);
  };
  auto send = [&](std::span<const std::uint8_t> data) {
    uhid_event in{};
    in.type = UHID_INPUT2;
    in.u.input2.size = static_cast<__u16>(std::min<std::size_t>(data.size(), UHID_DATA_MAX));
    std::memcpy(in.u.input2.data, data.data(), in.u.input2.size);
    return write_event(fd, in);
  };

  bool opened = false;
  for (int i = 0; !o.wait_file.empty() && ::access(o.wait_file.c_str(), F_OK) != 0; ++i) {
    if (i == 600)
      return std::fprintf(stderr, "uhid-replay: %s did not appear in 60 s\n", o.wait_file.c_str()), destroy(), -1;
    serve(fd, opened, now_us() + 100'000);
  }
  // Once opened, the opener's set-up (feature reports) — unless the announcement is waited
  // for, which comes after it.
  const bool served = serve(fd, opened, -1) && (!o.wait_added.empty() || serve(fd, opened, now_us() + 100'000));
  if (vanished) {
    destroy();
    std::printf("VANISHED during the host's initialization\n");
    return 0;
  }
  if (!served) return destroy(), -1;
  for (int i = 0; !o.wait_added.empty() && announced(o.wait_added, vid, pid) <= before; ++i) {
    if (i >= open_timeout_ms / 10) {
      std::printf("NOT ANNOUNCED in %ld ms\n", open_timeout_ms);
      return destroy(), -1;
    }
    if (!serve(fd, opened, now_us() + 10'000)) return destroy(), -1;
  }
  long sent = 0;
  if (o.flood_ms > 0) {
    // Round and round at the rate: each millisecond, the reports due by then.
    const std::int64_t t0 = now_us(), end = t0 + o.flood_ms * 1000;
    std::size_t k = 0;
    for (std::int64_t now = t0; now < end; now = now_us()) {
      const long due = static_cast<long>((now - t0) * o.flood_rate / 1'000'000);
      while (sent < due) {
        if (!send(d.data(d.events[k]))) return destroy(), -1;
        k = (k + 1) % d.events.size();
        ++sent;
      }
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 0) > 0 && !handle(fd, opened)) return destroy(), -1;
    }
    std::printf("FLOOD %ld reports in %lld ms\n", sent, static_cast<long long>((now_us() - t0) / 1000));
    destroy();
    return sent;
  }
  // Paced as a tablet is: it makes each report when its pen is sampled, so a report this
  // process could not send on time (its CPU was taken, as in a guest on a loaded host)
  // goes out late and every later one as late — never the backlog at once, which no
  // tablet sends and which would overflow the reader's kernel queue of 63 reports. (The
  // deliberate bursts of --burst-end are that test's point.)
  std::int64_t t0 = now_us();
  const std::int64_t first = d.events.empty() ? 0 : d.events.front().t_us;
  const long total = o.unplug_after >= 0 ? std::min<long>(o.unplug_after, long(d.events.size()))
                                         : long(d.events.size());
  long stalls = 0;
  std::int64_t longest_us = 0, stalled_us = 0;
  for (const auto& e : d.events) {
    const bool burst = sent + o.burst_end >= total;
    if (!burst) {
      const std::int64_t due = t0 + static_cast<std::int64_t>((e.t_us - first) / o.speed);
      if (!serve(fd, opened, due)) return destroy(), -1;
      if (const std::int64_t late = now_us() - due; late > kStallUs)
        t0 += late, ++stalls, stalled_us += late, longest_us = std::max(longest_us, late);
    }
    if (!send(d.data(e))) return destroy(), -1;
    if (++sent == o.unplug_after) break;
  }
  if (stalls)
    std::printf("STALLED %ld times, the longest %lld ms, %lld ms in all (the later reports moved by as much)\n", stalls,
                static_cast<long long>(longest_us / 1000), static_cast<long long>(stalled_us / 1000));
  if (sent != o.unplug_after) serve(fd, opened, now_us() + o.hold_ms * 1000);
  destroy();
  return sent;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path, id;
  Run o;
  long cycles = 1;
  CLI::App app{"uhid-replay: a hid-recorder trace as a virtual HID device through /dev/uhid"};
  app.add_option("trace", path, "hid-recorder trace")->required();
  app.add_option("--id", id, "Present the device as VID:PID (hex)");
  app.add_option("--speed", o.speed, "Replay speed factor")->check(CLI::PositiveNumber);
  app.add_option("--unplug-after", o.unplug_after, "Destroy the device right after this many reports");
  app.add_option("--hold-ms", o.hold_ms, "Keep the device this long after the last report");
  app.add_option("--wait-file", o.wait_file, "Start the reports only once this file exists");
  app.add_option("--burst-end", o.burst_end, "Send the last N reports back to back");
  app.add_option("--cycles", cycles, "Plug and unplug the device this many times")->check(CLI::PositiveNumber);
  app.add_option("--flood-ms", o.flood_ms, "Send the reports round and round for this long");
  app.add_option("--flood-rate", o.flood_rate, "Reports per second of --flood-ms")->check(CLI::PositiveNumber);
  app.add_flag("--vanish-on-init", vanish_on_init, "Vanish when the host sends a feature or output report");
  app.add_flag("--silent-init", silent_init, "Never answer the host's feature reports");
  app.add_option("--open-timeout-ms", open_timeout_ms, "Give up when nobody opens the device in this long");
  app.add_option("--wait-added", o.wait_added, "Send only once this `sketch listen` output announces the device");
  CLI11_PARSE(app, argc, argv);
  // Below the reader's priority: a tablet is hardware and takes no CPU from the daemon
  // reading it; its stand-in here must not either (it loses time instead, and its later
  // reports move by as much: run_once).
  errno = 0;
  if (::nice(10) == -1 && errno != 0) std::fprintf(stderr, "uhid-replay: nice: %s\n", std::strerror(errno));
  if (!id.empty()) {
    const auto usb = sketch::hid::parse_usb_id(id);
    if (!usb) return std::fprintf(stderr, "uhid-replay: --id VID:PID\n"), 2;
    o.vid = usb->vendor_id, o.pid = usb->product_id;
  }
  auto trace = sketch::hid::read_trace_file(path);
  if (!trace)
    return std::fprintf(stderr, "uhid-replay: %s\n",
                        sketch::located(path, trace.error().position, trace.error().reason).c_str()),
           1;
  if (trace->devices.empty() || !trace->devices[0].has_descriptor)
    return std::fprintf(stderr, "uhid-replay: %s: no device with a report descriptor\n", path.c_str()), 1;
  const sketch::hid::TraceDevice& d = trace->devices[0];
  if (d.descriptor.size() > HID_MAX_DESCRIPTOR_SIZE) return std::fprintf(stderr, "uhid-replay: descriptor too long\n"), 1;
  if (o.flood_ms > 0 && d.events.empty()) return std::fprintf(stderr, "uhid-replay: --flood-ms needs reports\n"), 2;
  long sent = 0;
  for (long c = 0; c < cycles; ++c) {
    const long n = run_once(d, o);
    if (n < 0) return 1;
    sent = n;
  }
  if (cycles > 1) std::printf("CYCLES %ld\n", cycles);
  if (o.flood_ms == 0 && !vanished) std::printf("SENT %ld\n", sent);
  return 0;
}
