#include "core/document.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace sketch::viewer {

Sample Document::pad_sample(Vec2 p, double pressure, std::int64_t t_us) const {
  Sample s;
  s.device = kPadDevice;
  s.t_us = t_us;
  s.x = std::clamp(p.x / canvas_.width, 0.0, 1.0);
  s.y = std::clamp(p.y / canvas_.height, 0.0, 1.0);
  s.pressure = std::clamp(pressure, 0.0, 1.0);
  return s;
}

void Document::begin_stroke(Tool tool, const Sample& first) {
  if (phase_ == Phase::silhouette && tool == Tool::eraser) return;
  Stroke st;
  st.device = kPadDevice;
  st.phase = phase_;
  st.tool = tool;
  st.ended = true;
  current_ = std::move(st);
  extend_stroke(first);
}

void Document::extend_stroke(const Sample& s) {
  if (!current_) return;
  Sample& added = current_->samples.emplace_back(s);
  added.device = kPadDevice;
  added.tool = current_->tool;
}

void Document::end_stroke() {
  if (!current_) return;
  if (!current_->samples.empty()) {
    strokes_.push_back(std::move(*current_));
    redo_.clear();
    ++revision_;
  }
  current_.reset();
}

void Document::undo() {
  if (strokes_.empty()) return;
  redo_.push_back(std::move(strokes_.back()));
  strokes_.pop_back();
  ++revision_;
}

void Document::redo() {
  if (redo_.empty()) return;
  strokes_.push_back(std::move(redo_.back()));
  redo_.pop_back();
  ++revision_;
}

void Document::clear() {
  strokes_.clear();
  redo_.clear();
  current_.reset();
  phase_ = Phase::silhouette;
  ++revision_;
}

std::size_t Document::silhouette_strokes() const {
  return static_cast<std::size_t>(
      std::count_if(strokes_.begin(), strokes_.end(), [](const Stroke& s) { return s.phase == Phase::silhouette; }));
}

Session Document::to_session(bool include_current) const {
  Session s;
  DeviceInfo pad;
  pad.id = kPadDevice;
  pad.name = "sketch-viewer pad";
  pad.max_pressure = 1;
  // Its units are the canvas's pixels: a reader with another canvas keeps the drawing's
  // proportions (canvas_mapping).
  pad.x_max = canvas_.width, pad.y_max = canvas_.height;
  s.devices.push_back(pad);
  std::uint64_t seq = 0;
  auto add = [&](const Stroke& ps) {
    Stroke& st = s.strokes.emplace_back(ps);
    st.id = static_cast<int>(s.strokes.size());
    for (Sample& smp : st.samples) smp.stroke = st.id, smp.seq = ++seq;
    st.t_begin_us = st.samples.empty() ? 0 : st.samples.front().t_us;
    st.t_end_us = st.samples.empty() ? 0 : st.samples.back().t_us;
  };
  for (const auto& ps : strokes_) add(ps);
  if (include_current && current_) add(*current_);
  return s;
}

void Document::save(const std::string& path) const {
  // Beside the target, then renamed over it: a failed save leaves the old file whole.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    write_session(out, to_session());
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot replace it");
  }
}

void Document::load(const Session& session) {
  clear();
  for (const Stroke& st : session.strokes) {
    const CanvasMapping map = canvas_mapping(session.device(st.device), canvas_);
    Stroke ps;
    ps.device = kPadDevice;
    ps.phase = st.phase;
    ps.tool = st.tool;
    ps.ended = true;
    for (const Sample& s : st.samples) {
      Sample p = pad_sample(map(s.x, s.y), s.pressure, s.t_us);
      p.tool = st.tool;
      ps.samples.push_back(p);
    }
    if (!ps.samples.empty()) strokes_.push_back(std::move(ps));
  }
  ++revision_;
}

double line_width(double pressure, double brush_radius_px) {
  const double p = std::clamp(pressure, 0.0, 1.0);
  return std::max(1.0, 2.0 * brush_radius_px * (0.25 + 0.75 * p));
}

}  // namespace sketch::viewer
