#include "publisher.hpp"

#include <fcntl.h>
#include <grp.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <systemd/sd-daemon.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <stdexcept>

#include "log.hpp"
#include "proto/wire.hpp"
#include "sketch/session.hpp"

namespace sketch::daemon {

namespace {

// Stroke begin/end are never dropped, so a client that stops reading for good would grow
// its queue forever; past this many packets it is told it is too slow and disconnected.
constexpr std::size_t kMaxQueuedPackets = 65536;

std::runtime_error sys_error(const std::string& what) { return std::runtime_error(what + ": " + std::strerror(errno)); }

sockaddr_un unix_addr(const std::string& path) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (path.size() >= sizeof a.sun_path) throw std::runtime_error(fmt::format("socket path too long: {}", path));
  std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
  return a;
}

}  // namespace

Publisher::Publisher(Loop& loop, PublisherOptions o) : loop_(loop), opt_(std::move(o)) {
  // systemd socket activation: adopt the sockets it passes (binary = SEQPACKET, JSON =
  // STREAM), and leave their files alone at exit.
  if (opt_.socket_activation) {
    const int n = sd_listen_fds(1);
    for (int i = 0; i < n; ++i) {
      const int fd = SD_LISTEN_FDS_START + i;
      if (sd_is_socket_unix(fd, SOCK_SEQPACKET, 1, nullptr, 0) > 0) seq_fd_ = fd;
      else if (sd_is_socket_unix(fd, SOCK_STREAM, 1, nullptr, 0) > 0) json_fd_ = fd;
    }
    for (int fd : {seq_fd_, json_fd_})
      if (fd >= 0) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
  }
  if (seq_fd_ < 0) {
    owns_paths_ = true;
    seq_fd_ = listen_on(opt_.socket_path, SOCK_SEQPACKET);
  }
  if (json_fd_ < 0) json_fd_ = listen_on(opt_.json_socket_path, SOCK_STREAM);
  loop_.set_after([this] { flush_all(); });
  loop_.add(seq_fd_, EPOLLIN, [this](std::uint32_t) { accept_clients(seq_fd_, false); });
  loop_.add(json_fd_, EPOLLIN, [this](std::uint32_t) { accept_clients(json_fd_, true); });
}

Publisher::~Publisher() { shutdown(); }

