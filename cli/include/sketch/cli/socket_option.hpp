// The one `--socket` option of sketchd's clients (`sketch listen`, `sketch run`, the
// viewer, the bridges): where to connect, empty for sketchd's default socket.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace sketch::cli {

inline CLI::Option* add_socket_option(CLI::App& app, std::string& path) {
  return app.add_option("--socket", path, "sketchd's socket (default: $XDG_RUNTIME_DIR/sketchd/samples.sock)");
}

}  // namespace sketch::cli
