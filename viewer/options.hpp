// sketch-viewer's options: the model's own (declared once for every front-end,
// sketch/model_cli.hpp) and the viewer's.
#pragma once

#include <string>
#include <vector>

#include "core/take_home.hpp"
#include "sketch/cli/model_options.hpp"

namespace sketch::viewer {

struct Options {
  std::string open, replay, attract, socket, render, screenshot, size = "1280x720", view = "iso", material = "clay";
  std::string save_dir = ".", layout = "model";
  std::string settings_dir;  // the tablets' settings files (the pad's bindings); empty: sketchd's default folder
  double speed = 1, idle_reset = 90;
  int soak = 0, sheet_columns = 10;
  int kiosk_soak = 0;  // tests: the kiosk's life in the real window, this many visitors
  std::vector<std::string> sheet;  // --sheet: files to put on a contact sheet
  std::string ui_map;              // tests: write the widgets' screen rectangles here (JSON)
  std::string bench_upload;        // benchmark: the GPU upload of this session's model and shading
  bool kiosk = false, wireframe = false, flat = false, no_pen = false;
  // The canvas is the paper's rectangle on screen, a canvas pixel per screen pixel (a pen
  // display's whole resolution): --native-canvas, default with --kiosk unless --canvas.
  bool native_canvas = false;
  TakeHomeSettings take_home;  // --take-home DIR --take-home-url URL: a visitor's model for their phone
  cli::ModelOptions model;
};

// The model's parameters from the command line.
ModelParams full_params(const Options& o);
// The soak's: the outline preview's grid (outline_preview, sketch/live.hpp: the thesis's
// coarser SLS = TEC = 4, §4.2.2) with the shading on, so each of its thousands of drawings
// goes through the whole pipeline quickly.
ModelParams soak_params(const Options& o);

}  // namespace sketch::viewer
