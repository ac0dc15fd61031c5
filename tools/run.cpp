// `sketch run`: a client of sketchd — receive the stream, build the model, write it. The
// main job runs it against `sketchd --replay`; with a tablet and sketchd live it models
// what is drawn (it stops once the pen has rested for --until-idle s).
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include "commands.hpp"
#include "sketch/client.hpp"
#include "sketch/cli/model_options.hpp"
#include "sketch/cli/socket_option.hpp"
#include "sketch/session.hpp"
#include "sketch/export.hpp"
#include "sketch/trimesh.hpp"

namespace sketch::tools {

namespace {

struct RunOptions {
  std::string socket, out = "out";
  double until_idle = 0;
  cli::ModelOptions model;
};

int run_run(const RunOptions& o) {
  const ModelParams params = cli::model_params(o.model);
  auto t0 = Clock::now();
  std::unique_ptr<Client> client;
  int err = 0;
  for (int attempt = 0; attempt < 100 && !client; ++attempt) {  // the daemon may still be starting
    client = Client::connect(o.socket, &err);
    if (!client) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (!client) throw std::runtime_error(sketch_client_strerror(err));
  SessionRecorder recorder;
  std::size_t samples = 0;
  auto last_activity = Clock::now();
  Event ev;
  while (true) {
    const int r = client->next(ev, 100);
    if (r < 0) break;  // the daemon closed (end of the replay)
    if (r == 0) {
      const double idle = std::chrono::duration<double>(Clock::now() - last_activity).count();
      if (o.until_idle > 0 && !recorder.session().strokes.empty() && recorder.open_strokes() == 0 &&
          idle >= o.until_idle)
        break;
      continue;
    }
    if (std::holds_alternative<Sample>(ev) || std::holds_alternative<StrokeBegin>(ev) ||
        std::holds_alternative<StrokeEnd>(ev))
      last_activity = Clock::now();
    samples += std::holds_alternative<Sample>(ev);
    recorder.add(ev);  // a stream that joins mid-stroke starts with that stroke's tail
  }
  client.reset();
  const std::uint64_t dropped = recorder.dropped(), overruns = recorder.overruns();
  Session session = recorder.finish();
  const double receive_ms = ms_since(t0);
  fmt::print("received {} samples, {} strokes from sketchd over its socket{}{} ({:.0f} ms)\n", samples,
             session.strokes.size(), dropped ? fmt::format(", {} dropped", dropped) : "",
             overruns ? fmt::format(", reports lost by the tablet's kernel queue {} times", overruns) : "", receive_ms);

  Model model = build_model(session, params);
  std::filesystem::create_directories(o.out);
  const std::string dir = o.out;
  {
    std::ofstream f(dir + "/session.jsonl");
    write_session(f, session);
  }
  t0 = Clock::now();
  export_mesh(model.mesh, dir + "/model.obj");
  export_mesh(model.mesh, dir + "/model.stl");
  export_mesh(model.mesh, dir + "/model.glb");
  const double write_ms = ms_since(t0);
  const MeshReport r = analyze(model.mesh);
  std::string stages;
  for (const auto& st : model.timings) stages += fmt::format(" {} {:.1f} ms,", st.stage, st.ms);
  fmt::print("model: {} triangles, {}, {} method; stages:{} write {:.1f} ms\n", r.triangles,
             r.closed_manifold() ? "closed manifold" : "NOT closed",
             model.method_used == InflateMethod::sweep ? "sweep" : "general", stages, write_ms);
  fmt::print("drawing: {}\n", model.interpretation);
  fmt::print("wrote {0}/session.jsonl, {0}/model.obj, {0}/model.stl, {0}/model.glb\n", dir);
  return r.closed_manifold() ? 0 : 3;
}

}  // namespace

Command add_run(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand("run", "Receive a drawing from sketchd and model it (the main job's client)");
  cli::add_socket_option(*cmd, o->socket);
  cmd->add_option("--out", o->out, "Folder for session.jsonl, model.obj, model.stl")->capture_default_str();
  cmd->add_option("--until-idle", o->until_idle,
                  "Live: stop when the pen rested this many seconds (0: until sketchd closes)");
  cli::add_model_options(*cmd, o->model);
  return {cmd, [o] { return run_run(*o); }};
}

}  // namespace sketch::tools
