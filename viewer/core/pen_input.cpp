#include "core/pen_input.hpp"

#include <algorithm>
#include <cstdlib>

namespace sketch::viewer {

PadAction pad_action(const PadEvent& e) {
  switch (e.control) {
    case PadControl::button:
      if (e.value != 1) return PadAction::none;  // on press; the release does nothing
      switch (e.index) {
        case 0: return PadAction::toggle_phase;
        case 1: return PadAction::undo;
        case 2: return PadAction::redo;
        case 3: return PadAction::next_brush;
        case 4: return PadAction::new_drawing;
        default: return PadAction::none;
      }
    case PadControl::dial: return e.value > 0 ? PadAction::brush_larger : e.value < 0 ? PadAction::brush_smaller : PadAction::none;
    case PadControl::ring:
    case PadControl::strip: return PadAction::none;
  }
  return PadAction::none;
}

const char* describe(PadAction a) {
  switch (a) {
    case PadAction::none: return "nothing";
    case PadAction::toggle_phase: return "outline \u21c4 shade";
    case PadAction::undo: return "undo";
    case PadAction::redo: return "redo";
    case PadAction::next_brush: return "next brush size";
    case PadAction::new_drawing: return "new drawing";
    case PadAction::brush_larger: return "larger brush";
    case PadAction::brush_smaller: return "smaller brush";
  }
  return "nothing";
}

// A touch ring turns the brush size like a dial: every eighteenth of a turn the finger
// travels (the shorter way round, so crossing the ring's zero is a small step) is one
// step; lifting the finger forgets where it was.
PadAction PenInput::ring_action(const PadEvent& e) {
  auto& last = rings_[{e.device, e.index}];
  if (e.value < 0 || e.max <= 0) {
    last.reset();
    return PadAction::none;
  }
  if (!last) {
    last = e.value;
    return PadAction::none;
  }
  const int n = e.max + 1, step = std::max(1, n / 18);
  int delta = ((e.value - *last) % n + n) % n;
  if (delta > n / 2) delta -= n;
  if (std::abs(delta) < step) return PadAction::none;
  last = e.value;
  return delta > 0 ? PadAction::brush_larger : PadAction::brush_smaller;
}

bool PenInput::apply(const Event& event, Document& doc) {
  if (const auto* pad = std::get_if<PadEvent>(&event)) {
    pad_seen_ = true;
    PadAction a = pad_action(*pad);
    if (pad->control == PadControl::ring) a = ring_action(*pad);
    if (a == PadAction::toggle_phase) doc.toggle_phase();
    if (a != PadAction::none) actions_.push_back(a);
    return a != PadAction::none;
  }
  if (const auto* d = std::get_if<DeviceInfo>(&event)) {
    maps_[d->id] = canvas_mapping(d, doc.canvas());
    devices_[d->id] = *d;
    return false;
  }
  if (const auto* r = std::get_if<DeviceRemoved>(&event)) {
    devices_.erase(r->device);
    maps_.erase(r->device);
    if (pen_.device == r->device) pen_ = PenState{};
    return false;
  }
  if (const auto* px = std::get_if<Proximity>(&event)) {
    pen_.in_proximity = px->in, pen_.device = px->device;
    if (!px->in) pen_.tip = false, pen_.pressure = 0;
    return false;
  }
  if (const auto* p = std::get_if<PhaseChange>(&event)) {
    doc.set_phase(p->phase);
    return false;
  }
  if (std::holds_alternative<StrokeBegin>(event)) {
    new_stroke_ = true;
    return true;
  }
  if (std::holds_alternative<StrokeEnd>(event)) {
    doc.end_stroke();
    return true;
  }
  const auto* s = std::get_if<Sample>(&event);
  if (!s) return false;
  pen_.in_proximity = true, pen_.tip = s->stroke.has_value(), pen_.pressure = s->pressure;
  pen_.tilt_x = s->tilt_x, pen_.tilt_y = s->tilt_y, pen_.buttons = s->buttons, pen_.tool = s->tool;
  pen_.distance = (s->flags & kDistance) ? s->distance : -1;
  if (s->flags & kToolId) pen_.tool_serial = s->tool_serial, pen_.tool_type = s->tool_type;
  pen_.t_us = s->t_us, pen_.device = s->device;
  auto map = maps_.find(s->device);
  const CanvasMapping m = map != maps_.end() ? map->second : canvas_mapping(nullptr, doc.canvas());
  std::optional<Vec2> on_screen;
  if (screen_)
    if (auto d = devices_.find(s->device); d != devices_.end() && !d->second.monitor.empty())
      on_screen = screen_(d->second.monitor, s->x, s->y);
  const Sample p = doc.pad_sample(on_screen ? *on_screen : m(s->x, s->y), s->pressure, s->t_us);
  const bool barrel = s->buttons & 1;
  if (barrel && !barrel_ && !s->stroke) doc.toggle_phase();
  barrel_ = barrel;
  if (s->stroke && new_stroke_) {
    doc.begin_stroke(s->tool, p);
    new_stroke_ = false;
  } else if (s->stroke) {
    doc.extend_stroke(p);
  }
  return true;
}

}  // namespace sketch::viewer
