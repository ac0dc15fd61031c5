#include "hid/strokes.hpp"

#include <algorithm>
#include <cstdint>

namespace sketch::hid {

StrokeSegmenter::StrokeSegmenter(int device_id, const PenRanges& ranges, double tip_threshold)
    : device_(device_id), ranges_(ranges), tip_threshold_(tip_threshold), estimate_(!ranges.known()) {}

std::int64_t StrokeSegmenter::monotonic(std::int64_t t) {
  std::int64_t out = t + offset_;
  if (have_time_ && out < last_out_) {  // the clock went back: a restarted recording
    ++stats_.timestamp_restarts;
    offset_ = last_out_ + 1 - t;
    out = last_out_ + 1;
  }
  have_time_ = true;
  last_out_ = out;
  return out;
}

double StrokeSegmenter::norm(std::int64_t v, std::int64_t lo, std::int64_t hi) {
  if (hi <= lo) return 0;
  double x = static_cast<double>(v - lo) / static_cast<double>(hi - lo);
  if (x < 0 || x > 1) {
    ++stats_.clamped;
    x = std::clamp(x, 0.0, 1.0);
  }
  return x;
}

void StrokeSegmenter::end_stroke(std::int64_t t, StrokeEndReason why, std::vector<TabletEvent>& out) {
  if (!stroke_open_) return;
  out.emplace_back(StrokeEnd{device_, stroke_, t, why});
  stroke_open_ = false;
}

void StrokeSegmenter::leave_proximity(std::int64_t t, StrokeEndReason why, std::vector<TabletEvent>& out) {
  if (!in_range_) return;
  end_stroke(t, why, out);  // stroke_end before proximity out
  out.emplace_back(Proximity{device_, t, false});
  in_range_ = false;
}

void StrokeSegmenter::feed(const PenFrame& f, std::int64_t t_raw, std::vector<TabletEvent>& out) {
  const std::int64_t t = monotonic(t_raw);
  if (!f.in_range) return leave_proximity(t, StrokeEndReason::proximity_out, out);

  if (estimate_) {  // no range known: the extent so far, widened as it grows
    if (!f.x_scale) ranges_.x_max = std::max(ranges_.x_max, f.x);
    if (!f.y_scale) ranges_.y_max = std::max(ranges_.y_max, f.y);
    ranges_.pressure_max = std::max(ranges_.pressure_max, f.pressure);
  }
  std::uint32_t flags = 0;
  const Tool tool = f.eraser ? Tool::eraser : Tool::pen;
  if (!in_range_) {
    in_range_ = true;
    tool_ = tool;
    flags |= kProximityIn;
    out.emplace_back(Proximity{device_, t, true});
  } else if (tool != tool_) {
    end_stroke(t, StrokeEndReason::tool_change, out);
    tool_ = tool;
    flags |= kToolChange;
  }

  double pressure = norm(f.pressure, 0, ranges_.pressure_max);
  // The worn tip (libinput's automatic offset): the lowest pressure read while the pen
  // hovers is its zero, unless above 20 % (a pen already pressing).
  const bool hovering = f.has_tip_bit ? !f.tip : !stroke_open_ && pressure < tip_threshold_ + offset_p_;
  if (settings_.worn_tip_offset && hovering && pressure <= 0.2 && (!offset_known_ || pressure < offset_p_))
    offset_p_ = pressure, offset_known_ = true;
  if (settings_.worn_tip_offset && offset_p_ > 0) pressure = std::max(0.0, (pressure - offset_p_) / (1 - offset_p_));
  const bool down = f.has_tip_bit ? f.tip && (!settings_.tip_threshold || pressure >= *settings_.tip_threshold)
                                  : pressure >= settings_.tip_threshold.value_or(tip_threshold_);
  if (down && !stroke_open_) {
    ++stroke_;
    ++stats_.strokes;
    stroke_open_ = true;
    flags |= kTipDown;
    out.emplace_back(StrokeBegin{device_, stroke_, t});
  } else if (!down && stroke_open_) {
    end_stroke(t, StrokeEndReason::tip_up, out);
    flags |= kTipUp;
  }

  const std::uint32_t buttons = (f.barrel ? 1u : 0u) | (f.barrel2 ? 2u : 0u) | (f.barrel3 ? 4u : 0u);
  if (buttons != buttons_) flags |= kButtonsChange;
  buttons_ = buttons;

  Sample& s = std::get<Sample>(out.emplace_back(std::in_place_type<Sample>));
  s.flags = flags;
  s.pressure_raw = static_cast<std::uint32_t>(std::clamp<std::int64_t>(f.pressure, 0, UINT32_MAX));
  s.device = device_;
  if (stroke_open_) s.stroke = stroke_;
  s.t_us = t;
  const double x = f.x_scale ? norm(f.x, 0, f.x_scale) : norm(f.x, ranges_.x_min, ranges_.x_max);
  const double y = f.y_scale ? norm(f.y, 0, f.y_scale) : norm(f.y, ranges_.y_min, ranges_.y_max);
  const double tx = std::clamp(f.tilt_x_deg, -90.0, 90.0), ty = std::clamp(f.tilt_y_deg, -90.0, 90.0);
  const Mapped m = map_point(settings_, x, y, tx, ty);
  stats_.outside_area += m.outside;
  s.x = m.x, s.y = m.y, s.tilt_x = m.tilt_x, s.tilt_y = m.tilt_y;
  if (settings_.smoothing) {
    if (flags & kProximityIn) smooth_x_.reset(), smooth_y_.reset();  // a new approach: no history
    s.raw_x = m.x, s.raw_y = m.y;
    s.x = std::clamp(smooth_x_(m.x, t), 0.0, 1.0), s.y = std::clamp(smooth_y_(m.y, t), 0.0, 1.0);
    s.flags |= kSmoothed;
  }
  s.pressure = !stroke_open_ ? 0.0 : settings_.linear_curve() ? pressure : apply_pressure_curve(settings_.pressure_curve, pressure);
  s.buttons = buttons;
  s.tool = tool_;
  if (f.distance >= 0 && f.distance_max > 0) {
    s.distance = std::clamp(static_cast<double>(f.distance) / f.distance_max, 0.0, 1.0);
    s.flags |= kDistance;
  }
  if (f.serial || f.tool_type) s.tool_serial = f.serial, s.tool_type = f.tool_type, s.flags |= kToolId;
  ++stats_.samples;
}

void StrokeSegmenter::finish(std::int64_t t_raw, StrokeEndReason why, std::vector<TabletEvent>& out) {
  const std::int64_t t = monotonic(t_raw);
  end_stroke(t, why, out);
  leave_proximity(t, why, out);
}

}  // namespace sketch::hid

