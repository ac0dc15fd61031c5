#include "core/ui.hpp"

#include "sketch/shading/canvas.hpp"

namespace sketch::viewer {

Areas layout_areas(int w, int h, Layout layout) {
  Areas a;
  const int bar = std::max(40, h / 14);
  a.toolbar = {0, 0, w, bar};
  const int body = std::max(1, h - bar);
  switch (layout) {
    case Layout::side_by_side:
      a.pad = {0, bar, w / 2, body};
      a.model = {w / 2, bar, w - w / 2, body};
      break;
    case Layout::model_only:
      a.model = {0, bar, w, body};
      break;
    case Layout::sketch_only:
      a.pad = {0, bar, w, body};
      break;
  }
  return a;
}

std::vector<Button> toolbar_buttons(const Rect& bar, bool kiosk) {
  std::vector<std::pair<Action, std::string>> items = {
      {Action::phase, "SILHOUETTE/SHADE"}, {Action::brush, "BRUSH"}, {Action::undo, "UNDO"},
      {Action::redo, "REDO"},              {Action::clear, "CLEAR"}, {Action::layout, "VIEW"},
      {Action::wireframe, "WIRE"},         {Action::material, "MATERIAL"}, {Action::reset_view, "RESET"}};
  if (!kiosk) {
    items.push_back({Action::save, "SAVE"});
    items.push_back({Action::export_model, "EXPORT"});
  }
  std::vector<Button> out;
  const int gap = 6, n = static_cast<int>(items.size());
  const int w = std::max(20, (bar.w - gap * (n + 1)) / n);
  for (int i = 0; i < n; ++i)
    out.push_back({items[i].first, items[i].second, {bar.x + gap + i * (w + gap), bar.y + 4, w, bar.h - 8}});
  return out;
}

const Button* hit(const std::vector<Button>& buttons, double x, double y) {
  for (const auto& b : buttons)
    if (b.rect.contains(x, y)) return &b;
  return nullptr;
}

double next_brush(double r) {
  if (r < kBrushMedium) return kBrushMedium;
  if (r < kBrushLarge) return kBrushLarge;
  return kBrushSmall;
}

}  // namespace sketch::viewer
