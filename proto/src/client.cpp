#include "sketch/client.hpp"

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

#include "proto/socket_path.hpp"
#include "proto/wire.hpp"

#ifndef SKETCH_VERSION
#define SKETCH_VERSION "0.0.0"
#endif

struct sketch::Client::State {
  static constexpr std::size_t kBatch = 32, kSlot = 16384;  // packets per recvmmsg, bytes each
  int fd = -1;
  std::deque<sketch::Event> pending;
  std::vector<std::uint8_t> buf = std::vector<std::uint8_t>(kBatch * kSlot);
  std::vector<sketch::wire::Record> recs;
  int failed = 0;
  int rcvtimeo_ms = -2;  // the SO_RCVTIMEO last set (-1 = none, wait forever)
};

// The C handle: the C++ client and nothing else.
struct sketch_client {
  std::unique_ptr<sketch::Client> client;
};

namespace {

using namespace sketch::wire;
using State = sketch::Client::State;

int queue_events(State* c, std::span<const std::uint8_t> packet);

std::int64_t now_ms() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t(ts.tv_sec) * 1000 + ts.tv_nsec / 1'000'000;
}

// Reads the packets waiting (up to a batch, waiting up to timeout_ms for the first) and
// queues their events. 1 got packets, 0 timeout, negative error.
int read_packet(State* c, int timeout_ms) {
  mmsghdr msgs[State::kBatch];
  iovec iov[State::kBatch];
  for (std::size_t i = 0; i < State::kBatch; ++i) {
    iov[i] = {c->buf.data() + i * State::kSlot, State::kSlot};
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
    n = ::recvmmsg(c->fd, msgs, State::kBatch, flags, nullptr);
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
    else r = queue_events(c, {c->buf.data() + i * State::kSlot, msgs[i].msg_len});
    if (r < 0) {
      c->failed = r;
      return c->pending.empty() ? r : 1;
    }
  }
  return 1;
}

int queue_events(State* c, std::span<const std::uint8_t> packet) {
  if (!records(packet, c->recs)) return -SKETCH_CLIENT_EPROTOCOL;
  for (const Record& rec : c->recs) {
    if (rec.type == static_cast<std::uint16_t>(Type::error)) return -SKETCH_CLIENT_ECLOSED;
    bool known = false;
    auto ev = read_event(rec, known);
    if (!known) continue;  // unknown records are skipped: newer daemons may add some
    if (!ev) return -SKETCH_CLIENT_EPROTOCOL;
    c->pending.push_back(std::move(*ev));
  }
  return 1;
}

// The C API's view of an event.
sketch_event to_c(const sketch::Event& event) {
  sketch_event ev{};
  struct Visitor {
    sketch_event& ev;
    void operator()(const sketch::DeviceInfo& m) const {
      ev.type = SKETCH_EVENT_DEVICE;
      auto& d = ev.u.device;
      d.id = static_cast<std::uint32_t>(m.id);
      d.vendor_id = static_cast<std::uint16_t>(m.vendor_id), d.product_id = static_cast<std::uint16_t>(m.product_id);
      d.width_mm = static_cast<float>(m.width_mm.value_or(0)), d.height_mm = static_cast<float>(m.height_mm.value_or(0));
      d.x_max = static_cast<std::int32_t>(m.x_max), d.y_max = static_cast<std::int32_t>(m.y_max);
      d.pressure_max = m.max_pressure;
      std::snprintf(d.name, sizeof d.name, "%s", m.name.c_str());
    }
    void operator()(const sketch::DeviceRemoved& m) const {
      ev.type = SKETCH_EVENT_DEVICE_REMOVED;
      ev.u.device.id = static_cast<std::uint32_t>(m.device);
    }
    void operator()(const sketch::Sample& m) const {
      ev.type = SKETCH_EVENT_SAMPLE;
      auto& s = ev.u.sample;
      s.device = static_cast<std::uint32_t>(m.device), s.stroke = static_cast<std::uint32_t>(m.stroke.value_or(0));
      s.seq = m.seq, s.t_us = m.t_us, s.x = m.x, s.y = m.y, s.pressure = m.pressure, s.pressure_raw = m.pressure_raw;
      s.tilt_x = static_cast<float>(m.tilt_x), s.tilt_y = static_cast<float>(m.tilt_y), s.buttons = m.buttons;
      s.tool = static_cast<int>(m.tool), s.flags = m.flags;
      s.distance = m.distance, s.tool_serial = m.tool_serial, s.tool_type = m.tool_type;
    }
    void operator()(const sketch::StrokeBegin& m) const {
      ev.type = SKETCH_EVENT_STROKE_BEGIN;
      ev.u.stroke.device = static_cast<std::uint32_t>(m.device), ev.u.stroke.stroke = static_cast<std::uint32_t>(m.stroke);
      ev.u.stroke.t_us = m.t_us;
    }
    void operator()(const sketch::StrokeEnd& m) const {
      ev.type = SKETCH_EVENT_STROKE_END;
      ev.u.stroke.device = static_cast<std::uint32_t>(m.device), ev.u.stroke.stroke = static_cast<std::uint32_t>(m.stroke);
      ev.u.stroke.t_us = m.t_us;
      ev.u.stroke.reason = static_cast<int>(m.reason);
    }
    void operator()(const sketch::Proximity& m) const {
      ev.type = SKETCH_EVENT_PROXIMITY;
      ev.u.proximity.device = static_cast<std::uint32_t>(m.device), ev.u.proximity.t_us = m.t_us;
      ev.u.proximity.in = m.in ? 1 : 0;
    }
    void operator()(const sketch::PadEvent& m) const {
      ev.type = SKETCH_EVENT_PAD;
      auto& p = ev.u.pad;
      p.device = static_cast<std::uint32_t>(m.device), p.t_us = m.t_us, p.control = static_cast<int>(m.control);
      p.index = m.index, p.value = m.value, p.max = m.max;
    }
    void operator()(const sketch::PhaseChange&) const {}  // never on the wire
    void operator()(const sketch::Dropped& m) const {
      ev.type = SKETCH_EVENT_DROPPED;
      ev.u.dropped.count = m.count;
      ev.u.dropped.device = static_cast<std::uint32_t>(m.device);
    }
  };
  std::visit(Visitor{ev}, event);
  return ev;
}

}  // namespace

