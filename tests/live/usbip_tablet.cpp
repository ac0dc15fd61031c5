// usbip-tablet: a whole USB tablet, emulated in user space and attached to the kernel's
// USB/IP virtual host controller (vhci-hcd) over a socket pair, so that the real USB stack
// (usbcore, usbhid, hidraw, usbfs) sees it. It answers every control request itself —
// device, configuration, HID and report descriptors, and the string descriptors recorded
// with the trace (a Huion's parameter string 200, which libusb reads to switch the tablet
// to vendor mode) — and plays the trace's reports on its interrupt IN endpoint. Test helper
// for tests/live (runs inside the QEMU guest); not installed.
//
//   usbip-tablet TRACE [--speed X] [--after-string N] [--burst-end N]
//
// With --after-string N the reports start only once string descriptor N was read, as a
// Huion starts its vendor reports. --burst-end N sends the last N reports back to back, as
// fast as the host takes them, and unplugs right after: reports still queued in the
// kernel when the device goes must not be lost. When the reports are played the tablet is unplugged
// (the socket closes and vhci-hcd disconnects the device). Prints each string descriptor
// request ("STRING 200") and "SENT n" at the end.
#include <arpa/inet.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <deque>
#include <string>
#include <vector>

#include "hid/trace.hpp"

namespace {

constexpr std::uint32_t kCmdSubmit = 1, kCmdUnlink = 2, kRetSubmit = 3, kRetUnlink = 4;
constexpr int kStall = -EPIPE;

// Later than this, a report's time is moved: the tablet was not running.
constexpr std::int64_t kStallUs = 4000;

std::int64_t now_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}

// The USB/IP header: 48 bytes, big-endian words (the setup packet is raw bytes).
struct Header {
  std::uint32_t w[12];
};

