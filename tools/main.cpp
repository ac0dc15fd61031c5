// `sketch`: the command-line front of Sketchform (one file per subcommand).
#include <fmt/format.h>

#include <utility>
#include <vector>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"sketch: turn pen sessions into 3D models (Sketchform)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(SKETCH_VERSION));
  using namespace sketch::tools;
  const std::vector<Command> commands = {add_mesh(app), add_decode(app), add_sfs(app), add_listen(app), add_run(app),
                                         add_devices(app), add_batch(app), add_gallery(app), add_serve(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  CLI::App* chosen = app.get_subcommands().front();
  try {
    for (const Command& c : commands)
      if (c.app == chosen) return c.run();
  } catch (const std::exception& e) {
    std::string msg = e.what();
    for (char& c : msg)
      if (c == '\n') c = ' ';
    fmt::print(stderr, "sketch {}: {}\n", chosen->get_name(), msg);
    return 1;
  }
  return 0;
}
