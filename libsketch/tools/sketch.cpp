// `sketch`: the command-line front of libsketch.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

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
};

int run_mesh(const MeshOptions& o) {
  auto t0 = Clock::now();
  sketch::ModelParams params;
  params.canvas = sketch::parse_canvas_size(o.canvas);
  params.irc_px = o.irc;
  params.inflate = {o.sls, o.tec, o.ic, o.thickness};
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

  const sketch::MeshReport r = sketch::analyze(model.mesh);
  std::string stages = fmt::format("read {:.1f}", read_ms);
  for (const auto& s : model.timings) stages += fmt::format(", {} {:.1f}", s.stage, s.ms);
  stages += fmt::format(", openmesh {:.1f}, write {:.1f}", openmesh_ms, write_ms);
  fmt::print("{}: {} vertices, {} faces, {} (euler {}, {} part{}), min angle {:.1f} deg; ms: {}\n",
             o.output, r.vertices, r.triangles,
             r.closed_manifold() ? "closed manifold" : "NOT closed", r.euler, r.components,
             r.components == 1 ? "" : "s", r.min_angle_deg, stages);
  return r.closed_manifold() ? 0 : 3;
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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    if (*mesh_cmd) return run_mesh(mesh);
  } catch (const std::exception& e) {
    std::string msg = e.what();
    for (char& c : msg)
      if (c == '\n') c = ' ';
    fmt::print(stderr, "sketch {}: {}\n", app.get_subcommands().front()->get_name(), msg);
    return 1;
  }
  return 0;
}