bool read_all(int fd, void* p, std::size_t n) {
  auto* b = static_cast<std::uint8_t*>(p);
  while (n) {
    const ssize_t r = ::read(fd, b, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    b += r, n -= static_cast<std::size_t>(r);
  }
  return true;
}

bool write_all(int fd, const void* p, std::size_t n) {
  const auto* b = static_cast<const std::uint8_t*>(p);
  while (n) {
    const ssize_t r = ::write(fd, b, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    b += r, n -= static_cast<std::size_t>(r);
  }
  return true;
}

// RET_SUBMIT: IN data follows the header; an OUT transfer reports the bytes it took.
bool reply(int fd, std::uint32_t seq, int status, const std::vector<std::uint8_t>& data = {},
           std::size_t out_taken = 0) {
  Header h{};
  h.w[0] = htonl(kRetSubmit), h.w[1] = htonl(seq);
  h.w[5] = htonl(static_cast<std::uint32_t>(status));
  h.w[6] = htonl(static_cast<std::uint32_t>(data.empty() ? out_taken : data.size()));
  return write_all(fd, &h, sizeof h) && (data.empty() || write_all(fd, data.data(), data.size()));
}

std::vector<std::uint8_t> utf16_string(const std::string& s) {
  std::vector<std::uint8_t> d{static_cast<std::uint8_t>(2 + 2 * s.size()), 0x03};
  for (char c : s) d.push_back(static_cast<std::uint8_t>(c)), d.push_back(0);
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  double speed = 1;
  int after_string = -1;
  std::size_t burst_end = 0;
  CLI::App app{"usbip-tablet: a USB tablet emulated over USB/IP (vhci-hcd) from a trace"};
  app.add_option("trace", path, "hid-recorder trace (with its string descriptors)")->required();
  app.add_option("--speed", speed, "Replay speed factor")->check(CLI::PositiveNumber);
  app.add_option("--after-string", after_string, "Start the reports once this string was read");
  app.add_option("--burst-end", burst_end, "Send the last N reports back to back");
  CLI11_PARSE(app, argc, argv);
  // Below the reader's priority, as uhid-replay (uhid_replay.cpp says why).
  errno = 0;
  if (::nice(10) == -1 && errno != 0) std::fprintf(stderr, "usbip-tablet: nice: %s\n", std::strerror(errno));
  auto trace = sketch::hid::read_trace_file(path);
  if (!trace || trace->devices.empty() || !trace->devices[0].has_descriptor) {
    std::fprintf(stderr, "usbip-tablet: %s: no device with a report descriptor\n", path.c_str());
    return 1;
  }
  const sketch::hid::TraceDevice& d = trace->devices[0];
  const std::uint16_t vid = static_cast<std::uint16_t>(d.vendor_id.value_or(0));
  const std::uint16_t pid = static_cast<std::uint16_t>(d.product_id.value_or(0));
  const auto rlen = static_cast<std::uint16_t>(d.descriptor.size());
  // clang-format off
  const std::vector<std::uint8_t> device_desc = {
      18, 0x01, 0x00, 0x02, 0, 0, 0, 64, std::uint8_t(vid), std::uint8_t(vid >> 8),
      std::uint8_t(pid), std::uint8_t(pid >> 8), 0x00, 0x01, 1, 2, 0, 1};
  const std::vector<std::uint8_t> config_desc = {
      9, 0x02, 34, 0, 1, 1, 0, 0x80, 50,                                         // configuration
      9, 0x04, 0, 0, 1, 3, 0, 0, 0,                                              // interface: HID
      9, 0x21, 0x11, 0x01, 0, 1, 0x22, std::uint8_t(rlen), std::uint8_t(rlen >> 8),  // HID
      7, 0x05, 0x81, 0x03, 64, 0, 1};                                            // interrupt IN, 1 ms
  // clang-format on

  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
    return std::perror("socketpair"), 1;
  {
    FILE* attach = std::fopen("/sys/devices/platform/vhci_hcd.0/attach", "w");
    if (!attach) return std::perror("usbip-tablet: vhci_hcd attach"), 1;
    // port 0, the kernel's end of the pair, bus 1 device 2, full speed
    std::fprintf(attach, "0 %d %u 2", sv[1], (1u << 16) | 2u);
    if (std::fclose(attach) != 0) return std::perror("usbip-tablet: vhci_hcd attach"), 1;
  }
  ::close(sv[1]);
  const int fd = sv[0];

  std::deque<std::uint32_t> in_urbs;  // pending interrupt IN transfers (their seqnums)
  bool switched = after_string < 0;
  std::size_t next = 0;
  std::int64_t t0 = -1;
  const std::int64_t first = d.events.empty() ? 0 : d.events.front().t_us;
  long sent = 0, stalls = 0;
  std::int64_t longest_us = 0, stalled_us = 0;
  const std::int64_t give_up = now_us() + 30'000'000;  // to start: a test fails, never hangs
  while (next < d.events.size()) {
    if (t0 < 0 && now_us() > give_up) {
      std::printf("usbip-tablet: no report sent in 30 s (%s)\n",
                  !switched ? "the string that switches to vendor mode was not read"
                            : "nobody opened the device");
      break;
    }
    // Due: the next report, once the host listens (an IN transfer is pending) and the
    // tablet is in vendor mode.
    int timeout = 1000;
    if (switched && !in_urbs.empty()) {
      if (t0 < 0) t0 = now_us() + 200'000;  // let the opener finish its set-up
      const std::int64_t due =
          t0 + static_cast<std::int64_t>((d.events[next].t_us - first) / speed);
      const bool burst = next + burst_end >= d.events.size();
      const std::int64_t wait = burst ? 0 : due - now_us();
      // Paced as a tablet is (uhid_replay.cpp says why): a report sent late moves the
      // later ones by as much, never a backlog at once.
      if (!burst && -wait > kStallUs) t0 += -wait, ++stalls, stalled_us += -wait, longest_us = std::max(longest_us, -wait);
      if (wait <= 0) {
        const auto data = d.data(d.events[next++]);
        if (!reply(fd, in_urbs.front(), 0, {data.begin(), data.end()})) break;
        in_urbs.pop_front();
        ++sent;
        continue;
      }
      timeout = static_cast<int>((wait + 999) / 1000);
    }
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, timeout);
    if (r < 0 && errno != EINTR) break;
    if (r <= 0) continue;
    Header h;
    if (!read_all(fd, &h, sizeof h)) break;
    const std::uint32_t cmd = ntohl(h.w[0]), seq = ntohl(h.w[1]), dir = ntohl(h.w[3]),
                        ep = ntohl(h.w[4]);
    if (cmd == kCmdUnlink) {
      const std::uint32_t victim = ntohl(h.w[5]);
      int status = 0;
      for (auto it = in_urbs.begin(); it != in_urbs.end(); ++it)
        if (*it == victim) {
          in_urbs.erase(it);
          status = -ECONNRESET;
          break;
        }
      Header u{};
      u.w[0] = htonl(kRetUnlink), u.w[1] = htonl(seq),
      u.w[5] = htonl(static_cast<std::uint32_t>(status));
      if (!write_all(fd, &u, sizeof u)) break;
      continue;
    }
    if (cmd != kCmdSubmit) break;
    const auto length = static_cast<std::int32_t>(ntohl(h.w[6]));
    std::vector<std::uint8_t> out;
    if (dir == 0 && length > 0) {  // OUT data follows the header
      out.resize(static_cast<std::size_t>(length));
      if (!read_all(fd, out.data(), out.size())) break;
    }
    if (ep != 0) {
      if (dir == 1)
        in_urbs.push_back(seq);
      else if (!reply(fd, seq, 0, {}, out.size()))
        break;  // no OUT endpoint is declared; accept anyway
      continue;
    }
    std::uint8_t setup[8];
    std::memcpy(setup, &h.w[10], 8);
    const std::uint8_t type = setup[0], request = setup[1];
    const int value = setup[2] | setup[3] << 8, wlength = setup[6] | setup[7] << 8;
    std::vector<std::uint8_t> answer;
    int status = 0;
    if (type == 0x80 && request == 6) {  // GET_DESCRIPTOR
      const int kind = value >> 8, index = value & 0xff;
      if (kind == 1)
        answer = device_desc;
      else if (kind == 2)
        answer = config_desc;
      else if (kind == 3) {
        std::printf("STRING %d\n", index);
        std::fflush(stdout);
        if (index == 0)
          answer = {4, 0x03, 0x09, 0x04};
        else if (index == 1)
          answer = utf16_string("Sketchform tests");
        else if (index == 2)
          answer = utf16_string(d.name.empty() ? "usbip-tablet" : d.name);
        else if (auto s = d.strings.find(index); s != d.strings.end())
          answer = s->second;
        else
          status = kStall;
        if (index == after_string) switched = true;
      } else
        status = kStall;  // device qualifier, BOS, ...: a full-speed USB 2.0 device has none
    } else if (type == 0x81 && request == 6 && (value >> 8) == 0x22) {  // the report descriptor
      answer = d.descriptor;
    } else if (type == 0x80 && request == 0) {  // GET_STATUS
      answer = {0, 0};
    } else if ((type == 0x00 && request == 9) || (type == 0x01 && request == 11) ||
               (type == 0x21 && request == 0x0a) || (type == 0x02 && request == 1)) {
      // SET_CONFIGURATION, SET_INTERFACE, HID SET_IDLE, CLEAR_FEATURE(halt): done
    } else if (type == 0x21 && request == 0x09) {  // HID SET_REPORT
      fmt::print("SET_REPORT {:02x}\n", fmt::join(out, " "));
      std::fflush(stdout);
    } else {
      status = kStall;
    }
    if (answer.size() > static_cast<std::size_t>(wlength))
      answer.resize(static_cast<std::size_t>(wlength));
    if (!reply(fd, seq, status, answer, status == 0 ? out.size() : 0)) break;
  }
  // Unplugged: vhci-hcd sees the socket close and disconnects the device.
  ::close(fd);
  if (stalls)
    std::printf("STALLED %ld times, the longest %lld ms, %lld ms in all (the later reports moved by as much)\n", stalls,
                static_cast<long long>(longest_us / 1000), static_cast<long long>(stalled_us / 1000));
  std::printf("SENT %ld\n", sent);
  return sent == static_cast<long>(d.events.size()) ? 0 : 1;
}
