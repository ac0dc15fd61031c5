// sketch-osc: sketchd's events as OSC (liblo) or TUIO 2.0 over UDP, for TouchDesigner,
// Max, Pure Data, Unity and other kiosk tools. A client of sketchd's socket like any
// other: it never slows the daemon, and when it reads too slowly it is told how much it
// lost, and says so. docs/bridges.md has the address space.
#include <lo/lo.h>

#include <CLI/CLI.hpp>
#include <cstdint>
#include <fmt/format.h>
#include <map>
#include <string>

#include "sketch/client.hpp"
#include "sketch/cli/socket_option.hpp"

using namespace sketch;

namespace {

struct Options {
  std::string socket, to = "127.0.0.1:3333";
  bool tuio = false, verbose = false;
};

// Sends one message; liblo's error, if any, is told once per kind.
class Sender {
 public:
  explicit Sender(lo_address to) : to_(to) {}
  void send(const char* path, lo_message m) {
    if (lo_send_message(to_, path, m) < 0 && !warned_) {
      fmt::print(stderr, "sketch-osc: cannot send to {}:{}: {}\n", lo_address_get_hostname(to_),
                 lo_address_get_port(to_), lo_address_errstr(to_));
      warned_ = true;
    }
    lo_message_free(m);
  }
  void send(lo_bundle b) {
    if (lo_send_bundle(to_, b) < 0 && !warned_) {
      fmt::print(stderr, "sketch-osc: cannot send to {}:{}: {}\n", lo_address_get_hostname(to_),
                 lo_address_get_port(to_), lo_address_errstr(to_));
      warned_ = true;
    }
    lo_bundle_free_recursive(b);
  }

 private:
  lo_address to_;
  bool warned_ = false;
};

// The plain address space: one message per event (docs/bridges.md).
void send_osc(Sender& out, const Event& e) {
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        lo_message m = lo_message_new();
        if constexpr (std::is_same_v<T, DeviceInfo>) {
          lo_message_add_int32(m, x.id), lo_message_add_string(m, x.name.c_str());
          lo_message_add_int32(m, x.vendor_id), lo_message_add_int32(m, x.product_id);
          out.send("/sketch/device", m);
        } else if constexpr (std::is_same_v<T, DeviceRemoved>) {
          lo_message_add_int32(m, x.device);
          out.send("/sketch/device/removed", m);
        } else if constexpr (std::is_same_v<T, Sample>) {
          lo_message_add_int32(m, x.device), lo_message_add_int32(m, x.stroke.value_or(0));
          lo_message_add_int64(m, static_cast<std::int64_t>(x.seq)), lo_message_add_int64(m, x.t_us);
          lo_message_add_double(m, x.x), lo_message_add_double(m, x.y), lo_message_add_double(m, x.pressure);
          lo_message_add_float(m, static_cast<float>(x.tilt_x)), lo_message_add_float(m, static_cast<float>(x.tilt_y));
          lo_message_add_int32(m, static_cast<std::int32_t>(x.buttons));
          lo_message_add_string(m, to_string(x.tool));
          out.send("/sketch/sample", m);
        } else if constexpr (std::is_same_v<T, StrokeBegin>) {
          lo_message_add_int32(m, x.device), lo_message_add_int32(m, x.stroke);
          out.send("/sketch/stroke/begin", m);
        } else if constexpr (std::is_same_v<T, StrokeEnd>) {
          lo_message_add_int32(m, x.device), lo_message_add_int32(m, x.stroke);
          lo_message_add_string(m, to_string(x.reason));
          out.send("/sketch/stroke/end", m);
        } else if constexpr (std::is_same_v<T, PadEvent>) {
          lo_message_add_int32(m, x.device), lo_message_add_string(m, to_string(x.control));
          lo_message_add_int32(m, x.index), lo_message_add_int32(m, x.value), lo_message_add_int32(m, x.max);
          out.send("/sketch/pad", m);
        } else if constexpr (std::is_same_v<T, Dropped>) {
          lo_message_add_int64(m, static_cast<std::int64_t>(x.count));
          lo_message_add_int32(m, x.device);
          out.send("/sketch/dropped", m);
        } else {
          lo_message_free(m);
        }
      },
      e);
}

