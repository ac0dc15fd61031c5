#include "core/document.hpp"

#include <algorithm>
#include <fstream>
#include <stdexcept>

namespace sketch::viewer {

void Document::begin_stroke(Tool tool, PadPoint p) {
  if (phase_ == Phase::silhouette && tool == Tool::eraser) return;
  current_ = PadStroke{phase_, tool, {p}};
}

void Document::extend_stroke(PadPoint p) {
  if (current_) current_->points.push_back(p);
}

void Document::end_stroke() {
  if (!current_) return;
  if (!current_->points.empty()) {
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
      std::count_if(strokes_.begin(), strokes_.end(), [](const PadStroke& s) { return s.phase == Phase::silhouette; }));
}

Session Document::to_session(bool include_current) const {
  Session s;
  DeviceInfo pad;
  pad.id = 1;
  pad.name = "sketch-viewer pad";
  pad.max_pressure = 1;
  s.devices.push_back(pad);
  std::uint64_t seq = 0;
  int id = 0;
  auto add = [&](const PadStroke& ps) {
    Stroke st;
    st.device = 1;
    st.id = ++id;
    st.phase = ps.phase;
    st.tool = ps.tool;
    st.ended = true;
    for (const PadPoint& p : ps.points) {
      Sample smp;
      smp.device = 1;
      smp.stroke = st.id;
      smp.seq = ++seq;
      smp.t_us = p.t_us;
      smp.x = std::clamp(p.canvas.x / canvas_.width, 0.0, 1.0);
      smp.y = std::clamp(p.canvas.y / canvas_.height, 0.0, 1.0);
      smp.pressure = std::clamp(p.pressure, 0.0, 1.0);
      smp.tool = ps.tool;
      st.samples.push_back(smp);
    }
    st.t_begin_us = st.samples.empty() ? 0 : st.samples.front().t_us;
    st.t_end_us = st.samples.empty() ? 0 : st.samples.back().t_us;
    s.strokes.push_back(std::move(st));
  };
  for (const auto& ps : strokes_) add(ps);
  if (include_current && current_) add(*current_);
  return s;
}

void Document::save(const std::string& path) const {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  write_session(out, to_session());
  if (!out) throw std::runtime_error(path + ": write failed");
}

void Document::load(const Session& session) {
  clear();
  for (const Stroke& st : session.strokes) {
    const CanvasMapping map = canvas_mapping(session.device(st.device), canvas_);
    PadStroke ps{st.phase, st.tool, {}};
    for (const Sample& s : st.samples) ps.points.push_back({map(s.x, s.y), s.pressure, s.t_us});
    if (!ps.points.empty()) strokes_.push_back(std::move(ps));
  }
  ++revision_;
}

double line_width(double pressure, double brush_radius_px) {
  const double p = std::clamp(pressure, 0.0, 1.0);
  return std::max(1.0, 2.0 * brush_radius_px * (0.25 + 0.75 * p));
}

}  // namespace sketch::viewer
