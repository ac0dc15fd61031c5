#include "proto/socket_path.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fmt/format.h>

namespace sketch::proto {

std::string default_socket_path() {
  const char* run = std::getenv("XDG_RUNTIME_DIR");
  if (run && *run) return std::string(run) + "/sketchd/samples.sock";
  return fmt::format("/tmp/sketchd-{}/samples.sock", ::getuid());
}

std::string json_socket_path_for(const std::string& p) {
  const std::string suffix = ".sock";
  if (p.size() > suffix.size() && p.compare(p.size() - suffix.size(), suffix.size(), suffix) == 0)
    return p.substr(0, p.size() - suffix.size()) + ".jsonl.sock";
  return p + ".jsonl";
}

}  // namespace sketch::proto
