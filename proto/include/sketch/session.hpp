// Drawing sessions: the JSON Lines record set shared by session files and the daemon's
// JSON stream (docs/session-format.md), and the recorder that turns an event stream into
// a session — the one used by `sketch run`, `sketch listen --json`, the viewer and the
// session reader itself.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sketch/errors.hpp"
#include "sketch/events.hpp"

namespace sketch {

struct Stroke {
  int device = 0;
  int id = 0;
  Phase phase = Phase::silhouette;
  Tool tool = Tool::pen;
  std::int64_t t_begin_us = 0;
  std::int64_t t_end_us = 0;
  bool ended = false;  // a stroke_end record was seen
  std::optional<StrokeEndReason> end_reason;  // when the stroke_end said why
  std::vector<Sample> samples;
};

struct Session {
  std::vector<DeviceInfo> devices;
  std::vector<Stroke> strokes;  // in the order their first record appeared
  std::vector<PadEvent> pad_events;
  std::size_t hover_samples = 0;

  const DeviceInfo* device(int id) const;
};

// Turns events into a session. Phase changes assign strokes to phases; a session without
// any gets the thesis's default when it is finished: the first stroke is the silhouette
// and every later stroke shading. A device record for an id already present replaces it.
class SessionRecorder {
 public:
  // Applies one event; returns why it does not fit the stream so far ("stroke 3 begins
  // twice", "sample for stroke 2 after its stroke_end"), in which case nothing changed.
  // A sample of a stroke that was never begun opens it. Dropped counts, DeviceRemoved
  // is noted and nothing else.
  std::optional<std::string> add(const Event& event);

  // The session so far (phases as the markers so far say).
  const Session& session() const { return session_; }
  // The finished session, with the default phases applied when there was no marker.
  Session finish();

  std::size_t open_strokes() const { return open_.size(); }
  std::size_t samples() const { return samples_; }
  std::uint64_t dropped() const { return dropped_; }  // samples this client read too slowly for
  std::uint64_t overruns() const { return overruns_; }  // times a tablet's kernel queue overflowed

 private:
  Stroke& stroke_for(int device, int id, std::int64_t t_us, Tool tool);

  Session session_;
  std::map<std::pair<int, int>, std::size_t> open_, seen_;  // (device, stroke) → index
  Phase phase_ = Phase::silhouette;
  bool any_marker_ = false;
  std::size_t samples_ = 0;
  std::uint64_t dropped_ = 0, overruns_ = 0;
};

// Reads a session. Unknown record types and unknown fields are ignored; invalid JSON, a
// sample without x/y, a value out of range or a record that does not fit the stream
// (see SessionRecorder::add) throws InputError naming the line.
Session read_session(std::istream& in, const std::string& name = "<stream>");
Session read_session_file(const std::string& path);

// One record of the format, one JSON object without a newline: the session header, and
// each event (Dropped as {"type":"dropped","count":N}, which session readers ignore).
std::string session_header_json();
std::string record_json(const Event& event);

// Writes a whole session (header, devices, then each stroke as begin, samples, end,
// with a phase marker whenever the phase changes, then the pad events).
void write_session(std::ostream& out, const Session& session);

}  // namespace sketch
