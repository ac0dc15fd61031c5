// `sketch batch INPUT... -o OUTDIR`: sessions and HID traces (decoded first) → models in
// every format asked, on all cores, each input in a process of its own (a crash costs that
// input only), a progress bar on a terminal, one summary table, nothing half-written.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "hid/decode.hpp"
#include "sketch/export.hpp"
#include "sketch/cli/model_options.hpp"
#include "sketch/session.hpp"

namespace fs = std::filesystem;

namespace sketch::tools {

namespace {

struct BatchOptions {
  std::vector<std::string> inputs;
  std::string output, formats = "glb";
  unsigned jobs = 0;  // 0: one per core
  bool quantize = false, texture = false, no_normal_map = false;
  std::size_t max_bytes = 0;
  cli::ModelOptions model;
};

struct Result {
  std::string input;
  bool ok = false;
  std::size_t triangles = 0;
  bool closed = false;
  double ms = 0;
  std::string error;
  std::vector<std::string> files;
};

// The viewer beside this program (installed: same directory; build tree: ../viewer).
std::string viewer_binary() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  for (const fs::path& p : {self.parent_path() / "sketch-viewer", self.parent_path().parent_path() / "viewer" / "sketch-viewer"})
    if (fs::exists(p)) return p.string();
  return "sketch-viewer";
}

// The PNG through the viewer's headless renderer (a process of its own, under xvfb-run
// when there is no display).
void render_png(const std::string& session, const std::string& png, const BatchOptions& o) {
  std::vector<std::string> argv;
  if (!std::getenv("DISPLAY")) argv = {"xvfb-run", "-a", "-s", "-screen 0 1600x1200x24"};
  for (const std::string& a : {viewer_binary(), std::string("--render"), session, std::string("--screenshot"), png,
                               std::string("--size"), std::string("960x360"), std::string("--layout"), std::string("both"),
                               std::string("--sls"), std::to_string(o.model.sls), std::string("--ic"), std::to_string(o.model.ic)})
    argv.push_back(a);
  std::string cmd;
  for (const auto& a : argv) cmd += "'" + a + "' ";
  cmd += ">/dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error(fmt::format("{}: the viewer could not render it", png));
}

// One input, in the child: model it and write every format; the result as one JSON line.
nlohmann::json run_one(const BatchOptions& o, const ModelParams& params, const std::string& input, const std::string& base) {
  const auto t0 = Clock::now();
  nlohmann::json r = {{"input", input}};
  // Tests: make this input's process crash, to show the others go on.
  if (const char* c = std::getenv("SKETCH_BATCH_TEST_CRASH"); c && *c && input.find(c) != std::string::npos) std::abort();
  const Session session = hid::read_drawing_file(input);
  const Model model = build_model(session, params);
  ExportOptions eo;
  eo.quantize = o.quantize;
  eo.normal_maps = !o.no_normal_map;
  eo.canvas_width = params.canvas.width, eo.canvas_height = params.canvas.height;
  if (o.texture && !model.canvas.pixels.empty()) eo.canvas_texture = &model.canvas;
  eo.extras = {{"generator", "sketch batch"}, {"session", input}, {"parameters", cli::describe(o.model)},
               {"drawing", model.interpretation}};
  std::vector<std::string> files;
  std::stringstream fl(o.formats);
  for (std::string f; std::getline(fl, f, ',');) {
    if (f == "png") continue;
    const auto fmt_ = mesh_format_of("x." + f);
    if (!fmt_) throw std::invalid_argument(fmt::format("--format {}: not one of {}, png", f, mesh_format_list()));
    const IndexedMesh& mesh = model.mesh;
    IndexedMesh fitted;
    const IndexedMesh* out = &mesh;
    ExportOptions fo = eo;  // what fitting chose (normal maps and their size) is this file's
    if (o.max_bytes) fitted = fit_model_to_bytes(session, params, mesh, *fmt_, o.max_bytes, fo), out = &fitted;
    export_mesh(*out, base + "." + f, fo);
    files.push_back(base + "." + f);
  }
  // The session itself beside the models (the gallery's sketch, a re-run's input).
  {
    const std::string tmp = base + ".jsonl.tmp";
    std::ofstream s(tmp);
    write_session(s, session);
    s.close();
    if (!s || std::rename(tmp.c_str(), (base + ".session.jsonl").c_str()) != 0)
      throw std::runtime_error(fmt::format("{}.session.jsonl: cannot write", base));
  }
  if (("," + o.formats + ",").find(",png,") != std::string::npos) {
    render_png(base + ".session.jsonl", base + ".png", o);
    files.push_back(base + ".png");
  }
  const MeshReport rep = analyze(model.mesh);
  r["ok"] = true;
  r["triangles"] = rep.triangles;
  r["closed"] = rep.closed_manifold();
  r["files"] = files;
  r["drawing"] = model.interpretation;
  r["parameters"] = cli::describe(o.model);
  r["ms"] = ms_since(t0);
  return r;
}

int run_batch(const BatchOptions& o) {
  if (o.inputs.empty()) throw std::invalid_argument("give sessions (.jsonl) or traces to model");
  const ModelParams params = cli::model_params(o.model);
  fs::create_directories(o.output);
  const unsigned jobs = o.jobs ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  const bool tty = ::isatty(STDOUT_FILENO);
  struct Job {
    pid_t pid;
    int fd;
    std::size_t index;
    std::string out;
  };
  std::vector<Result> results(o.inputs.size());
  // Each input's output name: its file name without .jsonl / .hid.txt / .txt, numbered
  // when two inputs would share one.
  std::vector<std::string> bases;
  std::map<std::string, int> seen;
  for (const auto& in : o.inputs) {
    std::string b = fs::path(in).filename().string();
    for (const char* ext : {".jsonl", ".hid.txt", ".txt"})
      if (b.size() > std::strlen(ext) && b.compare(b.size() - std::strlen(ext), std::strlen(ext), ext) == 0) {
        b.resize(b.size() - std::strlen(ext));
        break;
      }
    const int n = ++seen[b];
    bases.push_back((fs::path(o.output) / (n == 1 ? b : fmt::format("{}-{}", b, n))).string());
  }
  std::deque<std::size_t> todo;
  for (std::size_t k = 0; k < o.inputs.size(); ++k) todo.push_back(k);
  std::vector<Job> running;
  std::size_t done = 0, failed = 0;
  const auto t0 = Clock::now();
  auto progress = [&](const Result& r) {
    if (tty) {
      const int width = 30, filled = static_cast<int>(width * done / o.inputs.size());
      const double eta = done ? ms_since(t0) / 1000.0 * double(o.inputs.size() - done) / double(done) : 0;
      fmt::print("\r[{}{}] {}/{} models, {} failed, {:.0f} s left   ", std::string(std::size_t(filled), '#'),
                 std::string(std::size_t(width - filled), '.'), done, o.inputs.size(), failed, eta);
      std::fflush(stdout);
    } else {
      fmt::print("{}/{} {}: {}\n", done, o.inputs.size(), r.input, r.ok ? fmt::format("{} triangles", r.triangles) : r.error);
    }
  };
  while (!todo.empty() || !running.empty()) {
    while (!todo.empty() && running.size() < jobs) {
      const std::size_t k = todo.front();
      todo.pop_front();
      int p[2];
      if (::pipe2(p, O_CLOEXEC) != 0) throw std::runtime_error("cannot create a pipe");
      const pid_t pid = ::fork();
      if (pid == 0) {
        ::close(p[0]);
        std::string line;
        try {
          line = run_one(o, params, o.inputs[k], bases[k]).dump();
        } catch (const std::exception& e) {
          std::string msg = e.what();
          for (char& c : msg)
            if (c == '\n') c = ' ';
          line = nlohmann::json{{"input", o.inputs[k]}, {"ok", false}, {"error", msg}}.dump();
        }
        line += "\n";
        [[maybe_unused]] auto w = ::write(p[1], line.data(), line.size());
        ::_exit(0);
      }
      ::close(p[1]);
      running.push_back({pid, p[0], k, {}});
    }
    // Read whatever the children wrote; reap those that finished.
    std::vector<pollfd> fds;
    for (const Job& j : running) fds.push_back({j.fd, POLLIN, 0});
    ::poll(fds.data(), fds.size(), 1000);
    for (std::size_t q = 0; q < running.size();) {
      Job& j = running[q];
      char buf[4096];
      ssize_t n;
      while ((n = ::read(j.fd, buf, sizeof buf)) > 0) j.out.append(buf, static_cast<std::size_t>(n));
      int status = 0;
      if (n == 0 && ::waitpid(j.pid, &status, 0) == j.pid) {
        ::close(j.fd);
        Result& r = results[j.index];
        r.input = o.inputs[j.index];
        const auto js = nlohmann::json::parse(j.out, nullptr, false);
        if (!js.is_discarded() && js.is_object()) {
          r.ok = js.value("ok", false);
          r.error = js.value("error", "");
          r.triangles = js.value("triangles", std::size_t(0));
          r.closed = js.value("closed", false);
          r.ms = js.value("ms", 0.0);
          if (js.contains("files")) r.files = js["files"].get<std::vector<std::string>>();
          if (r.ok) {
            // The gallery's record of this model.
            std::string base = r.files.empty() ? "" : r.files.front().substr(0, r.files.front().find_last_of('.'));
            if (!base.empty()) std::ofstream(base + ".json") << js.dump(1) << "\n";
          }
        } else if (WIFSIGNALED(status)) {
          r.error = fmt::format("crashed ({})", strsignal(WTERMSIG(status)));
        } else {
          r.error = fmt::format("ended without a result (exit {})", WEXITSTATUS(status));
        }
        ++done;
        failed += !r.ok;
        progress(r);
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(q));
        continue;
      }
      ++q;
    }
  }
  if (tty) fmt::print("\n");
  // The summary table.
  std::size_t w = 5;
  for (const auto& r : results) w = std::max(w, r.input.size());
  fmt::print("{:<{}}  {:>10}  {:>6}  {:>8}  {}\n", "input", w, "triangles", "closed", "ms", "error");
  for (const auto& r : results)
    fmt::print("{:<{}}  {:>10}  {:>6}  {:>8.0f}  {}\n", r.input, w, r.ok ? std::to_string(r.triangles) : "-",
               r.ok ? (r.closed ? "yes" : "NO") : "-", r.ms, r.error);
  fmt::print("{} of {} modelled in {:.1f} s on {} job{} → {}\n", o.inputs.size() - failed, o.inputs.size(),
             ms_since(t0) / 1000.0, jobs, jobs == 1 ? "" : "s", o.output);
  return failed ? 1 : 0;
}

}  // namespace

Command add_batch(CLI::App& app) {
  auto o = std::make_shared<BatchOptions>();
  auto* cmd = app.add_subcommand("batch", "Model many sessions or traces at once, on all cores");
  cmd->add_option("inputs", o->inputs, "Session files (.jsonl) and HID traces")->required();
  cmd->add_option("-o,--output", o->output, "Folder for the models")->required();
  cmd->add_option("--format", o->formats, "Comma-separated: glb, gltf, obj, ply, stl, off, png")->capture_default_str();
  cmd->add_option("-j,--jobs", o->jobs, "Models built at once (default: one per core)");
  cmd->add_flag("--quantize", o->quantize, "glTF/GLB: quantized attributes");
  cmd->add_flag("--texture", o->texture, "glTF/GLB: the ink canvas as a texture");
  cmd->add_flag("--no-normal-map", o->no_normal_map, "glTF/GLB: a budgeted model without the normal maps of the full one's relief");
  cmd->add_option("--max-bytes", o->max_bytes, "Simplify each file to at most this many bytes");
  cli::add_model_options(*cmd, o->model);
  return {cmd, [o] { return run_batch(*o); }};
}

}  // namespace sketch::tools
