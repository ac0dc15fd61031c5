// uhid-replay: plays a hid-recorder trace through the kernel as a virtual HID device
// (/dev/uhid), the way hid-tools' hid-replay does, so that sketchd reads it from a real
// hidraw node: enumeration, the sysfs descriptor, feature reports, reads, and an unplug.
// Test helper for tests/live (runs inside the QEMU guest); not installed.
//
//   uhid-replay TRACE [--id VID:PID] [--speed X] [--unplug-after N] [--hold-ms MS]
//               [--wait-file PATH] [--burst-end N]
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
      fmt::print("OUTPUT {:02x}\n",
                 fmt::join(ev.u.output.data, ev.u.output.data + ev.u.output.size, " "));
      break;
    case UHID_SET_REPORT: {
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
    const int timeout = until_us < 0 ? 30000 : static_cast<int>((until_us - now + 999) / 1000);
    const int r = ::poll(&p, 1, timeout);
    if (r < 0 && errno != EINTR) return false;
    if (r == 0 && until_us < 0) {
      std::fprintf(stderr, "uhid-replay: nobody opened the device in 30 s\n");
      return false;
    }
    if (r > 0 && !handle(fd, opened)) return false;
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string path, wait_file, id;
  double speed = 1;
  long unplug_after = -1, hold_ms = 300, burst_end = 0;
  CLI::App app{"uhid-replay: a hid-recorder trace as a virtual HID device through /dev/uhid"};
  app.add_option("trace", path, "hid-recorder trace")->required();
  app.add_option("--id", id, "Present the device as VID:PID (hex)");
  app.add_option("--speed", speed, "Replay speed factor")->check(CLI::PositiveNumber);
  app.add_option("--unplug-after", unplug_after,
                 "Destroy the device right after this many reports");
  app.add_option("--hold-ms", hold_ms, "Keep the device this long after the last report");
  app.add_option("--wait-file", wait_file, "Start the reports only once this file exists");
  app.add_option("--burst-end", burst_end, "Send the last N reports back to back");
  CLI11_PARSE(app, argc, argv);
  long vid = -1, pid = -1;
  if (!id.empty()) {
    const auto usb = sketch::hid::parse_usb_id(id);
    if (!usb) return std::fprintf(stderr, "uhid-replay: --id VID:PID\n"), 2;
    vid = usb->vendor_id, pid = usb->product_id;
  }
  auto trace = sketch::hid::read_trace_file(path);
  if (!trace)
    return std::fprintf(stderr, "uhid-replay: %s\n",
                        sketch::located(path, trace.error().position, trace.error().reason).c_str()),
           1;
  if (trace->devices.empty() || !trace->devices[0].has_descriptor)
    return std::fprintf(stderr, "uhid-replay: %s: no device with a report descriptor\n",
                        path.c_str()),
           1;
  const sketch::hid::TraceDevice& d = trace->devices[0];
  if (d.descriptor.size() > HID_MAX_DESCRIPTOR_SIZE)
    return std::fprintf(stderr, "uhid-replay: descriptor too long\n"), 1;

  const int fd = ::open("/dev/uhid", O_RDWR | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return std::fprintf(stderr, "uhid-replay: /dev/uhid: %s\n", std::strerror(errno)), 1;
  uhid_event create{};
  create.type = UHID_CREATE2;
  std::snprintf(reinterpret_cast<char*>(create.u.create2.name), sizeof create.u.create2.name, "%s",
                d.name.empty() ? "uhid-replay" : d.name.c_str());
  std::snprintf(reinterpret_cast<char*>(create.u.create2.phys), sizeof create.u.create2.phys,
                "uhid-replay/input0");
  create.u.create2.rd_size = static_cast<__u16>(d.descriptor.size());
  create.u.create2.bus = static_cast<__u16>(d.bus.value_or(3));
  create.u.create2.vendor = static_cast<__u32>(vid >= 0 ? vid : d.vendor_id.value_or(0));
  create.u.create2.product = static_cast<__u32>(pid >= 0 ? pid : d.product_id.value_or(0));
  std::memcpy(create.u.create2.rd_data, d.descriptor.data(), d.descriptor.size());
  if (!write_event(fd, create)) return 1;

  bool opened = false;
  for (int i = 0; !wait_file.empty() && ::access(wait_file.c_str(), F_OK) != 0; ++i) {
    if (i == 600)
      return std::fprintf(stderr, "uhid-replay: %s did not appear in 60 s\n", wait_file.c_str()), 1;
    serve(fd, opened, now_us() + 100'000);
  }
  if (!serve(fd, opened, -1)) return 1;
  serve(fd, opened, now_us() + 100'000);  // let the opener finish its set-up (feature reports)
  long sent = 0;
  const std::int64_t t0 = now_us();
  const std::int64_t first = d.events.empty() ? 0 : d.events.front().t_us;
  const long total = unplug_after >= 0 ? std::min<long>(unplug_after, long(d.events.size()))
                                       : long(d.events.size());
  for (const auto& e : d.events) {
    const bool burst = sent + burst_end >= total;
    if (!burst && !serve(fd, opened, t0 + static_cast<std::int64_t>((e.t_us - first) / speed)))
      return 1;
    const auto data = d.data(e);
    uhid_event in{};
    in.type = UHID_INPUT2;
    in.u.input2.size = static_cast<__u16>(std::min<std::size_t>(data.size(), UHID_DATA_MAX));
    std::memcpy(in.u.input2.data, data.data(), in.u.input2.size);
    if (!write_event(fd, in)) return 1;
    if (++sent == unplug_after) break;
  }
  if (sent != unplug_after) serve(fd, opened, now_us() + hold_ms * 1000);
  uhid_event destroy{};
  destroy.type = UHID_DESTROY;
  write_event(fd, destroy);
  ::close(fd);
  std::printf("SENT %ld\n", sent);
  return 0;
}
