#include "sketch/client.h"

#include <fcntl.h>
#include <poll.h>
#include <span>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <deque>
#include <string>
#include <vector>

#include "sketch/wire.hpp"

#ifndef SKETCH_VERSION
#define SKETCH_VERSION "0.0.0"
#endif

struct sketch_client {
  static constexpr std::size_t kBatch = 32, kSlot = 16384;  // packets per recvmmsg, bytes each
  int fd = -1;
  std::deque<sketch_event> pending;
  std::vector<std::uint8_t> buf = std::vector<std::uint8_t>(kBatch * kSlot);
  std::vector<sketch::wire::Record> recs;
  int failed = 0;
  int rcvtimeo_ms = -2;  // the SO_RCVTIMEO last set (-1 = none, wait forever)
};

namespace {

using namespace sketch::wire;

int queue_events(sketch_client* c, std::span<const std::uint8_t> packet);

std::int64_t now_ms() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t(ts.tv_sec) * 1000 + ts.tv_nsec / 1'000'000;
}

// Reads the packets waiting (up to a batch, waiting up to timeout_ms for the first) and
// queues their events. 1 got packets, 0 timeout, negative error.
int read_packet(sketch_client* c, int timeout_ms) {
  mmsghdr msgs[sketch_client::kBatch];
  iovec iov[sketch_client::kBatch];
  for (std::size_t i = 0; i < sketch_client::kBatch; ++i) {
    iov[i] = {c->buf.data() + i * sketch_client::kSlot, sketch_client::kSlot};
    msgs[i] = mmsghdr{};
    msgs[i].msg_hdr.msg_iov = &iov[i];
    msgs[i].msg_hdr.msg_iovlen = 1;
  }
  // One syscall per wake-up: a blocking recvmmsg takes the first packet when it comes
  // (SO_RCVTIMEO bounds the wait) and whatever else is already waiting (MSG_WAITFORONE).
  // A socket the application made non-blocking, or an interrupted wait, falls back to
  // poll for the time that is left.
  int n;
  const std::int64_t deadline = timeout_ms > 0 ? now_ms() + timeout_ms : 0;
  bool use_poll = false, first = true;
  while (true) {
    const int left = timeout_ms <= 0 || first ? timeout_ms
                                              : static_cast<int>(std::max<std::int64_t>(0, deadline - now_ms()));
    first = false;
    if (timeout_ms > 0 && left == 0) return 0;
    if (left != 0 && !use_poll && left != c->rcvtimeo_ms) {
      timeval tv{left < 0 ? 0 : left / 1000, left < 0 ? 0 : (left % 1000) * 1000};
      if (::setsockopt(c->fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv) != 0) use_poll = true;
      else c->rcvtimeo_ms = left;
    }
    const int flags = left == 0 || use_poll ? MSG_DONTWAIT : MSG_WAITFORONE;
    n = ::recvmmsg(c->fd, msgs, sketch_client::kBatch, flags, nullptr);
    if (n > 0) break;
    if (n == 0) return -SKETCH_CLIENT_ECLOSED;
    if (errno != EINTR && errno != EAGAIN && errno != EWOULDBLOCK)
      return errno == ECONNRESET ? -SKETCH_CLIENT_ECLOSED : -SKETCH_CLIENT_EIO;
    if (left == 0) return 0;
    if (errno == EINTR) continue;
    if (!use_poll) {
      // EAGAIN from the blocking wait: its timeout ran out (timers never fire early), or
      // it came back at once because the application set O_NONBLOCK: poll from now on.
      if (timeout_ms > 0 && now_ms() >= deadline) return 0;
      use_poll = true;
      continue;
    }
    pollfd p{c->fd, POLLIN, 0};
    const int r = ::poll(&p, 1, left);
    if (r < 0 && errno != EINTR) return -SKETCH_CLIENT_EIO;
    if (r == 0) return 0;
  }
  // Errors after some packets are remembered and reported once those packets' events
  // were delivered (recvmmsg counts an end of stream as a packet of length 0).
  for (int i = 0; i < n; ++i) {
    int r = 0;
    if (msgs[i].msg_len == 0) r = -SKETCH_CLIENT_ECLOSED;
    else if (msgs[i].msg_hdr.msg_flags & MSG_TRUNC) r = -SKETCH_CLIENT_EPROTOCOL;
    else r = queue_events(c, {c->buf.data() + i * sketch_client::kSlot, msgs[i].msg_len});
    if (r < 0) {
      c->failed = r;
      return c->pending.empty() ? r : 1;
    }
  }
  return 1;
}

