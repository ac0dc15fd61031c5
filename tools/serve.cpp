// `sketch serve DIR`: a folder of models over HTTP (libwebsockets' server; no parser of
// ours): the gallery at /, a page per model at /m/NAME with <model-viewer> (AR on phones),
// each model's files at stable URLs (/NAME.glb, /NAME.png, /NAME.session.jsonl, ...), the
// live page at /live (the newest model, swapped in as the kiosk saves more) and
// /latest.json. The pages are made on request from what the folder holds then.
//
// Read-only and confined: GET only; the URL space is flat — one name, no folders — so
// nothing outside DIR has a URL (libwebsockets has already decoded %XX and folded "..",
// so "/..%2f..%2fetc/passwd" arrives as "/etc/passwd" and is refused for its slash);
// symbolic links, hidden and temporary files are refused too. Requests are bounded
// (headers, connections, idle time), and every refusal is one line on stderr.
#include <libwebsockets.h>
#include <arpa/inet.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <map>
#include <memory>
#include <set>

#include "commands.hpp"
#include "pages.hpp"
#include "sketch/cli/parse.hpp"

namespace fs = std::filesystem;

namespace sketch::tools {

namespace {

struct ServeOptions {
  std::string dir, listen = "127.0.0.1:8080", model_viewer, title = "Sketchform models";
  unsigned max_connections = 64;
  bool verbose = false;
};

struct Server {
  ServeOptions o;
  fs::path root;
  std::string viewer_js;
  lws_context* ctx = nullptr;
  std::set<lws*> open;             // connections accepted and not yet closed
  std::map<lws*, std::string> pending;  // a page's body, written when the socket takes it
  std::uint64_t served = 0, refused = 0;
};

Server* g = nullptr;
std::atomic<bool> g_stop{false};

std::string peer(lws* wsi) {
  char ip[64] = "?";
  lws_get_peer_simple(wsi, ip, sizeof ip);
  return ip;
}

std::string peer_of_socket(int fd) {
  sockaddr_storage a{};
  socklen_t n = sizeof a;
  char ip[INET6_ADDRSTRLEN] = "?";
  if (::getpeername(fd, reinterpret_cast<sockaddr*>(&a), &n) == 0) {
    if (a.ss_family == AF_INET) inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(&a)->sin_addr, ip, sizeof ip);
    if (a.ss_family == AF_INET6) inet_ntop(AF_INET6, &reinterpret_cast<sockaddr_in6*>(&a)->sin6_addr, ip, sizeof ip);
  }
  return ip;
}

const char* mime_of(const std::string& name) {
  static const std::pair<const char*, const char*> kTypes[] = {
      {".glb", "model/gltf-binary"}, {".gltf", "model/gltf+json"}, {".png", "image/png"},
      {".session.jsonl", "application/x-ndjson"}, {".json", "application/json"}, {".stl", "model/stl"},
      {".3mf", "model/3mf"}, {".obj", "model/obj"}, {".ply", "application/octet-stream"},
      {".js", "text/javascript"}, {".html", "text/html; charset=utf-8"}};
  for (const auto& [ext, type] : kTypes)
    if (name.ends_with(ext)) return type;
  return nullptr;
}

// Ends the request (keeping the connection for the next one when it may).
int done(lws* wsi) { return lws_http_transaction_completed(wsi) ? -1 : 0; }

int refuse(lws* wsi, unsigned status, const std::string& what, const std::string& why) {
  ++g->refused;
  fmt::print(stderr, "sketch serve: refused {} from {}: {} ({})\n", what, peer(wsi), why, status);
  lws_return_http_status(wsi, status, nullptr);
  return done(wsi);
}

// A page made here: the headers now, the body when the socket can take it.
int send_page(lws* wsi, std::string body, const char* type) {
  unsigned char buf[LWS_PRE + 512];
  unsigned char *start = buf + LWS_PRE, *p = start, *end = buf + sizeof buf - 1;
  if (lws_add_http_common_headers(wsi, HTTP_STATUS_OK, type, body.size(), &p, end) ||
      lws_add_http_header_by_token(wsi, WSI_TOKEN_HTTP_CACHE_CONTROL, reinterpret_cast<const unsigned char*>("no-cache"), 8,
                                   &p, end) ||
      lws_finalize_write_http_header(wsi, start, &p, end))
    return -1;
  g->pending[wsi] = std::move(body);
  lws_callback_on_writable(wsi);
  return 0;
}

int send_file(lws* wsi, const fs::path& path, const char* type) {
  unsigned char headers[256], *p = headers, *end = headers + sizeof headers;
  // Models keep their URL when the kiosk saves a newer version of one.
  if (lws_add_http_header_by_token(wsi, WSI_TOKEN_HTTP_CACHE_CONTROL, reinterpret_cast<const unsigned char*>("no-cache"), 8,
                                   &p, end))
    return -1;
  const int r = lws_serve_http_file(wsi, path.c_str(), type, reinterpret_cast<char*>(headers), int(p - headers));
  if (r < 0) return -1;
  ++g->served;
  return r > 0 ? done(wsi) : 0;
}

const char* method_of(lws* wsi) {
  static const std::pair<lws_token_indexes, const char*> kMethods[] = {
      {WSI_TOKEN_GET_URI, "GET"}, {WSI_TOKEN_POST_URI, "POST"}, {WSI_TOKEN_OPTIONS_URI, "OPTIONS"},
      {WSI_TOKEN_PUT_URI, "PUT"}, {WSI_TOKEN_PATCH_URI, "PATCH"}, {WSI_TOKEN_DELETE_URI, "DELETE"},
      {WSI_TOKEN_HEAD_URI, "HEAD"}};
  for (const auto& [token, name] : kMethods)
    if (lws_hdr_total_length(wsi, token) > 0) return name;
  return "a request";
}

int on_request(lws* wsi, const std::string& uri) {
  if (lws_hdr_total_length(wsi, WSI_TOKEN_GET_URI) <= 0)
    return refuse(wsi, 405, fmt::format("{} {}", method_of(wsi), uri), "only GET is served (read-only)");
  const std::string what = "GET " + uri;
  if (g->o.verbose) fmt::print(stderr, "sketch serve: {} from {}\n", what, peer(wsi));
  if (uri == "/" || uri == "/index.html") return send_page(wsi, gallery_page(list_models(g->root), g->o.title, "/model-viewer.min.js"), "text/html; charset=utf-8");
  if (uri == "/live") return send_page(wsi, live_page("/model-viewer.min.js"), "text/html; charset=utf-8");
  if (uri == "/latest.json") return send_page(wsi, latest_json(list_models(g->root)), "application/json");
  if (uri == "/model-viewer.min.js") return send_file(wsi, g->viewer_js, "text/javascript");
  if (uri.starts_with("/m/")) {
    const std::string name = uri.substr(3);
    if (!url_safe_name(name)) return refuse(wsi, 404, what, "not a model's name");
    for (const ModelEntry& m : list_models(g->root))
      if (m.name == name) return send_page(wsi, model_page(m, "/model-viewer.min.js"), "text/html; charset=utf-8");
    return refuse(wsi, 404, what, "no such model");
  }
  const std::string name = uri.substr(1);
  if (name.find('/') != std::string::npos) return refuse(wsi, 404, what, "outside the folder (the URLs name files of the folder itself)");
  if (!url_safe_name(name) || name.ends_with(".tmp")) return refuse(wsi, 404, what, "not a file this server shows");
  const char* type = mime_of(name);
  if (!type) return refuse(wsi, 404, what, "not a kind of file this server shows");
  const fs::path path = g->root / name;
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return refuse(wsi, 404, what, "no such file");
  if (S_ISLNK(st.st_mode)) return refuse(wsi, 403, what, "a symbolic link (only the folder's own files are served)");
  if (!S_ISREG(st.st_mode)) return refuse(wsi, 404, what, "not a file");
  return send_file(wsi, path, type);
}

int callback(lws* wsi, lws_callback_reasons reason, void*, void* in, std::size_t len) {
  switch (reason) {
    case LWS_CALLBACK_FILTER_NETWORK_CONNECTION:
      // Before anything is read: idle connections count as much as busy ones.
      if (g->open.size() >= g->o.max_connections) {
        ++g->refused;
        fmt::print(stderr, "sketch serve: refused a connection from {}: {} open already (--max-connections)\n",
                   peer_of_socket(static_cast<int>(reinterpret_cast<std::intptr_t>(in))), g->open.size());
        return 1;
      }
      break;
    case LWS_CALLBACK_SERVER_NEW_CLIENT_INSTANTIATED:
      g->open.insert(wsi);
      break;
    case LWS_CALLBACK_WSI_DESTROY:
      g->open.erase(wsi);
      g->pending.erase(wsi);
      break;
    case LWS_CALLBACK_CLOSED_HTTP:
      g->pending.erase(wsi);
      break;
    case LWS_CALLBACK_HTTP:
      return on_request(wsi, std::string(static_cast<const char*>(in), in ? std::strlen(static_cast<const char*>(in)) : 0));
    case LWS_CALLBACK_HTTP_BODY:
      return -1;  // nothing takes a body (a non-GET was refused already)
    case LWS_CALLBACK_HTTP_WRITEABLE: {
      auto it = g->pending.find(wsi);
      if (it == g->pending.end()) break;
      std::vector<unsigned char> buf(LWS_PRE + it->second.size());
      std::memcpy(buf.data() + LWS_PRE, it->second.data(), it->second.size());
      g->pending.erase(it);
      if (lws_write(wsi, buf.data() + LWS_PRE, buf.size() - LWS_PRE, LWS_WRITE_HTTP_FINAL) < 0) return -1;
      ++g->served;
      return done(wsi);
    }
    case LWS_CALLBACK_HTTP_FILE_COMPLETION:
      return done(wsi);
    default:
      break;
  }
  (void)len;
  return lws_callback_http_dummy(wsi, reason, nullptr, in, len);
}

const lws_protocols kProtocols[] = {
    {"http", callback, 0, 0, 0, nullptr, 0},
    {nullptr, nullptr, 0, 0, 0, nullptr, 0},
};

void on_signal(int) {
  g_stop = true;
  if (g && g->ctx) lws_cancel_service(g->ctx);
}

int run_serve(const ServeOptions& o) {
  std::error_code ec;
  if (!fs::is_directory(o.dir, ec)) throw std::runtime_error(fmt::format("{}: not a folder", o.dir));
  const auto [host, port] = cli::parse_listen(o.listen);
  if (o.max_connections == 0) throw std::invalid_argument("--max-connections must be at least 1");
  Server s;
  s.o = o;
  s.root = fs::canonical(o.dir);
  s.viewer_js = find_model_viewer(o.model_viewer);
  g = &s;
  // libwebsockets' own refusals (a NUL in a URL, headers over the limit) as our lines.
  lws_set_log_level(LLL_ERR | LLL_WARN, [](int, const char* line) {
    std::string l = line;
    while (!l.empty() && (l.back() == '\n' || l.back() == '\r')) l.pop_back();
    const auto colon = l.find(": ");  // after libwebsockets' time stamp and level
    fmt::print(stderr, "sketch serve: libwebsockets: {}\n", colon != std::string::npos && l.front() == '[' ? l.substr(colon + 2) : l);
  });
  lws_context_creation_info info{};
  info.port = port;
  info.iface = host.empty() ? nullptr : host.c_str();
  info.protocols = kProtocols;
  info.gid = -1, info.uid = -1;
  info.options = LWS_SERVER_OPTION_DISABLE_IPV6 * (host.find(':') == std::string::npos);
  // Bounds: 4 kB of request headers, 16 requests being read at once, 10 s to send one
  // and 5 s idle between requests on a kept-alive connection.
  info.max_http_header_data = 4096;
  info.max_http_header_pool = 16;
  info.timeout_secs = 10;
  info.keepalive_timeout = 5;
  s.ctx = lws_create_context(&info);
  if (!s.ctx) throw std::runtime_error(fmt::format("cannot listen on {} (in use? a bad address?)", o.listen));
  int actual = port;
  if (lws_vhost* vh = lws_get_vhost_by_name(s.ctx, "default")) actual = lws_get_vhost_listen_port(vh);
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  const std::string shown = host.empty() || host == "0.0.0.0" ? "every address" : host;
  fmt::print("sketch serve: {} models of {} at http://{}:{}/ ({}); Ctrl+C stops\n", list_models(s.root).size(),
             s.root.string(), host.find(':') != std::string::npos ? "[" + host + "]" : (host.empty() ? "0.0.0.0" : host), actual,
             shown);
  std::fflush(stdout);
  while (!g_stop && lws_service(s.ctx, 0) >= 0) {
  }
  lws_context_destroy(s.ctx);
  g = nullptr;
  fmt::print("sketch serve: stopped; {} served, {} refused\n", s.served, s.refused);
  return 0;
}

}  // namespace

Command add_serve(CLI::App& app) {
  auto o = std::make_shared<ServeOptions>();
  auto* cmd = app.add_subcommand("serve", "Serve a folder of models over HTTP: the gallery, a page per model (AR on phones), the live page");
  cmd->add_option("dir", o->dir, "The folder of models (what `sketch batch -o` or the kiosk's --take-home wrote)")->required();
  cmd->add_option("--listen", o->listen, "ADDRESS:PORT (localhost unless told; 0.0.0.0:8080 for the kiosk's network)")
      ->capture_default_str();
  cmd->add_option("--max-connections", o->max_connections, "Connections open at once; more are refused")->capture_default_str();
  cmd->add_option("--model-viewer", o->model_viewer, "model-viewer-umd.min.js (npm @google/model-viewer)");
  cmd->add_option("--title", o->title, "The gallery's title")->capture_default_str();
  cmd->add_flag("-v,--verbose", o->verbose, "A line per request, not only per refusal");
  return {cmd, [o] { return run_serve(*o); }};
}

}  // namespace sketch::tools
