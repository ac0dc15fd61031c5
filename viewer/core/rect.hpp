// Screen rectangles and colours: what the layout computes and the renderer draws.
#pragma once

namespace sketch::viewer {

struct Rect {
  int x = 0, y = 0, w = 0, h = 0;  // pixels, origin top-left
  bool contains(double px, double py) const { return px >= x && py >= y && px < x + w && py < y + h; }
};

struct Color {
  float r = 0, g = 0, b = 0, a = 1;
};

}  // namespace sketch::viewer
