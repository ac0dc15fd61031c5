// The `sketch` command's subcommands, one file each. Each adds its options to the app and
// returns what runs it (after parsing); bad input throws with a one-line reason.
#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <functional>
#include <string>

#include "proto/elapsed.hpp"

namespace sketch::tools {

struct Command {
  CLI::App* app;             // the subcommand
  std::function<int()> run;  // its work, once parsed: the exit status
};

Command add_mesh(CLI::App& app);
Command add_decode(CLI::App& app);
Command add_sfs(CLI::App& app);
Command add_listen(CLI::App& app);
Command add_run(CLI::App& app);
Command add_devices(CLI::App& app);
Command add_batch(CLI::App& app);
Command add_gallery(CLI::App& app);
Command add_serve(CLI::App& app);

// Where <model-viewer>'s bundle is: `given`, $SKETCH_MODEL_VIEWER, the installed copy, or
// the source tree's npm folder (a build tree). Throws saying how to give it.
std::string find_model_viewer(const std::string& given);

using Clock = StageClock;

}  // namespace sketch::tools
