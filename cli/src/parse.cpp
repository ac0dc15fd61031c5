#include "sketch/cli/parse.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace sketch::cli {

Light parse_light(const std::string& text) {
  Light l;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  in >> l.x >> c1 >> l.y >> c2 >> l.z;
  std::string rest;
  if (!in || c1 != ',' || c2 != ',' || (in >> rest))
    throw std::invalid_argument("light must be X,Y,Z (three numbers)");
  if (!std::isfinite(l.x) || !std::isfinite(l.y) || !std::isfinite(l.z) || l.z <= 0)
    throw std::invalid_argument("light must be finite with Z > 0 (toward the viewer)");
  return l;
}

Brush parse_brush(const std::string& t) {
  if (t == "small") return {kBrushSmall};
  if (t == "medium") return {kBrushMedium};
  if (t == "large") return {kBrushLarge};
  double r = 0;
  auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), r);
  if (ec != std::errc() || ptr != t.data() + t.size() || !(r > 0) || r > 512)
    throw std::invalid_argument("brush must be small, medium, large or a radius in px (0, 512]");
  return {r};
}

CanvasSize parse_canvas_size(const std::string& text) {
  auto x = text.find_first_of("xX");
  if (x == std::string::npos) throw std::invalid_argument("canvas size must look like 1024x768");
  CanvasSize c;
  auto parse = [&](std::string_view s, int& out) {
    auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    if (ec != std::errc() || ptr != s.data() + s.size() || out < 8 || out > 16384)
      throw std::invalid_argument("canvas width and height must be integers in [8, 16384]");
  };
  std::string_view v(text);
  parse(v.substr(0, x), c.width);
  parse(v.substr(x + 1), c.height);
  return c;
}

InflateMethod parse_inflate_method(const std::string& name) {
  if (name == "auto") return InflateMethod::automatic;
  if (name == "sweep") return InflateMethod::sweep;
  if (name == "general") return InflateMethod::general;
  throw std::invalid_argument("--inflate must be auto, sweep or general");
}

Precision parse_precision(const std::string& p) {
  if (p == "f64") return Precision::f64;
  if (p == "f32") return Precision::f32;
  throw std::invalid_argument("--precision must be f32 or f64");
}

ListenAddress parse_listen(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon + 1 == text.size())
    throw std::invalid_argument("--listen \"" + text + "\" must be ADDRESS:PORT");
  ListenAddress a;
  a.host = text.substr(0, colon);
  if (a.host.size() >= 2 && a.host.front() == '[' && a.host.back() == ']') a.host = a.host.substr(1, a.host.size() - 2);
  const std::string_view port(text.data() + colon + 1, text.size() - colon - 1);
  auto [ptr, ec] = std::from_chars(port.data(), port.data() + port.size(), a.port);
  if (ec != std::errc() || ptr != port.data() + port.size() || a.port < 0 || a.port > 65535)
    throw std::invalid_argument("--listen \"" + text + "\": the port must be a number in [0, 65535]");
  return a;
}

}  // namespace sketch::cli
