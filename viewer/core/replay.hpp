// Plays a session back with its original timing (× speed) into a Document: strokes
// appear sample by sample as they were drawn, through the same event path as the live
// pen (core/pen_input.hpp). Plain code: time is given, not read.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "core/document.hpp"
#include "core/pen_input.hpp"

namespace sketch::viewer {

class SessionPlayer {
 public:
  SessionPlayer(const Session& session, double speed = 1.0);
  // Applies everything due at `elapsed_us` since the start (in session time / speed).
  // Returns true while there is more to play.
  bool advance(Document& doc, std::int64_t elapsed_us);
  bool done() const { return next_ == events_.size(); }
  std::int64_t duration_us() const;

 private:
  std::vector<std::pair<std::int64_t, Event>> events_;  // time relative to the first sample
  std::size_t next_ = 0;
  double speed_;
  PenInput input_;
};

}  // namespace sketch::viewer
