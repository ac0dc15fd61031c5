// The parameters as the command lines and the viewer spell them: text → the library's
// types, one function each, all throwing std::invalid_argument with a one-line reason
// that names what was wrong.
#pragma once

#include <string>

#include "sketch/model.hpp"

namespace sketch::cli {

// "WxH", each in [8, 16384].
CanvasSize parse_canvas_size(const std::string& text);
// "X,Y,Z" with Z > 0 (toward the viewer).
Light parse_light(const std::string& text);
// "small", "medium", "large" or a radius in px (0, 512].
Brush parse_brush(const std::string& text);
// "f32" or "f64".
Precision parse_precision(const std::string& text);
// "auto", "sweep" or "general".
InflateMethod parse_inflate_method(const std::string& name);

// "ADDRESS:PORT" for a server's --listen: the address (IPv4, [IPv6] or a name; empty:
// every interface) and a port in [0, 65535] (0: any free one).
struct ListenAddress {
  std::string host;
  int port = 0;
};
ListenAddress parse_listen(const std::string& text);

}  // namespace sketch::cli
