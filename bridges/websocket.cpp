// sketch-ws: sketchd's JSON event stream (the session format, docs/protocol.md) over
// WebSocket (libwebsockets), for browser front-ends. One text message per record. It
// listens on localhost by default and takes browsers only from the origins it is told
// (native clients, which send no Origin, always). A client of sketchd's JSON socket like
// any other; a WebSocket client that reads too slowly loses motion samples, and is told
// how many with a {"type":"dropped"} record before the next one it gets.
#include <libwebsockets.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstring>
#include <deque>
#include <fmt/format.h>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "proto/socket_path.hpp"
#include "sketch/cli/parse.hpp"
#include "sketch/cli/socket_option.hpp"

namespace {

struct Options {
  std::string socket, listen = "127.0.0.1:8765";
  std::vector<std::string> origins;
  std::size_t queue = 4096;  // records queued per WebSocket client before motion samples go
  std::size_t wait_clients = 1;
  bool verbose = false;
};

// What one WebSocket client has yet to get.
struct Peer {
  std::deque<std::string> queue;
  std::uint64_t dropped = 0;  // motion samples lost since the last message it got
};

struct Bridge {
  Options opt;
  lws_context* ctx = nullptr;
  std::map<lws*, Peer> peers;
  // From the reader thread: lines read from sketchd, and whether its stream ended.
  std::mutex mu;
  std::vector<std::string> incoming;
  bool sketchd_gone = false;
  std::string sketchd_error;
  // Known now, for a client that connects later: the header and the devices present.
  std::string header;
  std::map<long, std::string> devices;
  bool started = false, closing = false;
  std::thread reader;
  std::atomic<bool> stop{false};
  int fd = -1;
};

Bridge* g = nullptr;
extern const lws_protocols kProtocols[];

bool origin_allowed(const Options& o, const std::string& origin) {
  if (origin.empty()) return true;  // not a browser
  for (const auto& a : o.origins)
    if (a == "*" || a == origin) return true;
  // Pages served from this machine.
  for (const char* local : {"http://localhost", "http://127.0.0.1", "http://[::1]"}) {
    const std::size_t n = std::strlen(local);
    if (origin.compare(0, n, local) == 0 && (origin.size() == n || origin[n] == ':')) return true;
  }
  return false;
}

bool is_motion(const std::string& line) { return line.rfind("{\"type\":\"sample\"", 0) == 0; }

void enqueue(Peer& p, const std::string& line, std::size_t cap) {
  if (p.queue.size() >= cap) {
    // Full: motion samples go (the oldest first); structure (strokes, devices, pad) stays.
    for (auto it = p.queue.begin(); it != p.queue.end(); ++it)
      if (is_motion(*it)) {
        p.queue.erase(it);
        ++p.dropped;
        break;
      }
    if (p.queue.size() >= cap && is_motion(line)) return void(++p.dropped);
  }
  p.queue.push_back(line);
}

// sketchd's JSON socket, read on a thread of its own: lines to the service thread.
void read_sketchd(Bridge& b) {
  std::string buf;
  char chunk[65536];
  while (!b.stop) {
    const ssize_t n = ::recv(b.fd, chunk, sizeof chunk, 0);
    if (n <= 0) {
      std::lock_guard lock(b.mu);
      b.sketchd_gone = true;
      if (n < 0) b.sketchd_error = std::strerror(errno);
      break;
    }
    buf.append(chunk, static_cast<std::size_t>(n));
    std::vector<std::string> lines;
    std::size_t start = 0, nl;
    while ((nl = buf.find('\n', start)) != std::string::npos) lines.push_back(buf.substr(start, nl - start)), start = nl + 1;
    buf.erase(0, start);
    if (lines.empty()) continue;
    {
      std::lock_guard lock(b.mu);
      for (auto& l : lines) b.incoming.push_back(std::move(l));
    }
    lws_cancel_service(b.ctx);
  }
  lws_cancel_service(b.ctx);
}

void connect_sketchd(Bridge& b) {
  const std::string path =
      sketch::proto::json_socket_path_for(b.opt.socket.empty() ? sketch::proto::default_socket_path() : b.opt.socket);
  b.fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (path.size() >= sizeof a.sun_path) throw std::runtime_error(path + ": socket path too long");
  std::strcpy(a.sun_path, path.c_str());
  if (::connect(b.fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
    throw std::runtime_error(fmt::format("cannot connect to sketchd at {}: {} (is it running? see sketchd --list)", path,
                                         std::strerror(errno)));
  b.started = true;
  if (b.opt.verbose) fmt::print(stderr, "sketch-ws: reading {}\n", path);
  b.reader = std::thread(read_sketchd, std::ref(b));
}

// The lines read so far: remembered (header, devices) and queued to every client.
void distribute(Bridge& b) {
  std::vector<std::string> lines;
  bool gone;
  {
    std::lock_guard lock(b.mu);
    lines.swap(b.incoming);
    gone = b.sketchd_gone;
  }
  for (const std::string& l : lines) {
    if (l.rfind("{\"type\":\"session\"", 0) == 0) b.header = l;
    else if (l.rfind("{\"type\":\"device", 0) == 0) {
      const auto j = nlohmann::json::parse(l, nullptr, false);
      if (!j.is_discarded() && j.contains("device") && j["device"].is_number_integer()) {
        if (j["type"] == "device") b.devices[j["device"].get<long>()] = l;
        else if (j["type"] == "device_removed") b.devices.erase(j["device"].get<long>());
      }
    }
    for (auto& [wsi, p] : b.peers) enqueue(p, l, b.opt.queue);
  }
  if (gone && !b.closing) {
    b.closing = true;
    if (b.opt.verbose) fmt::print(stderr, "sketch-ws: sketchd closed the stream{}\n",
                                  b.sketchd_error.empty() ? "" : ": " + b.sketchd_error);
  }
  if (!lines.empty() || b.closing) lws_callback_on_writable_all_protocol(b.ctx, &kProtocols[0]);
}

int callback(lws* wsi, lws_callback_reasons reason, void*, void* in, std::size_t len) {
  Bridge& b = *g;
  switch (reason) {
    case LWS_CALLBACK_FILTER_PROTOCOL_CONNECTION: {
      char origin[512] = "";
      if (lws_hdr_total_length(wsi, WSI_TOKEN_ORIGIN) > 0) lws_hdr_copy(wsi, origin, sizeof origin, WSI_TOKEN_ORIGIN);
      if (!origin_allowed(b.opt, origin)) {
        fmt::print(stderr, "sketch-ws: refused a page from {} (not in --allow-origin)\n", origin);
        lws_return_http_status(wsi, HTTP_STATUS_FORBIDDEN, "origin not allowed (sketch-ws --allow-origin)");
        return 1;
      }
      if (b.closing) return 1;
      return 0;
    }
    case LWS_CALLBACK_ESTABLISHED: {
      Peer& p = b.peers[wsi];
      // What it missed: the header and the devices present.
      if (!b.header.empty()) p.queue.push_back(b.header);
      for (const auto& [id, d] : b.devices) p.queue.push_back(d);
      if (b.opt.verbose) fmt::print(stderr, "sketch-ws: a client ({} now)\n", b.peers.size());
      if (!b.started && b.peers.size() >= b.opt.wait_clients) {
        try {
          connect_sketchd(b);
        } catch (const std::exception& e) {
          fmt::print(stderr, "sketch-ws: {}\n", e.what());
          b.closing = true;
          b.sketchd_gone = true;
        }
      }
      lws_callback_on_writable(wsi);
      return 0;
    }
    case LWS_CALLBACK_SERVER_WRITEABLE: {
      auto it = b.peers.find(wsi);
      if (it == b.peers.end()) return 0;
      Peer& p = it->second;
      if (p.dropped) {
        p.queue.push_front(fmt::format("{{\"type\":\"dropped\",\"count\":{}}}", p.dropped));
        p.dropped = 0;
      }
      // A few messages per writable callback, then yield to the others.
      for (int k = 0; k < 64 && !p.queue.empty() && !lws_send_pipe_choked(wsi); ++k) {
        std::string& m = p.queue.front();
        std::vector<unsigned char> buf(LWS_PRE + m.size());
        std::memcpy(buf.data() + LWS_PRE, m.data(), m.size());
        if (lws_write(wsi, buf.data() + LWS_PRE, m.size(), LWS_WRITE_TEXT) < static_cast<int>(m.size())) return -1;
        p.queue.pop_front();
      }
      if (!p.queue.empty()) {
        lws_callback_on_writable(wsi);
      } else if (b.closing) {
        lws_close_reason(wsi, LWS_CLOSE_STATUS_NORMAL, nullptr, 0);
        return -1;
      }
      return 0;
    }
    case LWS_CALLBACK_RECEIVE:
      (void)in, (void)len;  // the stream is one way; what a client sends is ignored
      return 0;
    case LWS_CALLBACK_CLOSED:
      b.peers.erase(wsi);
      return 0;
    case LWS_CALLBACK_EVENT_WAIT_CANCELLED:
      distribute(b);
      return 0;
    default: return 0;
  }
}

const lws_protocols kProtocols[] = {
    {"sketch-events", callback, 0, 0, 0, nullptr, 0},
    {nullptr, nullptr, 0, 0, 0, nullptr, 0},
};

int run(Options o) {
  const auto [host, port] = sketch::cli::parse_listen(o.listen);
  lws_set_log_level(o.verbose ? LLL_ERR | LLL_WARN : LLL_ERR, nullptr);
  Bridge b;
  b.opt = std::move(o);
  g = &b;
  lws_context_creation_info info{};
  info.port = port;
  info.iface = host.empty() ? nullptr : host.c_str();
  info.protocols = kProtocols;
  info.gid = -1, info.uid = -1;
  info.options = LWS_SERVER_OPTION_DISABLE_IPV6 * (host.find(':') == std::string::npos);
  b.ctx = lws_create_context(&info);
  if (!b.ctx) throw std::runtime_error(fmt::format("cannot listen on {} (in use? a bad address?)", b.opt.listen));
  if (b.opt.verbose) fmt::print(stderr, "sketch-ws: listening on ws://{}\n", b.opt.listen);
  while (lws_service(b.ctx, 0) >= 0) {
    if (b.closing && b.peers.empty()) break;
  }
  b.stop = true;
  if (b.fd >= 0) ::shutdown(b.fd, SHUT_RDWR);
  if (b.reader.joinable()) b.reader.join();
  if (b.fd >= 0) ::close(b.fd);
  lws_context_destroy(b.ctx);
  g = nullptr;
  if (!b.sketchd_error.empty()) throw std::runtime_error("sketchd: " + b.sketchd_error);
  return b.started ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sketch-ws: sketchd's JSON event stream over WebSocket, for browser front-ends (Sketchform)"};
  Options o;
  sketch::cli::add_socket_option(app, o.socket);
  app.add_option("--listen", o.listen, "ADDRESS:PORT to listen on (localhost unless told)")->capture_default_str();
  app.add_option("--allow-origin", o.origins, "Also take pages from this origin (repeat; * for any)");
  app.add_option("--queue", o.queue, "Records queued per client before its motion samples are dropped")
      ->capture_default_str();
  app.add_option("--wait-clients", o.wait_clients, "Read sketchd once this many clients are connected")
      ->capture_default_str();
  app.add_flag("-v,--verbose", o.verbose, "Say more");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return run(std::move(o));
  } catch (const std::exception& e) {
    fmt::print(stderr, "sketch-ws: {}\n", e.what());
    return 1;
  }
}
