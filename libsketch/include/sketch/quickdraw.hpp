// Quick, Draw! drawings (Google's dataset, its simplified ndjson form) as sessions, for
// the tests and the viewer's --sheet: every stroke a silhouette stroke, densified to about one
// sample per dataset unit, with synthesized timing (5 ms per sample, 120 ms between
// strokes) and pressure (0.6) — the data has neither. The device is a 320 × 240 mm tablet
// on which the drawing (0–255 units, aligned top-left) fills a centred 200 mm square.
#pragma once

#include <string>
#include <vector>

#include "sketch/session.hpp"

namespace sketch {

struct QuickDrawing {
  std::string word, country, key_id;
  bool recognized = false;
  Session session;
};

// One line of an ndjson file; throws InputError naming `file` and `line` for anything
// that is not a drawing (bad JSON, no "drawing", a stroke whose x and y lists differ).
QuickDrawing read_quickdraw(const std::string& json_line, const std::string& file = "<ndjson>", std::size_t line = 1);
// Every drawing of an ndjson file (empty lines skipped).
std::vector<QuickDrawing> read_quickdraw_file(const std::string& path);

}  // namespace sketch