// TUIO 2.0, pointer profile: a bundle per sample — /tuio2/frm (frame id, OSC time, the
// sensor's dimension, source), /tuio2/ptr while the pen touches (session id, type/user
// id, component id, x, y, angle, shear, radius, pressure), /tuio2/alv (the session ids
// alive: one per stroke, none while the pen hovers).
class Tuio {
 public:
  void sample(Sender& out, const Sample& s) {
    // OSC's "immediately" time tag (0 s, 1 fraction), spelled out: liblo's LO_TT_IMMEDIATE is
    // a C99 compound literal, which C++ compilers reject under -Wpedantic.
    lo_timetag immediate;
    immediate.sec = 0;
    immediate.frac = 1;
    lo_bundle b = lo_bundle_new(immediate);
    lo_message frm = lo_message_new();
    lo_message_add_int32(frm, static_cast<std::int32_t>(++frame_));
    lo_timetag tt;
    lo_timetag_now(&tt);
    lo_message_add_timetag(frm, tt);
    lo_message_add_int32(frm, static_cast<std::int32_t>((4096u << 16) | 4096u));  // dimension: 4096 × 4096
    lo_message_add_string(frm, fmt::format("sketchd:{}", s.device).c_str());
    lo_bundle_add_message(b, "/tuio2/frm", frm);
    lo_message alv = lo_message_new();
    if (s.stroke) {
      const std::int32_t sid = session_id(s.device, *s.stroke);
      lo_message ptr = lo_message_new();
      lo_message_add_int32(ptr, sid);
      lo_message_add_int32(ptr, 0);  // tu_id: type 0 (the spec's default), user 0
      lo_message_add_int32(ptr, s.device);  // component id: the tablet
      lo_message_add_float(ptr, static_cast<float>(s.x)), lo_message_add_float(ptr, static_cast<float>(s.y));
      lo_message_add_float(ptr, static_cast<float>(s.tilt_x * M_PI / 180));  // angle: tilt x (rad)
      lo_message_add_float(ptr, static_cast<float>(s.tilt_y * M_PI / 180));  // shear: tilt y (rad)
      lo_message_add_float(ptr, 0.0f);                                       // radius
      lo_message_add_float(ptr, static_cast<float>(s.pressure));
      lo_bundle_add_message(b, "/tuio2/ptr", ptr);
      lo_message_add_int32(alv, sid);
    }
    lo_bundle_add_message(b, "/tuio2/alv", alv);
    out.send(b);
  }

 private:
  std::int32_t session_id(int device, int stroke) {
    auto [it, fresh] = ids_.try_emplace({device, stroke}, next_id_);
    if (fresh) ++next_id_;
    return it->second;
  }
  std::uint32_t frame_ = 0;
  std::int32_t next_id_ = 1;
  std::map<std::pair<int, int>, std::int32_t> ids_;
};

int run(const Options& o) {
  const auto colon = o.to.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == o.to.size())
    throw std::invalid_argument(fmt::format("--to \"{}\" must be HOST:PORT", o.to));
  lo_address to = lo_address_new(o.to.substr(0, colon).c_str(), o.to.substr(colon + 1).c_str());
  if (!to) throw std::invalid_argument(fmt::format("--to \"{}\": not an address liblo can send to", o.to));
  Sender out(to);
  int err = 0;
  auto client = Client::connect(o.socket, &err);
  if (!client) {
    lo_address_free(to);
    throw std::runtime_error(sketch_client_strerror(err));
  }
  if (o.verbose) fmt::print(stderr, "sketch-osc: sketchd → {} ({})\n", o.to, o.tuio ? "TUIO 2.0" : "OSC");
  Tuio tuio;
  Event e;
  int r;
  std::uint64_t lost = 0;
  while ((r = client->next(e, -1)) == 1) {
    if (const auto* d = std::get_if<Dropped>(&e); d && d->device) {
      fmt::print(stderr, "sketch-osc: device {} may have lost reports (its kernel queue overflowed)\n", d->device);
    } else if (d) {
      lost += d->count;
      fmt::print(stderr, "sketch-osc: read too slowly: sketchd dropped {} motion samples ({} in all)\n", d->count, lost);
    }
    if (!o.tuio) send_osc(out, e);
    else if (const auto* s = std::get_if<Sample>(&e)) tuio.sample(out, *s);
  }
  lo_address_free(to);
  if (r == -SKETCH_CLIENT_ECLOSED) {
    if (o.verbose) fmt::print(stderr, "sketch-osc: sketchd closed the stream\n");
    return 0;
  }
  throw std::runtime_error(fmt::format("sketchd: {}", sketch_client_strerror(-r)));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sketch-osc: sketchd's pen events as OSC or TUIO 2.0 over UDP (Sketchform)"};
  Options o;
  cli::add_socket_option(app, o.socket);
  app.add_option("--to", o.to, "Where to send: HOST:PORT")->capture_default_str();
  app.add_flag("--tuio", o.tuio, "TUIO 2.0 pointer profile instead of /sketch/... messages");
  app.add_flag("-v,--verbose", o.verbose, "Say more");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return run(o);
  } catch (const std::exception& e) {
    fmt::print(stderr, "sketch-osc: {}\n", e.what());
    return 1;
  }
}
