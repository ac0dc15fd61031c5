#include "pages.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fmt/format.h>
#include <fstream>

namespace fs = std::filesystem;

namespace sketch::tools {

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

bool url_safe_name(const std::string& name) {
  if (name.empty() || name.front() == '.' || name.size() > 200) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
  });
}

std::vector<ModelEntry> list_models(const fs::path& dir, std::vector<std::string>* unsafe) {
  std::vector<ModelEntry> models;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const fs::path& p = e.path();
    if (p.extension() != ".json" || !e.is_regular_file(ec)) continue;
    const std::string name = p.stem().string();
    if (!fs::is_regular_file(dir / (name + ".glb"), ec)) continue;
    if (!url_safe_name(name)) {
      if (unsafe) unsafe->push_back(name);
      continue;
    }
    std::ifstream in(p);
    auto j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.value("ok", false)) continue;
    ModelEntry m;
    m.name = name;
    m.record = std::move(j);
    m.written = fs::last_write_time(p, ec);
    for (const char* ext : {".glb", ".stl", ".3mf", ".session.jsonl", ".png"})
      if (fs::is_regular_file(dir / (name + ext), ec)) m.files.push_back(name + ext);
    m.poster = fs::is_regular_file(dir / (name + ".png"), ec);
    models.push_back(std::move(m));
  }
  std::sort(models.begin(), models.end(), [](const ModelEntry& a, const ModelEntry& b) {
    const std::string ia = a.record.value("input", a.name), ib = b.record.value("input", b.name);
    return ia != ib ? ia < ib : a.name < b.name;
  });
  return models;
}

const ModelEntry* newest(const std::vector<ModelEntry>& models) {
  const ModelEntry* best = nullptr;
  for (const ModelEntry& m : models)
    if (!best || m.written > best->written || (m.written == best->written && m.name > best->name)) best = &m;
  return best;
}

namespace {

std::string title_of(const ModelEntry& m) {
  const std::string input = m.record.value("input", "");
  std::string t = input.empty() ? m.name : fs::path(input).filename().string();
  for (const char* ext : {".session.jsonl", ".jsonl", ".hid.txt", ".txt"})
    if (t.size() > std::strlen(ext) && t.ends_with(ext)) return t.substr(0, t.size() - std::strlen(ext));
  return t;
}

// "163.7 × 68.3 × 53.2 mm" when the record knows the drawn size.
std::string size_of(const ModelEntry& m) {
  const auto& s = m.record.value("size_mm", nlohmann::json::array());
  if (!s.is_array() || s.size() != 3 || !s[0].is_number()) return "";
  return fmt::format("{:.1f} × {:.1f} × {:.1f} mm", s[0].get<double>(), s[1].get<double>(), s[2].get<double>());
}

const char* kStyle = R"(
  body { font-family: system-ui, sans-serif; margin: 1.5em; background: #f6f5f2; color: #222; }
  main { display: grid; grid-template-columns: repeat(auto-fill, minmax(300px, 1fr)); gap: 1.2em; }
  figure { margin: 0; background: white; border-radius: 8px; box-shadow: 0 1px 4px #0002; padding: 0.6em; }
  model-viewer { width: 100%; height: 300px; background: #fbfaf8; }
  figcaption { font-size: 0.9em; line-height: 1.4; }
  a { color: #2456a6; }
)";

// Counts the <model-viewer> load and error events into the body's data attributes (the
// tests read them; a person sees the model).
const char* kCounter = R"(<script>
  for (const mv of document.querySelectorAll('model-viewer')) {
    mv.addEventListener('load', () => { document.body.dataset.loaded = Number(document.body.dataset.loaded) + 1; });
    mv.addEventListener('error', (e) => { document.body.dataset.errors = Number(document.body.dataset.errors) + 1; console.error('model-viewer error', mv.src, e.detail); });
  }
</script>)";

std::string head(const std::string& title, const std::string& script, const std::string& extra_style = "") {
  return fmt::format(R"(<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{}</title>
<script src="{}"></script>
<style>{}{}</style>
</head>
)",
                     html_escape(title), html_escape(script), kStyle, extra_style);
}

}  // namespace

std::string gallery_page(const std::vector<ModelEntry>& models, const std::string& title, const std::string& script) {
  std::string cards;
  for (const ModelEntry& m : models) {
    const std::string glb = m.name + ".glb", t = title_of(m), size = size_of(m);
    cards += fmt::format(R"(  <figure>
    <model-viewer src="{0}" alt="{1}" loading="eager" camera-controls auto-rotate shadow-intensity="0.8" exposure="1.1"{2}></model-viewer>
    <figcaption><b><a href="m/{3}">{1}</a></b><br>{4} triangles · {5}{6}<br><small>{7}</small><br><small>{8}</small><br><a href="{0}" download>download {0}</a>{9}</figcaption>
  </figure>
)",
                         html_escape(glb), html_escape(t), m.poster ? fmt::format(" poster=\"{}.png\"", m.name) : "",
                         m.name, m.record.value("triangles", 0), m.record.value("closed", false) ? "closed" : "NOT closed",
                         size.empty() ? "" : " · " + size, html_escape(m.record.value("drawing", "")),
                         html_escape(m.record.value("parameters", "")),
                         m.poster ? fmt::format(" · <a href=\"{}.png\">sketch</a>", m.name) : "");
  }
  return head(title, script) + fmt::format(R"(<body data-models="{1}" data-loaded="0" data-errors="0">
<h1>{0}</h1>
<p>{1} models made with Sketchform from drawings. Drag to turn a model, scroll to zoom; open one for its own page (on a phone: see it in your room), or download its GLB (phones, web pages, AR viewers, Blender).</p>
<main>
{2}</main>
{3}
</body>
</html>
)",
                                           html_escape(title), models.size(), cards, kCounter);
}

