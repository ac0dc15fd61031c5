// Where sketchd listens: one definition for the daemon and its clients.
#pragma once

#include <string>

namespace sketch::proto {

// $XDG_RUNTIME_DIR/sketchd/samples.sock, or /tmp/sketchd-UID/samples.sock when
// XDG_RUNTIME_DIR is unset.
std::string default_socket_path();
// The JSON Lines socket beside a binary one: samples.sock → samples.jsonl.sock.
std::string json_socket_path_for(const std::string& socket_path);

}  // namespace sketch::proto