int queue_events(sketch_client* c, std::span<const std::uint8_t> packet) {
  if (!records(packet, c->recs)) return -SKETCH_CLIENT_EPROTOCOL;
  for (const Record& rec : c->recs) {
    sketch_event ev{};
    switch (static_cast<Type>(rec.type)) {
      case Type::device: {
        auto m = read_device(rec);
        if (!m) return -SKETCH_CLIENT_EPROTOCOL;
        ev.type = SKETCH_EVENT_DEVICE;
        ev.u.device.id = m->device;
        ev.u.device.vendor_id = m->vendor_id;
        ev.u.device.product_id = m->product_id;
        ev.u.device.width_mm = m->width_mm;
        ev.u.device.height_mm = m->height_mm;
        ev.u.device.x_max = m->x_max;
        ev.u.device.y_max = m->y_max;
        ev.u.device.pressure_max = m->pressure_max;
        std::snprintf(ev.u.device.name, sizeof ev.u.device.name, "%s", m->name.c_str());
        break;
      }
      case Type::device_removed: {
        auto m = read_device_removed(rec);
        if (!m) return -SKETCH_CLIENT_EPROTOCOL;
        ev.type = SKETCH_EVENT_DEVICE_REMOVED;
        ev.u.device.id = m->device;
        break;
      }
      case Type::sample: {
        auto m = read_sample(rec);
        if (!m) return -SKETCH_CLIENT_EPROTOCOL;
        ev.type = SKETCH_EVENT_SAMPLE;
        auto& s = ev.u.sample;
        s.device = m->device, s.stroke = m->stroke, s.seq = m->seq, s.t_us = m->t_us;
        s.x = m->x, s.y = m->y, s.pressure = m->pressure, s.pressure_raw = m->pressure_raw;
        s.tilt_x = m->tilt_x, s.tilt_y = m->tilt_y, s.buttons = m->buttons, s.tool = m->tool, s.flags = m->flags;
        break;
      }
      case Type::stroke_begin: {
        auto m = read_stroke_begin(rec);
        if (!m) return -SKETCH_CLIENT_EPROTOCOL;
        ev.type = SKETCH_EVENT_STROKE_BEGIN;
        ev.u.stroke.device = m->device, ev.u.stroke.stroke = m->stroke, ev.u.stroke.t_us = m->t_us;
        break;
      }
      case Type::stroke_end: {
        auto m = read_stroke_end(rec);
        if (!m) return -SKETCH_CLIENT_EPROTOCOL;
        ev.type = SKETCH_EVENT_STROKE_END;
        ev.u.stroke.device = m->device, ev.u.stroke.stroke = m->stroke, ev.u.stroke.t_us = m->t_us;
        ev.u.stroke.reason = m->reason;
        break;
      }
      case Type::dropped: {
        auto m = read_dropped(rec);
        if (!m) return -SKETCH_CLIENT_EPROTOCOL;
        ev.type = SKETCH_EVENT_DROPPED;
        ev.u.dropped.count = m->count;
        break;
      }
      case Type::error: return -SKETCH_CLIENT_ECLOSED;
      default: continue;  // unknown records are skipped: newer daemons may add some
    }
    c->pending.push_back(ev);
  }
  return 1;
}

}  // namespace

