// Plays a session back with its original timing (× speed) into a Document: strokes
// appear point by point as they were drawn. Plain code: time is given, not read.
#pragma once

#include <cstdint>
#include <vector>

#include "core/document.hpp"

namespace sketch::viewer {

class SessionPlayer {
 public:
  SessionPlayer(const Session& session, CanvasSize canvas, double speed = 1.0);
  // Applies everything due at `elapsed_us` since the start (in session time / speed).
  // Returns true while there is more to play.
  bool advance(Document& doc, std::int64_t elapsed_us);
  bool done() const { return next_ == events_.size(); }
  std::int64_t duration_us() const;

 private:
  struct Event {
    std::int64_t t_us;  // relative to the first sample
    enum Kind { begin, move, end } kind;
    Phase phase;
    Tool tool;
    PadPoint point;
  };
  std::vector<Event> events_;
  std::size_t next_ = 0;
  double speed_;
};

}  // namespace sketch::viewer