namespace sketch {

Client::Client() : s_(std::make_unique<State>()) {}

Client::~Client() {
  if (s_->fd >= 0) ::close(s_->fd);
}

std::unique_ptr<Client> Client::connect(const std::string& socket_path, int* error) {
  auto fail = [&](int e) -> std::unique_ptr<Client> {
    if (error) *error = e;
    return nullptr;
  };
  const std::string path = socket_path.empty() ? proto::default_socket_path() : socket_path;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.size() >= sizeof addr.sun_path) return fail(SKETCH_CLIENT_ESOCKET);
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  std::unique_ptr<Client> client(new Client);
  State* c = client->s_.get();
  c->fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (c->fd < 0) return fail(SKETCH_CLIENT_ESOCKET);
  if (::connect(c->fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) return fail(SKETCH_CLIENT_ESOCKET);
  Writer w;
  w.hello(Hello{});
  if (::send(c->fd, w.bytes().data(), w.bytes().size(), MSG_NOSIGNAL) < 0) return fail(SKETCH_CLIENT_ESOCKET);
  // WELCOME (or ERROR) comes first.
  pollfd p{c->fd, POLLIN, 0};
  if (::poll(&p, 1, 5000) <= 0) return fail(SKETCH_CLIENT_EPROTOCOL);
  ssize_t n = ::recv(c->fd, c->buf.data(), State::kSlot, 0);
  if (n <= 0) return fail(SKETCH_CLIENT_ECLOSED);
  if (!records({c->buf.data(), static_cast<std::size_t>(n)}, c->recs) || c->recs.empty())
    return fail(SKETCH_CLIENT_EPROTOCOL);
  if (c->recs[0].type == static_cast<std::uint16_t>(Type::error)) return fail(SKETCH_CLIENT_EREFUSED);
  auto welcome = read_welcome(c->recs[0]);
  if (!welcome || welcome->major != kMajor) return fail(SKETCH_CLIENT_EREFUSED);
  // The devices already present come in the same packet, after WELCOME (which the event
  // reader skips).
  if (queue_events(c, {c->buf.data(), static_cast<std::size_t>(n)}) < 0) return fail(SKETCH_CLIENT_EPROTOCOL);
  if (error) *error = SKETCH_CLIENT_OK;
  return client;
}

int Client::fd() const { return s_->fd; }

int Client::next(Event& out, int timeout_ms) {
  State* c = s_.get();
  while (c->pending.empty()) {
    if (c->failed) return c->failed;
    const int r = read_packet(c, timeout_ms);
    if (r < 0) return c->failed = r;
    if (r == 0) return 0;
  }
  out = std::move(c->pending.front());
  c->pending.pop_front();
  return 1;
}

}  // namespace sketch

extern "C" {

char* sketch_client_default_path(char* buf, unsigned size) {
  const std::string path = sketch::proto::default_socket_path();
  if (path.size() + 1 > size) return nullptr;
  std::memcpy(buf, path.c_str(), path.size() + 1);
  return buf;
}

sketch_client* sketch_client_connect(const char* socket_path, int* error) {
  auto client = sketch::Client::connect(socket_path ? socket_path : "", error);
  if (!client) return nullptr;
  return new sketch_client{std::move(client)};  // NOLINT: owned by the caller through the C API
}

int sketch_client_fd(const sketch_client* c) { return c ? c->client->fd() : -1; }

int sketch_client_next(sketch_client* c, sketch_event* ev, int timeout_ms) {
  if (!c || !ev) return -SKETCH_CLIENT_EIO;
  sketch::Event e;
  while (true) {
    const int r = c->client->next(e, timeout_ms);
    if (r != 1) return r;
    if (std::holds_alternative<sketch::PhaseChange>(e)) continue;  // not a C API event (never sent)
    *ev = to_c(e);
    return 1;
  }
}

void sketch_client_close(sketch_client* c) { delete c; }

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

const char* sketch_client_version(void) { return SKETCH_VERSION " (protocol 1.1)"; }

}  // extern "C"
