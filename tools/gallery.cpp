// `sketch gallery OUTDIR`: a static, offline index.html of the models a batch wrote there —
// each in <model-viewer> (npm @google/model-viewer, copied into OUTDIR: no network when
// viewed), its sketch, its parameters and a download link. A kiosk can show it on a second
// screen.
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"

namespace fs = std::filesystem;

namespace sketch::tools {

namespace {

struct GalleryOptions {
  std::string dir, model_viewer, title = "Sketchform models";
};

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

// Where <model-viewer>'s bundle is: --model-viewer, $SKETCH_MODEL_VIEWER, the installed
// copy, or the source tree's npm folder (a build tree).
std::string find_model_viewer(const std::string& given) {
  std::vector<std::string> candidates;
  if (!given.empty()) candidates.push_back(given);
  if (const char* e = std::getenv("SKETCH_MODEL_VIEWER")) candidates.push_back(e);
  candidates.push_back(std::string(SKETCH_DATA_DIR) + "/model-viewer-umd.min.js");
  candidates.push_back(std::string(SKETCH_SOURCE_DIR) + "/tests/npm/node_modules/@google/model-viewer/dist/model-viewer-umd.min.js");
  for (const auto& c : candidates)
    if (fs::exists(c)) return c;
  throw std::runtime_error(
      "cannot find <model-viewer> (model-viewer-umd.min.js from npm @google/model-viewer): give --model-viewer FILE");
}

int run_gallery(const GalleryOptions& o) {
  if (!fs::is_directory(o.dir)) throw std::runtime_error(fmt::format("{}: not a folder", o.dir));
  std::vector<nlohmann::json> models;
  for (const auto& e : fs::directory_iterator(o.dir)) {
    if (e.path().extension() != ".json") continue;
    std::ifstream in(e.path());
    const auto j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.value("ok", false)) continue;
    models.push_back(j);
  }
  std::sort(models.begin(), models.end(), [](const auto& a, const auto& b) { return a.value("input", "") < b.value("input", ""); });
  std::size_t shown = 0;
  std::string cards;
  for (const auto& m : models) {
    std::string glb;
    for (const auto& f : m.value("files", std::vector<std::string>{}))
      if (fs::path(f).extension() == ".glb") glb = fs::path(f).filename().string();
    if (glb.empty()) continue;
    const std::string stem = glb.substr(0, glb.size() - 4);
    const bool png = fs::exists(fs::path(o.dir) / (stem + ".png"));
    cards += fmt::format(R"(  <figure>
    <model-viewer src="{0}" alt="{1}" loading="eager" camera-controls auto-rotate shadow-intensity="0.8" exposure="1.1"{2}></model-viewer>
    <figcaption><b>{1}</b><br>{3} triangles · {4}<br><small>{5}</small><br><small>{6}</small><br><a href="{0}" download>download {0}</a>{7}</figcaption>
  </figure>
)",
                         html_escape(glb), html_escape(fs::path(m.value("input", "")).filename().string()),
                         png ? fmt::format(" poster=\"{}\"", html_escape(stem + ".png")) : "", m.value("triangles", 0),
                         m.value("closed", false) ? "closed" : "NOT closed", html_escape(m.value("drawing", "")),
                         html_escape(m.value("parameters", "")),
                         png ? fmt::format(" · <a href=\"{}\">sketch</a>", html_escape(stem + ".png")) : "");
    ++shown;
  }
  fs::copy_file(find_model_viewer(o.model_viewer), fs::path(o.dir) / "model-viewer.min.js",
                fs::copy_options::overwrite_existing);
  const std::string page = fmt::format(R"(<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{0}</title>
<script src="model-viewer.min.js"></script>
<style>
  body {{ font-family: system-ui, sans-serif; margin: 1.5em; background: #f6f5f2; color: #222; }}
  main {{ display: grid; grid-template-columns: repeat(auto-fill, minmax(300px, 1fr)); gap: 1.2em; }}
  figure {{ margin: 0; background: white; border-radius: 8px; box-shadow: 0 1px 4px #0002; padding: 0.6em; }}
  model-viewer {{ width: 100%; height: 300px; background: #fbfaf8; }}
  figcaption {{ font-size: 0.9em; line-height: 1.4; }}
</style>
</head>
<body data-models="{1}" data-loaded="0" data-errors="0">
<h1>{0}</h1>
<p>{1} models made with Sketchform from drawings. Drag to turn a model, scroll to zoom; each can be downloaded as GLB (phones, web pages, AR viewers, Blender).</p>
<main>
{2}</main>
<script>
  // Counts what loaded (a test reads these attributes).
  for (const mv of document.querySelectorAll('model-viewer')) {{
    mv.addEventListener('load', () => {{ document.body.dataset.loaded = Number(document.body.dataset.loaded) + 1; }});
    mv.addEventListener('error', (e) => {{ document.body.dataset.errors = Number(document.body.dataset.errors) + 1; console.error('model-viewer error', mv.src, e.detail); }});
  }}
</script>
</body>
</html>
)",
                                       html_escape(o.title), shown, cards);
  const std::string tmp = (fs::path(o.dir) / "index.html.tmp").string();
  {
    std::ofstream out(tmp);
    out << page;
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write", tmp));
  }
  fs::rename(tmp, fs::path(o.dir) / "index.html");
  fmt::print("{}/index.html: {} models\n", o.dir, shown);
  return shown ? 0 : 1;
}

}  // namespace

Command add_gallery(CLI::App& app) {
  auto o = std::make_shared<GalleryOptions>();
  auto* cmd = app.add_subcommand("gallery", "Write an offline web page of the models `sketch batch` wrote into a folder");
  cmd->add_option("dir", o->dir, "The folder `sketch batch -o` wrote (with --format glb[,png])")->required();
  cmd->add_option("--model-viewer", o->model_viewer, "model-viewer-umd.min.js (npm @google/model-viewer)");
  cmd->add_option("--title", o->title, "The page's title")->capture_default_str();
  return {cmd, [o] { return run_gallery(*o); }};
}

}  // namespace sketch::tools
