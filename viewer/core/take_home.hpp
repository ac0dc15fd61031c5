// The kiosk's "take it home": a visitor's model saved where `sketch serve` serves it (the
// folder and the address phones reach it at are the operator's settings), and the QR code
// of the model's page for the visitor's phone.
#pragma once

#include <cstdint>
#include <ctime>
#include <string>
#include <vector>

#include "sketch/image.hpp"
#include "sketch/indexed_mesh.hpp"
#include "sketch/model.hpp"
#include "sketch/session.hpp"

namespace sketch::viewer {

struct TakeHomeSettings {
  std::string dir;           // where the models go (sketch serve DIR); empty: off
  std::string url;           // the server as phones reach it, e.g. http://192.168.1.20:8080
  double after_s = 3;        // the model is saved once the visitor has left it alone this long
  std::size_t max_bytes = 3'000'000;  // the GLB's budget (a phone on a venue's Wi-Fi)
  bool enabled() const { return !dir.empty(); }
};

// Throws std::invalid_argument when the settings cannot work: no folder or no URL, a URL
// that is not http(s)://HOST[:PORT][/PATH], a folder that cannot be made or written.
void check_take_home(const TakeHomeSettings& s);

// A visitor's model's name: "visit-20261220-041500-3" (local time, then a number that
// tells apart visitors of the same second). URL-safe.
std::string visitor_name(std::time_t when, unsigned number);

// What is saved of one visitor.
struct Keepsake {
  std::string name;
  IndexedMesh mesh;
  Image canvas;  // the ink, the GLB's texture (empty: none)
  CanvasSize canvas_size;
  Session session;
  ModelParams params;  // what the mesh was built with (a coarser one when the budget needs it)
  std::vector<std::uint8_t> poster_rgba;  // the model view as the visitor saw it
  int poster_w = 0, poster_h = 0;
  std::string drawing, parameters;
};

// Writes NAME.glb (simplified to the budget when larger), NAME.png, NAME.session.jsonl,
// then NAME.json (each under a temporary name, then renamed: the record last, so the
// server never lists half a model). Again for the same name replaces them. Returns the
// model's page: URL/m/NAME. Throws with the file and the reason.
std::string save_keepsake(const TakeHomeSettings& s, const Keepsake& k);

// A QR code (libqrencode, error correction M, 8-bit mode): size × size modules, row-major.
struct QrCode {
  int size = 0;
  std::vector<std::uint8_t> dark;  // 1: a dark module
  bool at(int x, int y) const { return dark[std::size_t(y) * std::size_t(size) + std::size_t(x)] != 0; }
};
// Throws std::invalid_argument when the text does not fit a QR code.
QrCode make_qr(const std::string& text);

}  // namespace sketch::viewer