std::string model_page(const ModelEntry& m, const std::string& script) {
  const std::string t = title_of(m), size = size_of(m);
  std::string links;
  for (const std::string& f : m.files) {
    const char* what = f.ends_with(".glb") ? "3D model (GLB: phones, web, Blender)"
                       : f.ends_with(".stl") ? "for printing (STL)"
                       : f.ends_with(".3mf") ? "for printing (3MF, millimetres)"
                       : f.ends_with(".png") ? "the sketch and the model (PNG)"
                                             : "the drawing (session, replays in sketch-viewer)";
    links += fmt::format("  <li><a href=\"/{0}\" download>{0}</a> — {1}</li>\n", f, what);
  }
  return head(t + " · Sketchform", script, R"(
  model-viewer { width: 100%; height: 70vh; }
  .card { background: white; border-radius: 8px; box-shadow: 0 1px 4px #0002; padding: 0.8em; max-width: 60em; margin: auto; }
)") + fmt::format(R"(<body data-model="{0}" data-loaded="0" data-errors="0">
<div class="card">
<h1>{1}</h1>
<model-viewer src="/{0}.glb" alt="{1}, a model made with Sketchform" camera-controls auto-rotate ar ar-modes="webxr scene-viewer quick-look" ar-scale="fixed" shadow-intensity="0.8" exposure="1.1"{2}>
</model-viewer>
<p>{3} triangles{4}. Drag to turn it, pinch or scroll to zoom; on a phone, the button in the corner puts it in your room{5}.</p>
<ul>
{6}</ul>
<p><a href="/">all models</a></p>
</div>
{7}
</body>
</html>
)",
                    m.name, html_escape(t), m.poster ? fmt::format(" poster=\"/{}.png\"", m.name) : "",
                    m.record.value("triangles", 0), size.empty() ? "" : ", " + size,
                    size.empty() ? "" : " at the size it was drawn", links, kCounter);
}

std::string live_page(const std::string& script) {
  return head("Sketchform · the newest model", script, R"(
  body { margin: 0; background: #fbfaf8; }
  model-viewer { width: 100vw; height: 92vh; }
  p { margin: 0.4em 1em; font-size: 1.4em; }
)") + R"(<body data-model="" data-loaded="0" data-errors="0">
<model-viewer id="mv" alt="the newest model made here" camera-controls auto-rotate shadow-intensity="0.8" exposure="1.1"></model-viewer>
<p id="caption">Waiting for the first model…</p>
<script>
  // Asks for the newest model every two seconds and shows it when it changed.
  const mv = document.getElementById('mv'), caption = document.getElementById('caption');
  mv.addEventListener('load', () => { document.body.dataset.loaded = Number(document.body.dataset.loaded) + 1; });
  mv.addEventListener('error', (e) => { document.body.dataset.errors = Number(document.body.dataset.errors) + 1; });
  async function poll() {
    try {
      const r = await fetch('/latest.json', {cache: 'no-store'});
      const j = await r.json();
      if (j.name && j.name !== document.body.dataset.model) {
        document.body.dataset.model = j.name;
        mv.src = j.glb + '?t=' + j.time;
        caption.textContent = j.title;
      }
    } catch (e) { console.warn('latest.json', e); }
    setTimeout(poll, 2000);
  }
  poll();
</script>
</body>
</html>
)";
}

std::string latest_json(const std::vector<ModelEntry>& models) {
  const ModelEntry* m = newest(models);
  if (!m) return "{}";
  return nlohmann::json{{"name", m->name},
                        {"title", title_of(*m)},
                        {"page", "/m/" + m->name},
                        {"glb", "/" + m->name + ".glb"},
                        {"time", std::chrono::duration_cast<std::chrono::milliseconds>(
                                     std::chrono::file_clock::to_sys(m->written).time_since_epoch())
                                     .count()}}
      .dump();
}

}  // namespace sketch::tools
