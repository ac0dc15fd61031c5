// The socket side of sketchd: the binary SEQPACKET socket and the JSON Lines stream socket
// beside it, any number of clients, one bounded queue each. A slow client loses motion
// samples (never stroke begin/end) and is told how many; it never delays the others.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "log.hpp"
#include "loop.hpp"
#include "sketch/events.hpp"

namespace sketch::daemon {

struct PublisherOptions {
  std::string socket_path;       // the binary socket
  std::string json_socket_path;  // the JSON Lines socket
  std::optional<std::string> group;  // kiosk: group-accessible sockets (0660)
  std::size_t queue_packets = 1024;  // per binary client, before motion samples are dropped
  std::size_t json_queue_bytes = 1 << 20;
  bool socket_activation = true;     // honour LISTEN_FDS
  // Connections at once (binary and JSON); beyond, a new one is refused with a reason.
  std::size_t max_clients = 256;
};

class Publisher {
 public:
  // Binds (or adopts from systemd) both sockets; throws std::runtime_error with a
  // one-line reason (a live daemon on the socket, permissions, ...).
  Publisher(Loop& loop, PublisherOptions options);
  ~Publisher();

  void add_device(const DeviceInfo& device);
  void remove_device(int id);
  // A device's reports may have been lost before sketchd read them (its kernel queue
  // overflowed): a DROPPED record naming it goes to every client, never itself dropped.
  void overrun(int device);
  // One hardware frame's events → one packet per binary client and JSON lines.
  void publish(const std::vector<TabletEvent>& events);

  std::size_t ready_clients() const;
  std::size_t clients() const { return clients_.size(); }
  bool flushed() const;
  // Some ready client has half its queue or more waiting: a replay running as fast as
  // possible waits for it (so nothing is dropped) instead of outrunning it.
  bool backlogged() const;
  std::uint64_t samples_published() const { return seq_; }
  // Sends what publish() queued, to every client, a batch per syscall (sendmmsg). The
  // loop calls it after each iteration, so a live report is still sent right after it
  // was read, while a replay burst goes out in batches.
  void flush_all();
  // Closes every client and removes the sockets this daemon created.
  void shutdown();

  std::function<void()> on_client_ready;  // called when a client finished its handshake

 private:
  struct Packet {
    std::vector<std::uint8_t> bytes;
    std::size_t samples = 0;  // motion samples in it
    bool droppable = false;   // only samples: may be dropped for a slow client
  };
  struct Client {
    int fd = -1;
    bool json = false, ready = false;
    std::uint32_t features = 0;
    std::deque<std::shared_ptr<const Packet>> queue;  // binary
    std::string out;                                  // JSON
    std::size_t out_pos = 0;
    std::uint64_t dropped = 0;  // not yet reported
    bool want_write = false;
    std::string refused;  // why this connection is refused (told at the handshake, then closed)
  };

  int listen_on(const std::string& path, int type);
  // Why a peer may not connect ("" when it may): another user (SO_PEERCRED), unless the
  // kiosk group mode is on, or too many connections.
  std::string refusal(int fd);
  void accept_clients(int listen_fd, bool json);
  void on_client(int fd, std::uint32_t events);
  void handshake(Client& c);
  void close_client(int fd);
  void enqueue(Client& c, const std::shared_ptr<const Packet>& p);
  void enqueue_json(Client& c, const std::string& lines, std::size_t samples, bool droppable);
  bool flush(Client& c);  // false: the client was closed
  void arm(Client& c, bool want);
  static std::shared_ptr<const Packet> device_packet(const std::map<int, DeviceInfo>& devices);
  std::string device_lines() const;

  Loop& loop_;
  PublisherOptions opt_;
  int seq_fd_ = -1, json_fd_ = -1;
  bool owns_paths_ = false;
  std::map<int, Client> clients_;
  RateLimitedLog refusals_log_;  // refused connections, one line a minute per socket
  std::vector<int> dirty_;  // clients with packets queued since the last flush_all
  std::map<int, DeviceInfo> devices_;
  std::uint64_t seq_ = 0;
};

}  // namespace sketch::daemon
