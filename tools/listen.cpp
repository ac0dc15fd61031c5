// `sketch listen`: print a running sketchd's stream, as text or as a session file.
#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "sketch/client.hpp"
#include "sketch/cli/socket_option.hpp"
#include "sketch/session.hpp"

namespace sketch::tools {

namespace {

struct ListenOptions {
  std::string socket;
  bool json = false;
  long count = -1;  // stop after this many samples (-1: until the daemon closes)
};

// One event as a line of text (nothing for events that need no line).
std::string text_line(const Event& event) {
  struct Visitor {
    std::string operator()(const DeviceInfo& d) const {
      return fmt::format("device {} added: {} ({:04x}:{:04x})", d.id, d.name, d.vendor_id, d.product_id);
    }
    std::string operator()(const DeviceRemoved& d) const { return fmt::format("device {} removed", d.device); }
    std::string operator()(const StrokeBegin& b) const {
      return fmt::format("stroke {} begins on device {} at {} us", b.stroke, b.device, b.t_us);
    }
    std::string operator()(const StrokeEnd& e) const {
      return fmt::format("stroke {} ends on device {} at {} us ({})", e.stroke, e.device, e.t_us, to_string(e.reason));
    }
    std::string operator()(const Sample& s) const {
      return fmt::format("sample {} dev {} stroke {} t {} x {:.5f} y {:.5f} p {:.4f} tilt {:.0f},{:.0f} buttons {} {}",
                         s.seq, s.device, s.stroke.value_or(0), s.t_us, s.x, s.y, s.pressure, s.tilt_x, s.tilt_y,
                         s.buttons, to_string(s.tool));
    }
    std::string operator()(const Proximity& p) const {
      return fmt::format("device {} proximity {} at {} us", p.device, p.in ? "in" : "out", p.t_us);
    }
    std::string operator()(const PadEvent& p) const {
      return fmt::format("pad {} {} = {} (max {}) on device {} at {} us", to_string(p.control), p.index, p.value,
                         p.max, p.device, p.t_us);
    }
    std::string operator()(const PhaseChange&) const { return {}; }
    std::string operator()(const Dropped&) const { return {}; }
  };
  return std::visit(Visitor{}, event);
}

int run_listen(const ListenOptions& o) {
  int err = 0;
  auto client = Client::connect(o.socket, &err);
  if (!client) throw std::runtime_error(sketch_client_strerror(err));
  if (o.json) fmt::print("{}\n", session_header_json());
  Event ev;
  long samples = 0;
  // Output goes out whenever the stream pauses (a pipe or file is block-buffered): a reader
  // at the other end sees each event as it happens, and a fast replay still costs one
  // write per batch, not per sample.
  auto next = [&] {
    int n = client->next(ev, 0);
    if (n == 0) {
      std::fflush(stdout);
      n = client->next(ev, -1);
    }
    return n;
  };
  int r;
  while ((r = next()) == 1) {
    if (const auto* d = std::get_if<Dropped>(&ev)) {
      if (d->device)
        fmt::print(stderr, "sketch listen: device {} may have lost reports (its kernel queue overflowed)\n", d->device);
      else
        fmt::print(stderr, "sketch listen: {} samples dropped (reading too slowly)\n", d->count);
    } else if (o.json) {
      // A session file has no record for a device going away.
      if (!std::holds_alternative<DeviceRemoved>(ev)) fmt::print("{}\n", record_json(ev));
    } else if (const std::string line = text_line(ev); !line.empty()) {
      fmt::print("{}\n", line);
    }
    samples += std::holds_alternative<Sample>(ev);
    if (o.count >= 0 && samples >= o.count) break;
  }
  std::fflush(stdout);
  if (r < 0 && r != -SKETCH_CLIENT_ECLOSED) throw std::runtime_error(sketch_client_strerror(r));
  return 0;
}

}  // namespace

Command add_listen(CLI::App& app) {
  auto o = std::make_shared<ListenOptions>();
  auto* cmd = app.add_subcommand("listen", "Print the stream of a running sketchd");
  cli::add_socket_option(*cmd, o->socket);
  cmd->add_flag("--json", o->json, "Print session-format JSON Lines (a capture is a session file)");
  cmd->add_option("--count", o->count, "Stop after this many samples");
  return {cmd, [o] { return run_listen(*o); }};
}

}  // namespace sketch::tools
