// `sketch gallery OUTDIR`: index.html of the models a batch wrote there (pages.hpp) — each
// in <model-viewer> (npm @google/model-viewer, copied into OUTDIR: no network when
// viewed), its sketch, its parameters and a download link. Browsers fetch no models for a
// page opened from disk, so it is for serving: `sketch serve OUTDIR` makes the same page.
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "pages.hpp"

namespace fs = std::filesystem;

namespace sketch::tools {

namespace {

struct GalleryOptions {
  std::string dir, model_viewer, title = "Sketchform models";
};

}  // namespace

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

namespace {

int run_gallery(const GalleryOptions& o) {
  if (!fs::is_directory(o.dir)) throw std::runtime_error(fmt::format("{}: not a folder", o.dir));
  std::vector<std::string> unsafe;
  const auto models = list_models(o.dir, &unsafe);
  for (const auto& n : unsafe)
    fmt::print(stderr, "sketch gallery: {}.glb left out: a model's name may have only letters, digits, '.', '_' and '-' (it is its URL)\n", n);
  const std::size_t shown = models.size();
  fs::copy_file(find_model_viewer(o.model_viewer), fs::path(o.dir) / "model-viewer.min.js",
                fs::copy_options::overwrite_existing);
  const std::string page = gallery_page(models, o.title, "model-viewer.min.js");
  const std::string tmp = (fs::path(o.dir) / "index.html.tmp").string();
  {
    std::ofstream out(tmp);
    out << page;
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write", tmp));
  }
  fs::rename(tmp, fs::path(o.dir) / "index.html");
  fmt::print("{}/index.html: {} models\n", o.dir, shown);
  // A browser will not fetch the models of a page opened from disk (file://).
  fmt::print("to look at it: sketch serve {}  (then open http://127.0.0.1:8080/)\n", o.dir);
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
