#include "core/pen_input.hpp"

#include <algorithm>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "hid/settings.hpp"

namespace sketch::viewer {

namespace {

const std::pair<std::string_view, PadAction> kButtonActions[] = {
    {"none", PadAction::none},           {"phase", PadAction::toggle_phase},          {"undo", PadAction::undo},
    {"redo", PadAction::redo},           {"next brush", PadAction::next_brush},       {"new", PadAction::new_drawing},
    {"brush larger", PadAction::brush_larger}, {"brush smaller", PadAction::brush_smaller},
    {"zoom in", PadAction::zoom_in},     {"zoom out", PadAction::zoom_out}};

int key(int usage) { return 256 + usage; }  // a key's button number (PadTracker)

}  // namespace

PadBindings::PadBindings() {
  buttons_ = {{0, PadAction::toggle_phase}, {1, PadAction::undo}, {2, PadAction::redo}, {3, PadAction::next_brush},
              {4, PadAction::new_drawing},
              // HID keyboard usages (HUT ch. 10): z, y, [, ], =, keypad +, -, keypad -, n
              {key(0x1d), PadAction::undo}, {key(0x1c), PadAction::redo}, {key(0x2f), PadAction::brush_smaller},
              {key(0x30), PadAction::brush_larger}, {key(0x2e), PadAction::zoom_in}, {key(0x57), PadAction::zoom_in},
              {key(0x2d), PadAction::zoom_out}, {key(0x56), PadAction::zoom_out}, {key(0x11), PadAction::new_drawing}};
  turns_ = {{{PadControl::dial, 0}, Turn::brush_size}, {{PadControl::dial, 1}, Turn::zoom},
            {{PadControl::ring, 0}, Turn::brush_size}, {{PadControl::ring, 1}, Turn::zoom},
            {{PadControl::strip, 0}, Turn::zoom},       {{PadControl::strip, 1}, Turn::brush_size}};
}

PadBindings PadBindings::with(const std::map<std::string, std::string>& pad) {
  PadBindings b;
  for (const auto& [control, action] : pad) {
    const auto c = hid::pad_control(control);
    if (!c) continue;  // the settings parser refuses these; nothing to bind
    if (c->kind == hid::PadControlName::button) {
      for (const auto& [name, a] : kButtonActions)
        if (name == action) b.buttons_[c->index] = a;
    } else {
      const PadControl k = c->kind == hid::PadControlName::dial   ? PadControl::dial
                           : c->kind == hid::PadControlName::ring ? PadControl::ring
                                                                  : PadControl::strip;
      b.turns_[{k, c->index}] = action == "brush size" ? Turn::brush_size : action == "zoom" ? Turn::zoom : Turn::none;
    }
  }
  return b;
}

PadAction PadBindings::button(int index) const {
  auto it = buttons_.find(index);
  return it == buttons_.end() ? PadAction::none : it->second;
}

PadBindings::Turn PadBindings::turn(PadControl control, int index) const {
  auto it = turns_.find({control, index});
  return it == turns_.end() ? Turn::none : it->second;
}

PadAction PadBindings::step(PadControl control, int index, int direction) const {
  if (direction == 0) return PadAction::none;
  switch (turn(control, index)) {
    case Turn::brush_size: return direction > 0 ? PadAction::brush_larger : PadAction::brush_smaller;
    case Turn::zoom: return direction > 0 ? PadAction::zoom_in : PadAction::zoom_out;
    case Turn::none: return PadAction::none;
  }
  return PadAction::none;
}

std::vector<std::string> PadBindings::describe() const {
  std::vector<std::string> out;
  for (const auto& [index, a] : buttons_)
    if (a != PadAction::none) out.push_back(hid::pad_button_name(index) + ": " + viewer::describe(a));
  for (const auto& [c, t] : turns_) {
    if (t == Turn::none) continue;
    const char* kind = c.first == PadControl::dial ? "dial" : c.first == PadControl::ring ? "ring" : "strip";
    out.push_back(fmt::format("{} {}: {}", kind, c.second + 1, t == Turn::zoom ? "zoom" : "brush size"));
  }
  return out;
}

std::pair<PadBindings, std::string> load_bindings(const std::string& dir, int vendor_id, int product_id) {
  const auto file = hid::settings_file(dir, static_cast<std::uint16_t>(vendor_id), static_cast<std::uint16_t>(product_id));
  if (!file) return {PadBindings{}, "default bindings"};
  std::ifstream in(*file);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) return {PadBindings{}, *file + ": cannot be read; default bindings"};
  try {
    const hid::PenSettings s = hid::parse_settings(text.str());
    if (s.pad.empty()) return {PadBindings{}, "default bindings"};
    return {PadBindings::with(s.pad), "from " + *file};
  } catch (const std::invalid_argument& e) {
    return {PadBindings{}, fmt::format("{}: {}; default bindings", *file, e.what())};
  }
}