extern "C" {

char* sketch_client_default_path(char* buf, unsigned size) {
  const char* run = std::getenv("XDG_RUNTIME_DIR");
  std::string path = run && *run ? std::string(run) + "/sketchd/samples.sock"
                                 : "/tmp/sketchd-" + std::to_string(::getuid()) + "/samples.sock";
  if (path.size() + 1 > size) return nullptr;
  std::memcpy(buf, path.c_str(), path.size() + 1);
  return buf;
}

sketch_client* sketch_client_connect(const char* socket_path, int* error) {
  auto fail = [&](int e, sketch_client* c) -> sketch_client* {
    if (error) *error = e;
    if (c) {
      if (c->fd >= 0) ::close(c->fd);
      delete c;
    }
    return nullptr;
  };
  char def[512];
  if (!socket_path) socket_path = sketch_client_default_path(def, sizeof def);
  if (!socket_path) return fail(SKETCH_CLIENT_ESOCKET, nullptr);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (std::strlen(socket_path) >= sizeof addr.sun_path) return fail(SKETCH_CLIENT_ESOCKET, nullptr);
  std::strcpy(addr.sun_path, socket_path);
  auto* c = new sketch_client;  // NOLINT: owned by the caller through the C API
  c->fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (c->fd < 0) return fail(SKETCH_CLIENT_ESOCKET, c);
  if (::connect(c->fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) return fail(SKETCH_CLIENT_ESOCKET, c);
  Writer w;
  w.hello(Hello{});
  if (::send(c->fd, w.bytes().data(), w.bytes().size(), MSG_NOSIGNAL) < 0) return fail(SKETCH_CLIENT_ESOCKET, c);
  // WELCOME (or ERROR) comes first.
  pollfd p{c->fd, POLLIN, 0};
  if (::poll(&p, 1, 5000) <= 0) return fail(SKETCH_CLIENT_EPROTOCOL, c);
  ssize_t n = ::recv(c->fd, c->buf.data(), sketch_client::kSlot, 0);
  if (n <= 0) return fail(SKETCH_CLIENT_ECLOSED, c);
  if (!records({c->buf.data(), static_cast<std::size_t>(n)}, c->recs) || c->recs.empty())
    return fail(SKETCH_CLIENT_EPROTOCOL, c);
  if (c->recs[0].type == static_cast<std::uint16_t>(Type::error)) return fail(SKETCH_CLIENT_EREFUSED, c);
  auto welcome = read_welcome(c->recs[0]);
  if (!welcome || welcome->major != kMajor) return fail(SKETCH_CLIENT_EREFUSED, c);
  // The devices already present come in the same packet, after WELCOME.
  if (queue_events(c, {c->buf.data(), static_cast<std::size_t>(n)}) < 0) return fail(SKETCH_CLIENT_EPROTOCOL, c);
  if (error) *error = SKETCH_CLIENT_OK;
  return c;
}

int sketch_client_fd(const sketch_client* c) { return c ? c->fd : -1; }

int sketch_client_next(sketch_client* c, sketch_event* ev, int timeout_ms) {
  if (!c || !ev) return -SKETCH_CLIENT_EIO;
  while (c->pending.empty()) {
    if (c->failed) return c->failed;
    const int r = read_packet(c, timeout_ms);
    if (r < 0) return c->failed = r;
    if (r == 0) return 0;
  }
  *ev = c->pending.front();
  c->pending.pop_front();
  return 1;
}

void sketch_client_close(sketch_client* c) {
  if (!c) return;
  if (c->fd >= 0) ::close(c->fd);
  delete c;
}

const char* sketch_client_strerror(int e) {
  switch (e < 0 ? -e : e) {
    case SKETCH_CLIENT_OK: return "success";
    case SKETCH_CLIENT_ESOCKET: return "cannot connect to sketchd (is it running? see sketchd --list)";
    case SKETCH_CLIENT_EPROTOCOL: return "sketchd sent a malformed message";
    case SKETCH_CLIENT_EREFUSED: return "sketchd refused the connection (protocol version)";
    case SKETCH_CLIENT_ECLOSED: return "sketchd closed the connection";
    case SKETCH_CLIENT_EIO: return "read error on the sketchd socket";
    default: return "unknown error";
  }
}

const char* sketch_client_version(void) { return SKETCH_VERSION " (protocol 1.0)"; }

}  // extern "C"
