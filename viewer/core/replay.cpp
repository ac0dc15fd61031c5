#include "core/replay.hpp"

#include <algorithm>

namespace sketch::viewer {

SessionPlayer::SessionPlayer(const Session& session, double speed) : speed_(speed > 0 ? speed : 1) {
  std::int64_t t0 = INT64_MAX;
  for (const Stroke& st : session.strokes)
    if (!st.samples.empty()) t0 = std::min(t0, st.samples.front().t_us);
  for (const DeviceInfo& d : session.devices) events_.emplace_back(0, d);
  for (const Stroke& st : session.strokes) {
    if (st.samples.empty()) continue;
    const std::int64_t begin = st.samples.front().t_us - t0, end = st.samples.back().t_us - t0;
    events_.emplace_back(begin, PhaseChange{st.phase});
    events_.emplace_back(begin, StrokeBegin{st.device, st.id, st.samples.front().t_us});
    for (Sample s : st.samples) {
      s.tool = st.tool;
      events_.emplace_back(s.t_us - t0, s);
    }
    events_.emplace_back(end, StrokeEnd{st.device, st.id, st.samples.back().t_us, StrokeEndReason::tip_up});
  }
  // Strokes are sequential in a session; keep their order even if clocks disagree.
  std::stable_sort(events_.begin(), events_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
}

bool SessionPlayer::advance(Document& doc, std::int64_t elapsed_us) {
  const double t = static_cast<double>(elapsed_us) * speed_;
  while (next_ < events_.size() && static_cast<double>(events_[next_].first) <= t)
    input_.apply(events_[next_++].second, doc);
  return !done();
}

std::int64_t SessionPlayer::duration_us() const {
  return events_.empty() ? 0 : static_cast<std::int64_t>(static_cast<double>(events_.back().first) / speed_);
}

}  // namespace sketch::viewer
