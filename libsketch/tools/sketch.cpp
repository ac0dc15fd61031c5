// `sketch`: the command-line front of libsketch.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "hid/decode.hpp"
#include "sketch/client.h"
#include "sketch/image.hpp"
#include "sketch/model.hpp"
#include "sketch/trimesh.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct MeshOptions {
  std::string session;
  std::string output;
  std::string canvas = "1024x768";
  double irc = 10, sls = 1, tec = 1, ic = 0.2, thickness = 2;
  // Shading (issue 3)
  double depth = 6;
  std::string light = "0,0,1";
  int iterations = 2;
  std::string precision = "f64";
  std::string brush = "medium";
  bool no_shading = false, emboss = false, both_sides = false;
  std::string displace = "z";
  std::string heightfield;
  std::string inflate = "auto";
};

sketch::Precision parse_precision(const std::string& p) {
  if (p == "f64") return sketch::Precision::f64;
  if (p == "f32") return sketch::Precision::f32;
  throw std::invalid_argument("--precision must be f32 or f64");
}

int run_mesh(const MeshOptions& o) {
  auto t0 = Clock::now();
  sketch::ModelParams params;
  params.canvas = sketch::parse_canvas_size(o.canvas);
  params.irc_px = o.irc;
  params.inflate = {o.sls, o.tec, o.ic, o.thickness};
  params.method = sketch::parse_inflate_method(o.inflate);
  params.shading.enabled = !o.no_shading;
  params.shading.brush = sketch::parse_brush(o.brush);
  params.shading.sfs.light = sketch::parse_light(o.light);
  params.shading.sfs.iterations = o.iterations;
  params.shading.sfs.precision = parse_precision(o.precision);
  if (!std::isfinite(o.depth) || o.depth < 0) throw std::invalid_argument("--depth must be >= 0 px");
  params.shading.apply.depth_px = o.depth;
  params.shading.apply.emboss = o.emboss;
  params.shading.apply.both_sides = o.both_sides;
  if (o.displace != "z" && o.displace != "normal") throw std::invalid_argument("--displace must be z or normal");
  params.shading.apply.displace = o.displace == "z" ? sketch::Displace::z : sketch::Displace::normal;
  if (!sketch::is_supported_mesh_extension(o.output))
    throw sketch::MeshIOError(fmt::format("{}: output must end in .obj, .ply, .stl or .off", o.output));

  sketch::Session session = sketch::read_session_file(o.session);
  const double read_ms = ms_since(t0);
  sketch::Model model = sketch::build_model(session, params);

  t0 = Clock::now();
  sketch::TriMesh mesh = sketch::to_trimesh(model.mesh);
  const double openmesh_ms = ms_since(t0);

  t0 = Clock::now();
  if (auto dir = std::filesystem::path(o.output).parent_path(); !dir.empty())
    std::filesystem::create_directories(dir);
  sketch::write_mesh(mesh, o.output);
  const double write_ms = ms_since(t0);

  if (!o.heightfield.empty()) {
    if (model.height_field.pixels.empty())
      model.height_field = sketch::Image(params.canvas.width, params.canvas.height, 0.0f);
    sketch::write_pfm(o.heightfield, model.height_field);
  }
  const sketch::MeshReport r = sketch::analyze(model.mesh);
  std::string stages = fmt::format("read {:.1f}", read_ms);
  for (const auto& s : model.timings) stages += fmt::format(", {} {:.1f}", s.stage, s.ms);
  stages += fmt::format(", openmesh {:.1f}, write {:.1f}", openmesh_ms, write_ms);
  const std::string shading =
      model.shading_strokes == 0
          ? std::string()
          : fmt::format(", {} shading strokes moved {} vertices up to {:.2f} px", model.shading_strokes,
                        model.shading.moved, model.shading.max_displacement);
  fmt::print("{}: {} vertices, {} faces, {} (euler {}, {} part{}), min angle {:.1f} deg, {} method{}; ms: {}\n",
             o.output, r.vertices, r.triangles,
             r.closed_manifold() ? "closed manifold" : "NOT closed", r.euler, r.components,
             r.components == 1 ? "" : "s", r.min_angle_deg,
             model.method_used == sketch::InflateMethod::sweep ? "sweep" : "general", shading, stages);
  return r.closed_manifold() ? 0 : 3;
}