namespace sketch::hid {

void PadTracker::feed(const PadFrame& f, std::int64_t t, std::vector<TabletEvent>& out) {
  const std::size_t before = out.size();
  if (f.has_buttons) {
    const std::uint32_t changed = f.buttons ^ buttons_;
    for (int k = 0; k < 32; ++k)
      if (changed & (1u << k))
        out.push_back(PadEvent{device_, t, PadControl::button, k, (f.buttons >> k) & 1 ? 1 : 0, 1});
    buttons_ = f.buttons;
  }
  auto strip = [&](int index, std::int32_t value) {
    if (index < 0) return;
    if (strips_.size() <= std::size_t(index)) strips_.resize(std::size_t(index) + 1, -1);
    std::int32_t& last = strips_[std::size_t(index)];
    if (value != last) out.push_back(PadEvent{device_, t, f.strip_kind, index, value, f.strip_max});
    last = value;
  };
  strip(f.strip, f.strip_value);
  strip(f.strip2, f.strip2_value);
  if (f.dial >= 0 && f.dial_steps != 0) out.push_back(PadEvent{device_, t, PadControl::dial, f.dial, f.dial_steps, 0});
  if (f.dial2 >= 0 && f.dial2_steps != 0)
    out.push_back(PadEvent{device_, t, PadControl::dial, f.dial2, f.dial2_steps, 0});
  if (f.has_keys) keys(f, t, out);
  events_ += out.size() - before;
}

int PadTracker::key_direction(std::uint16_t key) {
  switch (key) {
    case 0x2e:  // '=' (zoom in, with Ctrl)
    case 0x57:  // keypad '+'
    case 0x30:  // ']' (a larger brush)
    case 0x52:  // Up
    case 0x4f:  // Right
    case 0x4b:  // Page Up
      return +1;
    case 0x2d:  // '-'
    case 0x56:  // keypad '-'
    case 0x2f:  // '['
    case 0x51:  // Down
    case 0x50:  // Left
    case 0x4e:  // Page Down
      return -1;
    default: return 0;
  }
}

// Keys pressed are buttons kKeyButtons + usage, pressed and released as the keys are; the
// modifiers that come with another key are part of its chord, not buttons of their own
// (a modifier alone is a button). A key of a direction is told at its release: a detent
// of dial 0 when it was held shorter than kDetentUs, else the button's press (at its own
// time) and release.
void PadTracker::keys(const PadFrame& f, std::int64_t t, std::vector<TabletEvent>& out) {
  const auto* begin = f.keys.data();
  const auto* end = begin + f.key_count;
  bool any_key = false;
  for (const auto* k = begin; k != end; ++k) any_key = any_key || *k < 0xe0;
  auto counts = [&](std::uint16_t key) { return !(any_key && key >= 0xe0); };  // a chord's modifiers are its own
  for (auto it = held_.begin(); it != held_.end();) {
    if (std::find(begin, end, it->key) != end && counts(it->key)) {
      ++it;
      continue;
    }
    const int button = kKeyButtons + it->key;
    if (it->told) {
      out.push_back(PadEvent{device_, t, PadControl::button, button, 0, 1});
    } else if (t - it->since < kDetentUs) {
      out.push_back(PadEvent{device_, t, PadControl::dial, 0, key_direction(it->key), 0});
    } else {
      out.push_back(PadEvent{device_, it->since, PadControl::button, button, 1, 1});
      out.push_back(PadEvent{device_, t, PadControl::button, button, 0, 1});
    }
    it = held_.erase(it);
  }
  for (const auto* k = begin; k != end; ++k) {
    if (!counts(*k)) continue;
    if (std::any_of(held_.begin(), held_.end(), [&](const Held& h) { return h.key == *k; })) continue;
    const bool told = key_direction(*k) == 0;
    held_.push_back({*k, t, told});
    if (told) out.push_back(PadEvent{device_, t, PadControl::button, kKeyButtons + *k, 1, 1});
  }
}

}  // namespace sketch::hid
