#include "core/take_home.hpp"

#include <qrencode.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <stdexcept>

#include "sketch/export.hpp"
#include "sketch/trimesh.hpp"

namespace fs = std::filesystem;

namespace sketch::viewer {

void check_take_home(const TakeHomeSettings& s) {
  if (s.dir.empty()) throw std::invalid_argument("--take-home needs a folder (the one sketch serve serves)");
  static const std::regex kWhole(R"(^https?://([A-Za-z0-9.\-]+|\[[0-9A-Fa-f:.]+\])(:[0-9]{1,5})?(/[A-Za-z0-9._~\-/]*)?$)");
  if (s.url.empty())
    throw std::invalid_argument("--take-home needs --take-home-url: the address phones reach sketch serve at, e.g. http://192.168.1.20:8080");
  if (!std::regex_match(s.url, kWhole))
    throw std::invalid_argument(fmt::format("--take-home-url \"{}\" must be http://HOST[:PORT][/PATH]", s.url));
  if (!(s.after_s >= 0.5 && s.after_s <= 600)) throw std::invalid_argument("--take-home-after must be in [0.5, 600] seconds");
  std::error_code ec;
  fs::create_directories(s.dir, ec);
  if (!fs::is_directory(s.dir) || ::access(s.dir.c_str(), W_OK) != 0)
    throw std::invalid_argument(fmt::format("--take-home {}: not a folder this user can write ({})", s.dir,
                                            ec ? ec.message() : std::strerror(errno)));
}

std::string visitor_name(std::time_t when, unsigned number) {
  std::tm tm{};
  localtime_r(&when, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  return fmt::format("visit-{}-{}", stamp, number);
}

namespace {

// `write(tmp)` then rename onto `path`: a reader sees the old file or the new, never half.
template <class Write>
void atomically(const fs::path& path, Write&& write) {
  const fs::path tmp = path.string() + ".tmp";
  write(tmp);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error(fmt::format("{}: cannot write: {}", path.string(), ec.message()));
  }
}

}  // namespace

std::string save_keepsake(const TakeHomeSettings& s, const Keepsake& k) {
  const fs::path base = fs::path(s.dir) / k.name;
  ExportOptions eo;
  eo.canvas_width = k.canvas_size.width, eo.canvas_height = k.canvas_size.height;
  if (!k.canvas.pixels.empty()) eo.canvas_texture = &k.canvas;
  eo.extras = {{"generator", "sketch-viewer (kiosk)"}, {"drawing", k.drawing}, {"parameters", k.parameters}};
  // The phone's copy: within the budget when a closed simplification fits it, else whole.
  IndexedMesh fitted;
  const IndexedMesh* mesh = &k.mesh;
  std::string note;
  try {
    fitted = fit_model_to_bytes(k.session, k.params, k.mesh, MeshFormat::glb, s.max_bytes, eo);
    mesh = &fitted;
  } catch (const MeshIOError& e) {
    note = e.what();
  }
  export_mesh(*mesh, base.string() + ".glb", eo);  // to a temporary name and renamed
  std::vector<std::string> files = {k.name + ".glb"};
  if (k.poster_w > 0 && k.poster_h > 0) {
    atomically(base.string() + ".png", [&](const fs::path& tmp) { write_png_rgba8(tmp.string(), k.poster_w, k.poster_h, k.poster_rgba); });
    files.push_back(k.name + ".png");
  }
  atomically(base.string() + ".session.jsonl", [&](const fs::path& tmp) {
    std::ofstream out(tmp);
    write_session(out, k.session);
    out.close();
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write", tmp.string()));
  });
  files.push_back(k.name + ".session.jsonl");
  const MeshReport r = analyze(*mesh);
  nlohmann::json record = {{"input", "Your drawing"}, {"ok", true}, {"triangles", r.triangles}, {"closed", r.closed_manifold()},
                           {"files", files}, {"drawing", k.drawing}, {"parameters", k.parameters},
                           {"made", std::time(nullptr)}, {"generator", "sketch-viewer (kiosk)"}};
  if (!note.empty()) record["note"] = note;
  atomically(base.string() + ".json", [&](const fs::path& tmp) {
    std::ofstream out(tmp);
    out << record.dump(1) << "\n";
    out.close();
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write", tmp.string()));
  });
  std::string url = s.url;
  while (!url.empty() && url.back() == '/') url.pop_back();
  return url + "/m/" + k.name;
}

QrCode make_qr(const std::string& text) {
  QRcode* q = QRcode_encodeString8bit(text.c_str(), 0, QR_ECLEVEL_M);
  if (!q) throw std::invalid_argument(fmt::format("cannot make a QR code of \"{}\": {}", text, std::strerror(errno)));
  QrCode c;
  c.size = q->width;
  c.dark.resize(std::size_t(q->width) * std::size_t(q->width));
  for (std::size_t i = 0; i < c.dark.size(); ++i) c.dark[i] = q->data[i] & 1;  // bit 0: dark
  QRcode_free(q);
  return c;
}

}  // namespace sketch::viewer
