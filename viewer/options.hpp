// sketch-viewer's options: the model's own (declared once for every front-end,
// sketch/model_cli.hpp) and the viewer's.
#pragma once

#include <string>
#include <vector>

#include "sketch/cli/model_options.hpp"

namespace sketch::viewer {

struct Options {
  std::string open, replay, attract, socket, render, screenshot, size = "1280x720", view = "iso", material = "clay";
  std::string save_dir = ".", layout = "model";
  double speed = 1, idle_reset = 90;
  int soak = 0, sheet_columns = 10;
  int kiosk_soak = 0;  // tests: the kiosk's life in the real window, this many visitors
  std::vector<std::string> sheet;  // --sheet: files to put on a contact sheet
  std::string ui_map;              // tests: write the widgets' screen rectangles here (JSON)
  std::string bench_upload;        // benchmark: the GPU upload of this session's model and shading
  bool kiosk = false, wireframe = false, flat = false, no_pen = false;
  cli::ModelOptions model;
};

// The full model, and the live preview while the pen moves (the thesis's coarser SLS =
// TEC = 4, §4.2.2).
ModelParams full_params(const Options& o);
ModelParams preview_params(const Options& o);

}  // namespace sketch::viewer