struct ListenOptions {
  std::string socket;
  bool json = false;
  long count = -1;  // stop after this many samples (-1: until the daemon closes)
};

int run_listen(const ListenOptions& o) {
  int err = 0;
  sketch_client* c = sketch_client_connect(o.socket.empty() ? nullptr : o.socket.c_str(), &err);
  if (!c) throw std::runtime_error(sketch_client_strerror(err));
  if (o.json) fmt::print("{}\n", sketch::session_header_json());
  sketch_event ev;
  long samples = 0;
  // Output goes out whenever the stream pauses (a pipe or file is block-buffered): a reader
  // at the other end sees each event as it happens, and a fast replay still costs one
  // write per batch, not per sample.
  auto next = [&] {
    int n = sketch_client_next(c, &ev, 0);
    if (n == 0) {
      std::fflush(stdout);
      n = sketch_client_next(c, &ev, -1);
    }
    return n;
  };
  int r;
  while ((r = next()) == 1) {
    switch (ev.type) {
      case SKETCH_EVENT_DEVICE: {
        sketch::DeviceInfo d;
        d.id = static_cast<int>(ev.u.device.id);
        d.name = ev.u.device.name;
        d.vendor_id = ev.u.device.vendor_id;
        d.product_id = ev.u.device.product_id;
        if (ev.u.device.width_mm > 0) d.width_mm = ev.u.device.width_mm, d.height_mm = ev.u.device.height_mm;
        d.max_pressure = ev.u.device.pressure_max;
        if (o.json) fmt::print("{}\n", sketch::device_json(d));
        else fmt::print("device {} added: {} ({:04x}:{:04x})\n", d.id, d.name, d.vendor_id, d.product_id);
        break;
      }
      case SKETCH_EVENT_DEVICE_REMOVED:
        if (!o.json) fmt::print("device {} removed\n", ev.u.device.id);
        break;
      case SKETCH_EVENT_STROKE_BEGIN:
      case SKETCH_EVENT_STROKE_END: {
        const auto& st = ev.u.stroke;
        const bool begin = ev.type == SKETCH_EVENT_STROKE_BEGIN;
        if (o.json)
          fmt::print("{}\n", begin ? sketch::stroke_begin_json(int(st.device), int(st.stroke), st.t_us)
                                   : sketch::stroke_end_json(int(st.device), int(st.stroke), st.t_us));
        else if (begin)
          fmt::print("stroke {} begins on device {} at {} us\n", st.stroke, st.device, st.t_us);
        else
          fmt::print("stroke {} ends on device {} at {} us ({})\n", st.stroke, st.device, st.t_us,
                     sketch::hid::to_string(static_cast<sketch::hid::StrokeEndReason>(st.reason)));
        break;
      }
      case SKETCH_EVENT_SAMPLE: {
        const auto& w = ev.u.sample;
        sketch::Sample s;
        s.device = int(w.device);
        if (w.stroke) s.stroke = int(w.stroke);
        s.seq = w.seq, s.t_us = w.t_us, s.x = w.x, s.y = w.y, s.pressure = w.pressure;
        s.tilt_x = w.tilt_x, s.tilt_y = w.tilt_y, s.buttons = w.buttons;
        s.tool = w.tool == SKETCH_TOOL_ERASER ? sketch::Tool::eraser : sketch::Tool::pen;
        if (o.json) fmt::print("{}\n", sketch::sample_json(s));
        else
          fmt::print("sample {} dev {} stroke {} t {} x {:.5f} y {:.5f} p {:.4f} tilt {:.0f},{:.0f} buttons {} {}\n", w.seq,
                     w.device, w.stroke, w.t_us, w.x, w.y, w.pressure, w.tilt_x, w.tilt_y, w.buttons,
                     w.tool == SKETCH_TOOL_ERASER ? "eraser" : "pen");
        ++samples;
        break;
      }
      case SKETCH_EVENT_DROPPED:
        fmt::print(stderr, "sketch listen: {} samples dropped (reading too slowly)\n", ev.u.dropped.count);
        break;
    }
    if (o.count >= 0 && samples >= o.count) break;
  }
  std::fflush(stdout);
  sketch_client_close(c);
  if (r < 0 && r != -SKETCH_CLIENT_ECLOSED) throw std::runtime_error(sketch_client_strerror(r));
  return 0;
}

