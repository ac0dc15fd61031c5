// The event vocabulary: one type per thing a tablet or sketchd says, used unchanged from
// the report parser (hid/) through the publisher and the socket (daemon/, wire), the
// session file and its recorder (session.hpp) to the viewer. docs/architecture.md walks
// the whole path.
//
// The numbers (tools, stroke-end reasons, sample flags, pad controls) are defined once,
// in the C client API (sketch/client.h); the C++ enums take their values from there.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "sketch/client.h"

namespace sketch {

enum class Tool : std::uint8_t { pen = SKETCH_TOOL_PEN, eraser = SKETCH_TOOL_ERASER };

// The two phases of the thesis (Fig. 3.2): draw the silhouette, then shade inside it.
enum class Phase : std::uint8_t { silhouette, shading };

// Why a stroke ended. Every stroke that begins ends, whatever happens to the device.
enum class StrokeEndReason : std::uint8_t {
  tip_up = SKETCH_STROKE_END_TIP_UP,
  proximity_out = SKETCH_STROKE_END_PROXIMITY_OUT,
  tool_change = SKETCH_STROKE_END_TOOL_CHANGE,
  device_lost = SKETCH_STROKE_END_DEVICE_LOST,
  end_of_input = SKETCH_STROKE_END_END_OF_INPUT,
};

// State changes a sample carries (bit mask; docs/protocol.md).
enum SampleFlag : std::uint32_t {
  kProximityIn = SKETCH_FLAG_PROXIMITY_IN,
  kProximityOut = SKETCH_FLAG_PROXIMITY_OUT,
  kTipDown = SKETCH_FLAG_TIP_DOWN,
  kTipUp = SKETCH_FLAG_TIP_UP,
  kToolChange = SKETCH_FLAG_TOOL_CHANGE,
  kButtonsChange = SKETCH_FLAG_BUTTONS_CHANGE,
  kSmoothed = SKETCH_FLAG_SMOOTHED,
  kDistance = SKETCH_FLAG_DISTANCE,
  kToolId = SKETCH_FLAG_TOOL_ID,
};

// The controls on a tablet's pad (not the pen): express keys, touch rings, touch strips
// and dials.
enum class PadControl : std::uint8_t {
  button = SKETCH_PAD_BUTTON,
  ring = SKETCH_PAD_RING,
  strip = SKETCH_PAD_STRIP,
  dial = SKETCH_PAD_DIAL,
};

// Names as the session format and the tools spell them ("tip_up", "eraser", ...), and
// back (nullopt for a name that is not one).
const char* to_string(Tool tool);
const char* to_string(Phase phase);
const char* to_string(StrokeEndReason reason);
const char* to_string(PadControl control);
std::optional<Tool> parse_tool(std::string_view name);
std::optional<Phase> parse_phase(std::string_view name);
std::optional<StrokeEndReason> parse_stroke_end_reason(std::string_view name);
std::optional<PadControl> parse_pad_control(std::string_view name);

// A tablet (or the viewer's pad): present from this event until DeviceRemoved.
struct DeviceInfo {
  int id = 0;
  std::string name;
  int vendor_id = 0, product_id = 0;
  std::optional<double> width_mm, height_mm;  // the active area, when known
  int max_pressure = 0;                       // device units of full pressure
  std::int64_t x_max = 0, y_max = 0;          // device units of the active area (0: unknown)
  std::string protocol;                       // the protocol family's parser ("huion-v2", ...)
  bool ranges_estimated = false;              // no range known: estimated from what it sent so far
  // What the tablet has, from the device table or libwacom (0: not known): the pen's
  // barrel buttons, the pad's buttons, its wheels, dials or touch rings, its touch strips.
  int pen_buttons = 0, pad_buttons = 0, pad_wheels = 0, pad_strips = 0;
  // A pen display mapped to one monitor by its settings: the output name ("DP-1"); empty
  // when not mapped. Clients put the pen onto that monitor's pixels.
  std::string monitor{};
};

struct DeviceRemoved {
  int device = 0;
};

// One pen sample, normalized: x, y in [0,1] over the active area, origin top-left, y
// down; pressure in [0,1] (0 while hovering); tilt in degrees.
struct Sample {
  int device = 0;
  std::optional<int> stroke;  // absent: a hover sample outside any stroke
  std::uint64_t seq = 0;      // stream order, assigned by whoever publishes (1, 2, ...)
  std::int64_t t_us = 0;      // CLOCK_MONOTONIC when the report was read
  double x = 0, y = 0;
  double pressure = 0;
  double tilt_x = 0, tilt_y = 0;
  std::uint32_t buttons = 0;  // bit 0 barrel, bit 1 secondary barrel, bit 2 third
  Tool tool = Tool::pen;
  std::uint32_t pressure_raw = 0;  // the device's own pressure value
  std::uint32_t flags = 0;         // SampleFlag bits
  // With kSmoothed: where the pen was before smoothing (x, y are the filter's).
  double raw_x = 0, raw_y = 0;
  // With kDistance: how far the pen hovers, in [0,1] of what the tablet senses (0 nearest).
  double distance = 0;
  // With kToolId: which pen this is (Wacom reports a serial number and a tool id; the id
  // is libwacom's stylus id, e.g. 0x802 Grip Pen, 0x80a its eraser end).
  std::uint64_t tool_serial = 0;
  std::uint32_t tool_type = 0;
};

struct StrokeBegin {
  int device = 0, stroke = 0;
  std::int64_t t_us = 0;
};

struct StrokeEnd {
  int device = 0, stroke = 0;
  std::int64_t t_us = 0;
  StrokeEndReason reason = StrokeEndReason::tip_up;
};

// The pen entered or left the tablet's proximity (samples carry the same as flags).
struct Proximity {
  int device = 0;
  std::int64_t t_us = 0;
  bool in = false;
};

// A pad control changed: a button pressed (value 1) or released (0), a ring or strip
// touched at `value` of [0, max] (−1: released), a dial turned by `value` steps.
struct PadEvent {
  int device = 0;
  std::int64_t t_us = 0;
  PadControl control = PadControl::button;
  int index = 0;  // which button, ring, strip or dial (0-based)
  std::int32_t value = 0;
  std::int32_t max = 0;
};

// The drawing moved to another phase (session files and the viewer; sketchd never sends
// it).
struct PhaseChange {
  Phase phase = Phase::silhouette;
};

// Motion samples lost before a client got them. `device` 0: this client read too slowly
// and lost `count` samples (its queue in sketchd was full). A tablet's id: the kernel's
// queue of that tablet's reports (63 reports) filled up before sketchd read it, so some of
// its reports may be lost (`count` 0: how many is not known). Never silent: the stream
// says so at once.
struct Dropped {
  std::uint64_t count = 0;
  int device = 0;
};

// What a tablet says, report by report: trivially copyable, so the parsers and the
// segmenter fill vectors of them without allocating per event.
using TabletEvent = std::variant<Sample, StrokeBegin, StrokeEnd, Proximity, PadEvent>;

// Everything the stream and a session file carry.
using Event = std::variant<DeviceInfo, DeviceRemoved, Sample, StrokeBegin, StrokeEnd, Proximity, PadEvent, PhaseChange,
                           Dropped>;

Event to_event(const TabletEvent& event);

// The device an event belongs to (0 for PhaseChange and Dropped) and its time (0 where
// the event has none).
int device_of(const Event& event);
std::int64_t time_of(const TabletEvent& event);

}  // namespace sketch
