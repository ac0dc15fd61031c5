// The sketchd client for C++ programs: the same connection as sketch/client.h, with the
// events as the vocabulary's own types (sketch/events.hpp). The C API is a thin layer
// over this class.
#pragma once

#include <memory>
#include <string>

#include "sketch/client.h"
#include "sketch/events.hpp"

namespace sketch {

class Client {
 public:
  // Connects to `socket_path` (empty: the default socket), sends HELLO and waits up to
  // 5 s for WELCOME. Returns nullptr with *error set to a sketch_client_error.
  static std::unique_ptr<Client> connect(const std::string& socket_path, int* error = nullptr);
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  // The socket, for poll/epoll integration.
  int fd() const;
  // Next event: 1 with `out` filled, 0 when timeout_ms passed without one (< 0 waits
  // forever, 0 polls), or a negative sketch_client_error; after an error only the
  // destructor is valid.
  int next(Event& out, int timeout_ms);

  struct State;

 private:
  Client();
  std::unique_ptr<State> s_;
};

}  // namespace sketch