// `sketch run`: a libsketch client of sketchd — receive the stream, build the model,
// write it. The main job runs it against `sketchd --replay`; with a tablet and sketchd
// live it models what is drawn (it stops once the pen has rested for --until-idle s).
struct RunOptions {
  std::string socket, out = "out";
  double until_idle = 0, ic = 0.6, sls = 1, depth = 6, thickness = 2;
};

int run_run(const RunOptions& o) {
  auto t0 = Clock::now();
  sketch_client* c = nullptr;
  int err = 0;
  for (int attempt = 0; attempt < 100 && !c; ++attempt) {  // the daemon may still be starting
    c = sketch_client_connect(o.socket.empty() ? nullptr : o.socket.c_str(), &err);
    if (!c) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (!c) throw std::runtime_error(sketch_client_strerror(err));
  sketch::Session session;
  std::map<std::pair<int, int>, std::size_t> open;
  std::size_t samples = 0, dropped = 0;
  auto last_activity = Clock::now();
  sketch_event ev;
  while (true) {
    const int r = sketch_client_next(c, &ev, 100);
    if (r < 0) break;  // the daemon closed (end of the replay)
    if (r == 0) {
      const double idle = std::chrono::duration<double>(Clock::now() - last_activity).count();
      if (o.until_idle > 0 && !session.strokes.empty() && open.empty() && idle >= o.until_idle) break;
      continue;
    }
    switch (ev.type) {
      case SKETCH_EVENT_DEVICE: {
        sketch::DeviceInfo d;
        d.id = int(ev.u.device.id);
        d.name = ev.u.device.name;
        d.vendor_id = ev.u.device.vendor_id;
        d.product_id = ev.u.device.product_id;
        if (ev.u.device.width_mm > 0) d.width_mm = ev.u.device.width_mm, d.height_mm = ev.u.device.height_mm;
        d.max_pressure = ev.u.device.pressure_max;
        session.devices.push_back(d);
        break;
      }
      case SKETCH_EVENT_STROKE_BEGIN: {
        sketch::Stroke st;
        st.device = int(ev.u.stroke.device);
        st.id = int(ev.u.stroke.stroke);
        st.t_begin_us = ev.u.stroke.t_us;
        st.phase = session.strokes.empty() ? sketch::Phase::silhouette : sketch::Phase::shading;
        open[{st.device, st.id}] = session.strokes.size();
        session.strokes.push_back(std::move(st));
        last_activity = Clock::now();
        break;
      }
      case SKETCH_EVENT_STROKE_END: {
        auto it = open.find({int(ev.u.stroke.device), int(ev.u.stroke.stroke)});
        if (it != open.end()) {
          session.strokes[it->second].t_end_us = ev.u.stroke.t_us;
          session.strokes[it->second].ended = true;
          open.erase(it);
        }
        last_activity = Clock::now();
        break;
      }
      case SKETCH_EVENT_SAMPLE: {
        const auto& w = ev.u.sample;
        ++samples;
        last_activity = Clock::now();
        auto it = open.find({int(w.device), int(w.stroke)});
        if (!w.stroke || it == open.end()) break;
        sketch::Sample s;
        s.device = int(w.device), s.stroke = int(w.stroke), s.seq = w.seq, s.t_us = w.t_us;
        s.x = w.x, s.y = w.y, s.pressure = w.pressure, s.tilt_x = w.tilt_x, s.tilt_y = w.tilt_y, s.buttons = w.buttons;
        s.tool = w.tool == SKETCH_TOOL_ERASER ? sketch::Tool::eraser : sketch::Tool::pen;
        sketch::Stroke& st = session.strokes[it->second];
        if (st.samples.empty()) st.tool = s.tool;
        st.samples.push_back(s);
        break;
      }
      case SKETCH_EVENT_DROPPED: dropped += ev.u.dropped.count; break;
    }
  }
  sketch_client_close(c);
  const double receive_ms = ms_since(t0);
  fmt::print("received {} samples, {} strokes from sketchd over its socket{} ({:.0f} ms)\n", samples,
             session.strokes.size(), dropped ? fmt::format(", {} dropped", dropped) : "", receive_ms);

  sketch::ModelParams params;
  params.inflate.ic = o.ic;
  params.inflate.sls_px = params.inflate.tec_px = o.sls;
  params.inflate.thickness_px = o.thickness;
  params.shading.apply.depth_px = o.depth;
  sketch::Model model = sketch::build_model(session, params);
  std::filesystem::create_directories(o.out);
  const std::string dir = o.out;
  {
    std::ofstream f(dir + "/session.jsonl");
    sketch::write_session(f, session);
  }
  t0 = Clock::now();
  sketch::TriMesh mesh = sketch::to_trimesh(model.mesh);
  const double om_ms = ms_since(t0);
  t0 = Clock::now();
  sketch::write_mesh(mesh, dir + "/model.obj");
  sketch::write_mesh(mesh, dir + "/model.stl");
  const double write_ms = ms_since(t0);
  const sketch::MeshReport r = sketch::analyze(model.mesh);
  std::string stages;
  for (const auto& st : model.timings) stages += fmt::format(" {} {:.1f} ms,", st.stage, st.ms);
  fmt::print("model: {} triangles, {}, {} method; stages:{} openmesh {:.1f} ms, write {:.1f} ms\n", r.triangles,
             r.closed_manifold() ? "closed manifold" : "NOT closed",
             model.method_used == sketch::InflateMethod::sweep ? "sweep" : "general", stages, om_ms, write_ms);
  fmt::print("wrote {0}/session.jsonl, {0}/model.obj, {0}/model.stl\n", dir);
  return r.closed_manifold() ? 0 : 3;
}

struct SfsOptions {
  std::string image, output, png;
  std::string light = "0,0,1";
  int iterations = 2;
  std::string precision = "f64";
};

int run_sfs(const SfsOptions& o) {
  sketch::SfsParams p;
  p.light = sketch::parse_light(o.light);
  p.iterations = o.iterations;
  p.precision = parse_precision(o.precision);
  auto t0 = Clock::now();
  const sketch::Image e = sketch::read_gray8(o.image);
  const sketch::Image z = sketch::tsai_shah(e, p);
  const double ms = ms_since(t0);
  sketch::write_pfm(o.output, z);
  if (!o.png.empty()) sketch::write_png16_normalized(o.png, z);
  auto [lo, hi] = std::minmax_element(z.pixels.begin(), z.pixels.end());
  fmt::print("{}: {}x{} depth after {} sweeps ({}), Z in [{:.4g}, {:.4g}]; {:.1f} ms\n", o.output, z.width, z.height,
             p.iterations, o.precision, *lo, *hi, ms);
  return 0;
}

struct DecodeOptions {
  std::string trace;
  std::string output;
  std::string protocol;
  std::string device;  // VID:PID
  bool quiet = false;
};

int run_decode(const DecodeOptions& o) {
  sketch::hid::TraceReadOptions ropts;
  sketch::hid::DecodeOptions dopts;
  dopts.protocol = o.protocol;
  if (!o.protocol.empty()) ropts.allow_missing_descriptor = true;
  if (!o.device.empty()) {
    unsigned vid = 0, pid = 0;
    char colon = 0;
    std::istringstream in(o.device);
    in >> std::hex >> vid >> colon >> pid;
    if (!in || colon != ':' || vid > 0xffff || pid > 0xffff)
      throw std::invalid_argument(fmt::format("--device \"{}\" must be VID:PID in hex", o.device));
    dopts.vendor_id = static_cast<std::uint16_t>(vid);
    dopts.product_id = static_cast<std::uint16_t>(pid);
  }
  auto trace = sketch::hid::read_trace_file(o.trace, ropts);
  if (!trace) {
    const auto& e = trace.error();
    throw std::runtime_error(e.position ? fmt::format("{}:{}: {}", o.trace, e.position, e.reason)
                                        : fmt::format("{}: {}", o.trace, e.reason));
  }
  const sketch::hid::Decoded decoded = sketch::hid::decode_trace(*trace, dopts);
  bool any = false;
  for (const auto& d : decoded.devices) any = any || d.error.empty();
  if (o.output.empty() || o.output == "-") {
    sketch::hid::write_session_jsonl(std::cout, decoded);
    fmt::print(stderr, "{}", sketch::hid::summary_text(decoded));
  } else {
    std::ofstream out(o.output, std::ios::binary);
    if (!out) throw std::runtime_error(fmt::format("{}: cannot open for writing", o.output));
    sketch::hid::write_session_jsonl(out, decoded);
    out.close();
    if (!out) throw std::runtime_error(fmt::format("{}: write failed", o.output));
    if (!o.quiet) fmt::print("{}", sketch::hid::summary_text(decoded));
  }
  if (!any) {
    std::string why = decoded.devices.empty() ? "no device" : decoded.devices.front().error;
    throw std::runtime_error(fmt::format("{}: nothing decoded: {}", o.trace, why));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sketch: turn pen sessions into 3D models (Sketchform)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(SKETCH_VERSION));

  MeshOptions mesh;
  auto* mesh_cmd = app.add_subcommand("mesh", "Inflate a session's silhouette into a closed mesh");
  mesh_cmd->add_option("session", mesh.session, "Session file (JSON Lines)")->required();
  mesh_cmd->add_option("-o,--output", mesh.output, "Output mesh: .obj, .ply, .stl or .off")->required();
  mesh_cmd->add_option("--canvas", mesh.canvas, "Canvas size WxH in pixels")->capture_default_str();
  mesh_cmd->add_option("--irc", mesh.irc, "Input Point Resampling Constant, px")->capture_default_str();
  mesh_cmd->add_option("--sls", mesh.sls, "Sweep Line Spacing, px")->capture_default_str();
  mesh_cmd->add_option("--tec", mesh.tec, "Triangulation Edge Constant, px")->capture_default_str();
  mesh_cmd->add_option("--ic", mesh.ic, "Inflation Constant (0 flat, 1 round)")->capture_default_str();
  mesh_cmd->add_option("--thickness", mesh.thickness, "Slab thickness when IC = 0, px")
      ->capture_default_str();

  DecodeOptions decode;
  auto* decode_cmd = app.add_subcommand("decode", "Turn a hid-recorder trace into a session file");
  decode_cmd->add_option("trace", decode.trace, "hid-recorder trace")->required();
  decode_cmd->add_option("-o,--output", decode.output, "Session file to write (default: stdout)");
  decode_cmd->add_option("--protocol", decode.protocol,
                         "Force a protocol (for captures without a descriptor): generic, wacom-bpt, "
                         "wacom-intuos, wacom-graphire, wacom-penpartner, huion-v1, huion-v2, xppen-v2");
  decode_cmd->add_option("--device", decode.device, "USB id VID:PID (hex) when the trace has no I: line");
  decode_cmd->add_flag("-q,--quiet", decode.quiet, "Do not print the summary");

  mesh_cmd->add_option("--inflate", mesh.inflate, "auto (sweep where it can, else general), sweep or general")
      ->capture_default_str();
  mesh_cmd->add_option("--depth", mesh.depth, "Height-field depth D, px (Eq. 3.4)")->capture_default_str();
  mesh_cmd->add_option("--light", mesh.light, "SFS light direction X,Y,Z")->capture_default_str();
  mesh_cmd->add_option("--iterations", mesh.iterations, "SFS sweeps")->capture_default_str();
  mesh_cmd->add_option("--precision", mesh.precision, "SFS arithmetic: f64 or f32")->capture_default_str();
  mesh_cmd->add_option("--brush", mesh.brush, "Brush: small, medium, large or a radius in px")->capture_default_str();
  mesh_cmd->add_flag("--no-shading", mesh.no_shading, "Ignore the shading strokes");
  mesh_cmd->add_flag("--emboss", mesh.emboss, "Ink raises the surface instead of carving it");
  mesh_cmd->add_flag("--both-sides", mesh.both_sides, "Apply the height field to the back half too");
  mesh_cmd->add_option("--displace", mesh.displace, "Move vertices along z or the normal")->capture_default_str();
  mesh_cmd->add_option("--heightfield", mesh.heightfield, "Also write the height field as PFM");

  SfsOptions sfs;
  auto* sfs_cmd = app.add_subcommand("sfs", "Tsai-Shah shape from shading of a grayscale image");
  sfs_cmd->add_option("image", sfs.image, "8-bit grayscale PGM or PNG (value/255 = brightness)")->required();
  sfs_cmd->add_option("-o,--output", sfs.output, "Depth map, PFM")->required();
  sfs_cmd->add_option("--png", sfs.png, "Also write a normalized 16-bit PNG preview");
  sfs_cmd->add_option("--light", sfs.light, "Light direction X,Y,Z")->capture_default_str();
  sfs_cmd->add_option("--iterations", sfs.iterations, "Sweeps")->capture_default_str();
  sfs_cmd->add_option("--precision", sfs.precision, "f64 or f32")->capture_default_str();

  ListenOptions listen;
  auto* listen_cmd = app.add_subcommand("listen", "Print the stream of a running sketchd");
  listen_cmd->add_option("--socket", listen.socket, "sketchd's socket (default: $XDG_RUNTIME_DIR/sketchd/samples.sock)");
  listen_cmd->add_flag("--json", listen.json, "Print session-format JSON Lines (a capture is a session file)");
  listen_cmd->add_option("--count", listen.count, "Stop after this many samples");

  RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "Receive a drawing from sketchd and model it (the main job's client)");
  run_cmd->add_option("--socket", run.socket, "sketchd's socket (default: $XDG_RUNTIME_DIR/sketchd/samples.sock)");
  run_cmd->add_option("--out", run.out, "Folder for session.jsonl, model.obj, model.stl")->capture_default_str();
  run_cmd->add_option("--until-idle", run.until_idle, "Live: stop when the pen rested this many seconds (0: until sketchd closes)");
  run_cmd->add_option("--ic", run.ic, "Inflation Constant")->capture_default_str();
  run_cmd->add_option("--sls", run.sls, "Sweep Line Spacing (and TEC), px")->capture_default_str();
  run_cmd->add_option("--depth", run.depth, "Shading depth, px")->capture_default_str();
  run_cmd->add_option("--thickness", run.thickness, "Slab thickness when IC = 0, px")->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    if (*mesh_cmd) return run_mesh(mesh);
    if (*decode_cmd) return run_decode(decode);
    if (*sfs_cmd) return run_sfs(sfs);
    if (*listen_cmd) return run_listen(listen);
    if (*run_cmd) return run_run(run);
  } catch (const std::exception& e) {
    std::string msg = e.what();
    for (char& c : msg)
      if (c == '\n') c = ' ';
    fmt::print(stderr, "sketch {}: {}\n", app.get_subcommands().front()->get_name(), msg);
    return 1;
  }
  return 0;
}