int Publisher::listen_on(const std::string& path, int type) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(path).parent_path();
  gid_t gid = static_cast<gid_t>(-1);
  if (opt_.group) {
    const group* g = ::getgrnam(opt_.group->c_str());
    if (!g) throw std::runtime_error(fmt::format("--group {}: no such group", *opt_.group));
    gid = g->gr_gid;
  }
  if (!dir.empty() && !fs::exists(fs::symlink_status(dir))) {
    fs::create_directories(dir);
    ::chmod(dir.c_str(), opt_.group ? 0750 : 0700);
    if (opt_.group && ::chown(dir.c_str(), static_cast<uid_t>(-1), gid) != 0) throw sys_error("chown " + dir.string());
  }
  if (!dir.empty()) {
    // The socket's directory must be ours, a real directory (never followed through a
    // symlink), and writable by nobody else: another user who could replace the socket
    // could pose as sketchd.
    struct stat st{};
    if (::lstat(dir.c_str(), &st) != 0) throw sys_error("lstat " + dir.string());
    if (S_ISLNK(st.st_mode)) throw std::runtime_error(fmt::format("{} is a symbolic link: refusing it", dir.string()));
    if (!S_ISDIR(st.st_mode)) throw std::runtime_error(fmt::format("{} is not a directory", dir.string()));
    // A sticky directory (/tmp) lets nobody else remove or replace what we create in it.
    const bool sticky = st.st_mode & S_ISVTX;
    if (st.st_uid != ::geteuid() && st.st_uid != 0)
      throw std::runtime_error(fmt::format("{} belongs to uid {}, not to this user (uid {})", dir.string(), st.st_uid,
                                           ::geteuid()));
    if (!sticky && (st.st_mode & S_IWOTH || (!opt_.group && (st.st_mode & S_IWGRP))))
      throw std::runtime_error(fmt::format("{} is writable by others (mode {:o}): chmod go-w it", dir.string(),
                                           st.st_mode & 07777));
  }
  sockaddr_un addr = unix_addr(path);
  if (fs::exists(fs::symlink_status(path))) {
    // A live daemon answers; a stale socket refuses. Only the latter is removed.
    int probe = ::socket(AF_UNIX, type | SOCK_CLOEXEC, 0);
    const int r = ::connect(probe, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
    const int err = errno;
    ::close(probe);
    if (r == 0) throw std::runtime_error(fmt::format("sketchd is already running on {}", path));
    if (err != ECONNREFUSED)
      throw std::runtime_error(fmt::format("{} exists and is not a sketchd socket ({})", path, std::strerror(err)));
    ::unlink(path.c_str());
  }
  int fd = ::socket(AF_UNIX, type | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw sys_error("socket");
  const mode_t old = ::umask(opt_.group ? 0117 : 0177);
  const int b = ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  ::umask(old);
  if (b != 0) {
    ::close(fd);
    throw sys_error("bind " + path);
  }
  ::chmod(path.c_str(), opt_.group ? 0660 : 0600);
  if (opt_.group && ::chown(path.c_str(), static_cast<uid_t>(-1), gid) != 0) throw sys_error("chown " + path);
  if (::listen(fd, 128) != 0) throw sys_error("listen " + path);
  return fd;
}

std::string Publisher::refusal(int fd) {
  ucred cred{};
  socklen_t len = sizeof cred;
  if (::getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) != 0)
    return fmt::format("cannot tell who connected ({})", std::strerror(errno));
  // The file modes already keep others out; this holds even where they were loosened.
  if (!opt_.group && cred.uid != ::geteuid() && cred.uid != 0)
    return fmt::format("refused: uid {} is not the user this sketchd serves (uid {}); a kiosk shares it with "
                       "sketchd --group GROUP",
                       cred.uid, ::geteuid());
  if (clients_.size() >= opt_.max_clients)
    return fmt::format("refused: {} clients are connected, the most this sketchd takes (--max-clients)",
                       opt_.max_clients);
  return "";
}

