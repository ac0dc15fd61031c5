// `sketch decode TRACE`: a hid-recorder trace → a session file, and what could not be
// parsed.
#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "hid/decode.hpp"
#include "hid/usb_id.hpp"
#include "sketch/errors.hpp"

namespace sketch::tools {

namespace {

struct DecodeOptions {
  std::string trace, output, protocol, device, settings;  // device: VID:PID
  bool quiet = false;
};

int run_decode(const DecodeOptions& o) {
  hid::TraceReadOptions ropts;
  hid::DecodeOptions dopts;
  dopts.protocol = o.protocol;
  ropts.allow_missing_descriptor = true;  // decoded from its ids and the table, or refused by the decoder
  if (!o.device.empty()) {
    const auto id = hid::parse_usb_id(o.device);
    if (!id) throw std::invalid_argument(fmt::format("--device \"{}\" must be VID:PID in hex", o.device));
    dopts.vendor_id = id->vendor_id;
    dopts.product_id = id->product_id;
  }
  if (!o.settings.empty()) {
    std::ifstream in(o.settings);
    if (!in) throw std::runtime_error(fmt::format("{}: cannot read it", o.settings));
    std::ostringstream text;
    text << in.rdbuf();
    try {
      dopts.settings = hid::parse_settings(text.str());
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("{}: {}", o.settings, e.what()));
    }
  }
  auto trace = hid::read_trace_file(o.trace, ropts);
  if (!trace) throw InputError(o.trace, trace.error().position, trace.error().reason);
  const hid::Decoded decoded = hid::decode_trace(*trace, dopts);
  bool any = false;
  for (const auto& d : decoded.devices) any = any || d.error.empty();
  if (!any) {  // one line, and no half a session
    std::string why = decoded.devices.empty() ? "no device" : decoded.devices.front().error;
    throw std::runtime_error(fmt::format("{}: nothing decoded: {}", o.trace, why));
  }
  if (o.output.empty() || o.output == "-") {
    hid::write_session_jsonl(std::cout, decoded);
    fmt::print(stderr, "{}", hid::summary_text(decoded));
  } else {
    std::ofstream out(o.output, std::ios::binary);
    if (!out) throw std::runtime_error(fmt::format("{}: cannot open for writing", o.output));
    hid::write_session_jsonl(out, decoded);
    out.close();
    if (!out) throw std::runtime_error(fmt::format("{}: write failed", o.output));
    if (!o.quiet) fmt::print("{}", hid::summary_text(decoded));
  }
  return 0;
}

}  // namespace

Command add_decode(CLI::App& app) {
  auto o = std::make_shared<DecodeOptions>();
  auto* cmd = app.add_subcommand("decode", "Turn a hid-recorder trace into a session file");
  cmd->add_option("trace", o->trace, "hid-recorder trace")->required();
  cmd->add_option("-o,--output", o->output, "Session file to write (default: stdout)");
  cmd->add_option("--protocol", o->protocol,
                  "Force a protocol (for captures without a descriptor): " + hid::protocol_list());
  cmd->add_option("--device", o->device, "USB id VID:PID (hex) when the trace has no I: line");
  cmd->add_option("--settings", o->settings, "Tablet settings file (docs/settings.md) for every device");
  cmd->add_flag("-q,--quiet", o->quiet, "Do not print the summary");
  return {cmd, [o] { return run_decode(*o); }};
}

}  // namespace sketch::tools
