#include "core/replay.hpp"

#include <algorithm>

namespace sketch::viewer {

SessionPlayer::SessionPlayer(const Session& session, CanvasSize canvas, double speed) : speed_(speed > 0 ? speed : 1) {
  std::int64_t t0 = INT64_MAX;
  for (const Stroke& st : session.strokes)
    if (!st.samples.empty()) t0 = std::min(t0, st.samples.front().t_us);
  for (const Stroke& st : session.strokes) {
    if (st.samples.empty()) continue;
    const CanvasMapping map = canvas_mapping(session.device(st.device), canvas);
    for (std::size_t i = 0; i < st.samples.size(); ++i) {
      const Sample& s = st.samples[i];
      Event e{s.t_us - t0, i == 0 ? Event::begin : Event::move, st.phase, st.tool, {map(s.x, s.y), s.pressure, s.t_us}};
      events_.push_back(e);
    }
    Event end = events_.back();
    end.kind = Event::end;
    events_.push_back(end);
  }
  // Strokes are sequential in a session; keep their order even if clocks disagree.
  std::stable_sort(events_.begin(), events_.end(), [](const Event& a, const Event& b) { return a.t_us < b.t_us; });
}

bool SessionPlayer::advance(Document& doc, std::int64_t elapsed_us) {
  const double t = static_cast<double>(elapsed_us) * speed_;
  while (next_ < events_.size() && static_cast<double>(events_[next_].t_us) <= t) {
    const Event& e = events_[next_++];
    switch (e.kind) {
      case Event::begin:
        doc.set_phase(e.phase);
        doc.begin_stroke(e.tool, e.point);
        break;
      case Event::move: doc.extend_stroke(e.point); break;
      case Event::end: doc.end_stroke(); break;
    }
  }
  return !done();
}

std::int64_t SessionPlayer::duration_us() const {
  return events_.empty() ? 0 : static_cast<std::int64_t>(static_cast<double>(events_.back().t_us) / speed_);
}

}  // namespace sketch::viewer
