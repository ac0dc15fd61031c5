// The model's options as every front-end spells them (`sketch mesh`, `sketch run`,
// `sketch batch`, the viewer): declared once, with one set of defaults — the library's
// own (ModelParams) — and one validation. For the project's programs (CLI11); not
// installed.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "sketch/model.hpp"

namespace sketch::cli {

// Text as typed; model_params() validates it.
struct ModelOptions {
  ModelParams defaults;
  std::string canvas = "1024x768";
  double irc = defaults.silhouette.irc_px, sls = defaults.inflate.sls_px, ic = defaults.inflate.ic;
  double tec = 0;  // 0: as SLS
  double thickness = defaults.inflate.thickness_px;
  std::string inflate = "auto";
  double depth = defaults.shading.apply.depth_px;
  std::string light = "0,0,1";
  int iterations = defaults.shading.sfs.iterations;
  std::string precision = "f64";
  std::string brush = "medium";
  bool no_shading = false, emboss = false, both_sides = false;
  std::string displace = "z";
  std::string inner = "raised";
  double raised = defaults.inflate.raised;
  double memory_budget_mb = 0;  // 0: 80 % of the memory available
  double adaptive = defaults.inflate.adaptive_error_px;
};

// Adds the model options to a command.
void add_model_options(CLI::App& app, ModelOptions& o);

// The parameters, or std::invalid_argument naming the option.
ModelParams model_params(const ModelOptions& o);

// The options as one line ("canvas 1024x768, IRC 10, ..."), for files that carry them
// (glTF extras).
std::string describe(const ModelOptions& o);

}  // namespace sketch::cli