std::string default_settings_dir() { return hid::default_settings_dir(); }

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
    case PadAction::zoom_in: return "zoom in";
    case PadAction::zoom_out: return "zoom out";
  }
  return "nothing";
}

const PadBindings& PenInput::bindings(int device) const {
  static const PadBindings defaults;
  auto it = bindings_.find(device);
  return it == bindings_.end() ? defaults : it->second.first;
}

std::string PenInput::bindings_source(int device) const {
  auto it = bindings_.find(device);
  return it == bindings_.end() ? "default bindings" : it->second.second;
}

// A touch ring or strip turns like a dial: every eighteenth of the ring or of the strip
// the finger travels is one step (on a ring the shorter way round, so crossing its zero
// is a small step; up a strip — towards its maximum — is +1); lifting the finger forgets
// where it was.
int PenInput::touch_step(const PadEvent& e) {
  auto& last = touched_[{e.device, e.control, e.index}];
  if (e.value < 0 || e.max <= 0) {
    last.reset();
    return 0;
  }
  if (!last) {
    last = e.value;
    return 0;
  }
  const int n = e.max + 1, step = std::max(1, n / 18);
  int delta = e.value - *last;
  if (e.control == PadControl::ring) {
    delta = (delta % n + n) % n;
    if (delta > n / 2) delta -= n;
  }
  if (std::abs(delta) < step) return 0;
  last = e.value;
  return delta > 0 ? 1 : -1;
}

bool PenInput::apply(const Event& event, Document& doc) {
  if (const auto* pad = std::get_if<PadEvent>(&event)) {
    pad_seen_ = true;
    const PadBindings& b = bindings(pad->device);
    PadAction a = PadAction::none;
    switch (pad->control) {
      case PadControl::button: a = pad->value == 1 ? b.button(pad->index) : PadAction::none; break;
      case PadControl::dial: a = b.step(PadControl::dial, pad->index, pad->value > 0 ? 1 : pad->value < 0 ? -1 : 0); break;
      case PadControl::ring:
      case PadControl::strip: a = b.step(pad->control, pad->index, touch_step(*pad)); break;
    }
    if (a == PadAction::toggle_phase) doc.toggle_phase();
    if (a != PadAction::none) actions_.push_back(a);
    return a != PadAction::none;
  }
  if (const auto* d = std::get_if<DeviceInfo>(&event)) {
    if (lookup_) {  // every time: sketchd sends the record again when the settings change
      auto [b, source] = lookup_(*d);
      set_bindings(d->id, std::move(b), std::move(source));
    }
    devices_[d->id] = *d;
    return false;
  }
  if (const auto* r = std::get_if<DeviceRemoved>(&event)) {
    devices_.erase(r->device);
    if (pen_.device == r->device) pen_ = PenState{};
    bindings_.erase(r->device);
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
  // Onto the document's canvas as it is now (a kiosk's paper takes the screen's size after
  // the tablet was announced).
  const auto d = devices_.find(s->device);
  const CanvasMapping m = canvas_mapping(d != devices_.end() ? &d->second : nullptr, doc.canvas());
  std::optional<Vec2> on_screen;
  if (screen_ && d != devices_.end() && !d->second.monitor.empty()) on_screen = screen_(d->second.monitor, s->x, s->y);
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
