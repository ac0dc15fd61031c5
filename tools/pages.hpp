// The web pages of a folder of models (what `sketch batch` and the kiosk write: NAME.glb
// beside its record NAME.json, a poster NAME.png, the drawing NAME.session.jsonl): the
// gallery, a page per model with <model-viewer> (AR on phones) and the live page that
// shows the newest model. `sketch gallery` writes the gallery to a file; `sketch serve`
// makes every page on request, from what the folder holds at that moment.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sketch::tools {

struct ModelEntry {
  std::string name;          // the file stem: NAME.glb, NAME.json, ...
  nlohmann::json record;     // NAME.json as written
  std::vector<std::string> files;  // the files of this model in the folder (file names)
  bool poster = false;       // NAME.png
  std::filesystem::file_time_type written;  // NAME.json's time
};

// The models of `dir`: every NAME.json that says ok and has its NAME.glb, by input name.
// Names no URL can carry go to `unsafe` (when given), not into the list.
std::vector<ModelEntry> list_models(const std::filesystem::path& dir, std::vector<std::string>* unsafe = nullptr);
// The newest of them (by record time); nullptr for none.
const ModelEntry* newest(const std::vector<ModelEntry>& models);

// A model's name as it may appear in a URL: [A-Za-z0-9._-] and not starting with '.';
// other names are left out of the pages (and refused by the server).
bool url_safe_name(const std::string& name);

std::string html_escape(const std::string& s);

// `script`: where the page loads <model-viewer> from ("model-viewer.min.js" beside it).
std::string gallery_page(const std::vector<ModelEntry>& models, const std::string& title, const std::string& script);
std::string model_page(const ModelEntry& model, const std::string& script);
// The newest model, swapped in when a newer one appears (it asks /latest.json).
std::string live_page(const std::string& script);
// {"name": ..., "page": "/m/NAME", "glb": "/NAME.glb"}, or {} when there is none.
std::string latest_json(const std::vector<ModelEntry>& models);

}  // namespace sketch::tools