void Publisher::accept_clients(int lfd, bool json) {
  while (true) {
    const int fd = ::accept4(lfd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;  // EAGAIN (or a transient error: try again on the next event)
    if (std::string why = refusal(fd); !why.empty()) {
      refusals_log_.bug(Culprit::client, json ? "JSON socket" : "binary socket", why, monotonic_us());
      if (json) {
        // No handshake on this socket: one error record, then the end.
        const std::string line = fmt::format("{{\"type\":\"error\",\"message\":\"{}\"}}\n", why);
        ::send(fd, line.data(), line.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
        ::close(fd);
        continue;
      }
      // The binary client hears it as the answer to its HELLO.
      Client& c = clients_[fd];
      c.fd = fd, c.refused = why;
      loop_.add(fd, EPOLLIN | EPOLLRDHUP, [this, fd](std::uint32_t ev) { on_client(fd, ev); });
      continue;
    }
    Client& c = clients_[fd];
    c.fd = fd;
    c.json = json;
    loop_.add(fd, EPOLLIN | EPOLLRDHUP, [this, fd](std::uint32_t ev) { on_client(fd, ev); });
    if (json) {
      // No handshake: the session header and the devices, then the stream.
      c.ready = true;
      enqueue_json(c, session_header_json() + "\n" + device_lines(), 0, false);
      if (on_client_ready) on_client_ready();
    }
  }
}

void Publisher::on_client(int fd, std::uint32_t events) {
  auto it = clients_.find(fd);
  if (it == clients_.end()) return;
  Client& c = it->second;
  if (events & (EPOLLERR | EPOLLHUP)) return close_client(fd);
  if (events & EPOLLIN) {
    if (!c.json && !c.ready) return handshake(c);
    // Ready clients have nothing more to say; read to notice EOF.
    char buf[512];
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) return close_client(fd);
  }
  if (events & EPOLLRDHUP) return close_client(fd);
  if (events & EPOLLOUT) flush(c);
}

void Publisher::handshake(Client& c) {
  std::vector<std::uint8_t> buf(wire::kMaxPacket);
  const ssize_t n = ::recv(c.fd, buf.data(), buf.size(), 0);
  if (n == 0 || (n < 0 && errno != EAGAIN)) return close_client(c.fd);
  if (n < 0) return;
  std::vector<wire::Record> recs;
  std::optional<wire::Hello> hello;
  if (wire::records({buf.data(), static_cast<std::size_t>(n)}, recs) && !recs.empty()) hello = wire::read_hello(recs[0]);
  auto refuse = [&](wire::ErrorCode code, const std::string& why) {
    // "client bug:" in the libinput manner: the client sent something we cannot use.
    wire::Writer w;
    w.error({code, why});
    ::send(c.fd, w.bytes().data(), w.bytes().size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    close_client(c.fd);
  };
  if (!c.refused.empty()) return refuse(wire::ErrorCode::refused, c.refused);
  if (!hello) return refuse(wire::ErrorCode::bad_hello, "client bug: the first message must be a HELLO record");
  if (hello->major != wire::kMajor)
    return refuse(wire::ErrorCode::version,
                  fmt::format("protocol {}.{} is not supported (this daemon speaks {}.{})", hello->major, hello->minor,
                              wire::kMajor, wire::kMinor));
  c.features = hello->features & wire::kHoverSamples;
  c.ready = true;
  wire::Writer w;
  w.welcome({wire::kMajor, wire::kMinor, c.features, 1, monotonic_us()});
  const auto devices = device_packet(devices_);
  w.bytes().insert(w.bytes().end(), devices->bytes.begin(), devices->bytes.end());
  auto p = std::make_shared<Packet>();
  p->bytes = std::move(w.bytes());
  enqueue(c, p);
  if (on_client_ready) on_client_ready();
}

void Publisher::close_client(int fd) {
  loop_.remove(fd);
  ::close(fd);
  clients_.erase(fd);
}

void Publisher::arm(Client& c, bool want) {
  if (c.want_write == want) return;
  c.want_write = want;
  loop_.modify(c.fd, EPOLLIN | EPOLLRDHUP | (want ? EPOLLOUT : 0u));
}

bool Publisher::flush(Client& c) {
  const int fd = c.fd;
  if (c.json) {
    while (c.out_pos < c.out.size()) {
      const ssize_t n = ::send(fd, c.out.data() + c.out_pos, c.out.size() - c.out_pos, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n < 0) {
        if (errno == EAGAIN || errno == EINTR) break;
        close_client(fd);
        return false;
      }
      c.out_pos += static_cast<std::size_t>(n);
    }
    if (c.out_pos == c.out.size()) c.out.clear(), c.out_pos = 0;
    else if (c.out_pos > (1u << 16)) c.out.erase(0, c.out_pos), c.out_pos = 0;
    arm(c, !c.out.empty());
    return true;
  }
  while (!c.queue.empty()) {
    // Up to 64 packets per syscall; each stays one SEQPACKET message.
    constexpr std::size_t kBatch = 64;
    mmsghdr msgs[kBatch];
    iovec iov[kBatch];
    const std::size_t n = std::min(kBatch, c.queue.size());
    for (std::size_t i = 0; i < n; ++i) {
      iov[i].iov_base = const_cast<std::uint8_t*>(c.queue[i]->bytes.data());
      iov[i].iov_len = c.queue[i]->bytes.size();
      msgs[i] = mmsghdr{};
      msgs[i].msg_hdr.msg_iov = &iov[i];
      msgs[i].msg_hdr.msg_iovlen = 1;
    }
    const int sent = ::sendmmsg(fd, msgs, static_cast<unsigned>(n), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (sent < 0) {
      if (errno == EAGAIN || errno == EINTR || errno == ENOBUFS) break;  // back-pressure, not an error
      log("client {}: send failed ({}), disconnected", fd, std::strerror(errno));
      close_client(fd);
      return false;
    }
    c.queue.erase(c.queue.begin(), c.queue.begin() + sent);
    if (static_cast<std::size_t>(sent) < n) break;
  }
  arm(c, !c.queue.empty());
  return true;
}

void Publisher::flush_all() {
  std::vector<int> dirty;
  dirty.swap(dirty_);
  for (int fd : dirty) {
    auto it = clients_.find(fd);
    if (it != clients_.end() && !it->second.want_write) flush(it->second);
  }
}

void Publisher::enqueue(Client& c, const std::shared_ptr<const Packet>& p) {
  if (!c.ready) return;
  if (p->droppable && c.queue.size() >= opt_.queue_packets) {
    c.dropped += p->samples;
    return;
  }
  if (c.queue.size() >= std::max<std::size_t>(8 * opt_.queue_packets, kMaxQueuedPackets)) {
    // Even stroke begin/end no longer fit: this client has stopped reading for good.
    wire::Writer w;
    w.error({wire::ErrorCode::too_slow, "client too slow: it stopped reading"});
    ::send(c.fd, w.bytes().data(), w.bytes().size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    close_client(c.fd);
    return;
  }
  if (c.dropped) {
    wire::Writer w;
    w.dropped(Dropped{c.dropped});
    auto d = std::make_shared<Packet>();
    d->bytes = std::move(w.bytes());
    c.queue.push_back(d);
    c.dropped = 0;
  }
  c.queue.push_back(p);
  if (!c.want_write && c.queue.size() == 1) dirty_.push_back(c.fd);  // sent by flush_all()
}

void Publisher::enqueue_json(Client& c, const std::string& lines, std::size_t samples, bool droppable) {
  const std::size_t pending = c.out.size() - c.out_pos;
  if (droppable && pending >= opt_.json_queue_bytes) {
    c.dropped += samples;
    return;
  }
  if (pending >= 8 * opt_.json_queue_bytes) {
    close_client(c.fd);
    return;
  }
  if (c.dropped) {
    c.out += record_json(Dropped{c.dropped}) + "\n";
    c.dropped = 0;
  }
  const bool was_empty = c.out_pos == c.out.size();
  c.out += lines;
  if (!c.want_write && was_empty) dirty_.push_back(c.fd);
}

std::shared_ptr<const Publisher::Packet> Publisher::device_packet(const std::map<int, DeviceInfo>& devices) {
  wire::Writer w;
  for (const auto& [id, d] : devices) w.device(d);
  auto p = std::make_shared<Packet>();
  p->bytes = std::move(w.bytes());
  return p;
}

std::string Publisher::device_lines() const {
  std::string s;
  for (const auto& [id, d] : devices_) s += record_json(d) + "\n";
  return s;
}

void Publisher::add_device(const DeviceInfo& d) {
  devices_[d.id] = d;
  const auto p = device_packet({{d.id, d}});
  const std::string line = record_json(d) + "\n";
  for (auto it = clients_.begin(); it != clients_.end();) {
    Client& c = (it++)->second;  // enqueue may close (and erase) the client
    if (!c.ready) continue;
    if (c.json) enqueue_json(c, line, 0, false);
    else enqueue(c, p);
  }
}

void Publisher::remove_device(int id) {
  if (!devices_.erase(id)) return;
  wire::Writer w;
  w.device_removed(DeviceRemoved{id});
  auto p = std::make_shared<Packet>();
  p->bytes = std::move(w.bytes());
  for (auto it = clients_.begin(); it != clients_.end();) {
    Client& c = (it++)->second;  // enqueue may close (and erase) the client
    if (c.ready && !c.json) enqueue(c, p);
  }
}

void Publisher::overrun(int device) {
  wire::Writer w;
  w.dropped(Dropped{0, device});
  auto p = std::make_shared<Packet>();
  p->bytes = std::move(w.bytes());
  const std::string line = record_json(Dropped{0, device}) + "\n";
  for (auto it = clients_.begin(); it != clients_.end();) {
    Client& c = (it++)->second;  // enqueue may close (and erase) the client
    if (!c.ready) continue;
    if (c.json) enqueue_json(c, line, 0, false);
    else enqueue(c, p);
  }
}

void Publisher::publish(const std::vector<TabletEvent>& events) {
  if (events.empty()) return;
  bool any_json = false, any_no_hover = false;
  for (const auto& [fd, c] : clients_) {
    if (!c.ready) continue;
    any_json = any_json || c.json;
    any_no_hover = any_no_hover || (!c.json && !(c.features & wire::kHoverSamples));
  }
  // Number the samples in stream order, then build each encoding someone needs, once.
  wire::Writer all, motion_only;
  auto with_hover = std::make_shared<Packet>();
  auto no_hover = any_no_hover ? std::make_shared<Packet>() : nullptr;
  std::string lines;
  bool structural = false;
  for (const TabletEvent& e : events) {
    if (const auto* sample = std::get_if<Sample>(&e)) {
      Sample s = *sample;
      s.seq = ++seq_;
      all.sample(s);
      ++with_hover->samples;
      if (any_json) lines += record_json(s) + "\n";
      if (no_hover && s.stroke) {
        motion_only.sample(s);
        ++no_hover->samples;
      }
    } else if (std::holds_alternative<StrokeBegin>(e) || std::holds_alternative<StrokeEnd>(e) ||
               std::holds_alternative<PadEvent>(e)) {
      // Never dropped: a lost key press or release would leave a client's state wrong.
      const Event event = to_event(e);
      all.event(event);
      if (no_hover) motion_only.event(event);
      if (any_json) lines += record_json(event) + "\n";
      structural = true;
    }
    // Proximity travels as sample flags.
  }
  with_hover->bytes = std::move(all.bytes());
  with_hover->droppable = !structural;
  if (no_hover) {
    no_hover->bytes = std::move(motion_only.bytes());
    no_hover->droppable = !structural;
  }
  for (auto it = clients_.begin(); it != clients_.end();) {
    Client& c = (it++)->second;  // enqueue may close (and erase) the client
    if (!c.ready) continue;
    if (c.json) {
      if (!lines.empty()) enqueue_json(c, lines, with_hover->samples, !structural);
    } else {
      const auto& p = (c.features & wire::kHoverSamples) ? with_hover : no_hover;
      if (!p->bytes.empty()) enqueue(c, p);
    }
  }
}

std::size_t Publisher::ready_clients() const {
  std::size_t n = 0;
  for (const auto& [fd, c] : clients_) n += c.ready;
  return n;
}

bool Publisher::backlogged() const {
  for (const auto& [fd, c] : clients_)
    if (c.ready && (c.queue.size() >= opt_.queue_packets / 2 || c.out.size() - c.out_pos >= opt_.json_queue_bytes / 2))
      return true;
  return false;
}

bool Publisher::flushed() const {
  for (const auto& [fd, c] : clients_)
    if (!c.queue.empty() || c.out_pos < c.out.size()) return false;
  return true;
}

void Publisher::shutdown() {
  flush_all();
  while (!clients_.empty()) close_client(clients_.begin()->first);
  for (int* fd : {&seq_fd_, &json_fd_}) {
    if (*fd < 0) continue;
    loop_.remove(*fd);
    ::close(*fd);
    *fd = -1;
  }
  if (owns_paths_) {
    ::unlink(opt_.socket_path.c_str());
    ::unlink(opt_.json_socket_path.c_str());
    owns_paths_ = false;
  }
}

}  // namespace sketch::daemon
