#include "core/pen_input.hpp"

namespace sketch::viewer {

bool PenInput::apply(const Event& event, Document& doc) {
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
  pen_.t_us = s->t_us, pen_.device = s->device;
  auto map = maps_.find(s->device);
  const CanvasMapping m = map != maps_.end() ? map->second : canvas_mapping(nullptr, doc.canvas());
  const Sample p = doc.pad_sample(m(s->x, s->y), s->pressure, s->t_us);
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
