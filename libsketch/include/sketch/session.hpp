// Drawing sessions: the JSON Lines record set shared by session files and the
// daemon's JSON stream (docs/session-format.md).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sketch {

enum class Tool { pen, eraser };
enum class Phase { silhouette, shading };

const char* to_string(Tool tool);
const char* to_string(Phase phase);

struct DeviceInfo {
  int id = 0;
  std::string name;
  int vendor_id = 0;
  int product_id = 0;
  std::optional<double> width_mm;
  std::optional<double> height_mm;
  int max_pressure = 0;
};

// One pen sample, normalized: x, y in [0,1] over the active area, origin top-left,
// y down; pressure in [0,1]; tilt in degrees.
struct Sample {
  int device = 0;
  std::optional<int> stroke;  // absent: a hover sample outside any stroke
  std::uint64_t seq = 0;
  std::int64_t t_us = 0;
  double x = 0, y = 0;
  double pressure = 0;
  double tilt_x = 0, tilt_y = 0;
  std::uint32_t buttons = 0;
  Tool tool = Tool::pen;
};

struct Stroke {
  int device = 0;
  int id = 0;
  Phase phase = Phase::silhouette;
  Tool tool = Tool::pen;
  std::int64_t t_begin_us = 0;
  std::int64_t t_end_us = 0;
  bool ended = false;  // a stroke_end record was seen
  std::vector<Sample> samples;
};

struct Session {
  std::vector<DeviceInfo> devices;
  std::vector<Stroke> strokes;  // in the order their first record appeared
  std::size_t hover_samples = 0;

  const DeviceInfo* device(int id) const;
};

// Bad input in a file the user gave us. `line` is 1-based, 0 when not tied to a line.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, const std::string& what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

// Reads a session. Phase markers assign strokes to phases; without any marker the first
// stroke is the silhouette and all later strokes are shading. Unknown record types and
// unknown fields are ignored; invalid JSON, a sample without x/y or a value out of range
// throws InputError naming the line.
Session read_session(std::istream& in, const std::string& name = "<stream>");
Session read_session_file(const std::string& path);

// Writers for each record, one JSON object per line (no trailing newline).
std::string session_header_json();
std::string device_json(const DeviceInfo& device);
std::string stroke_begin_json(int device, int stroke, std::int64_t t_us);
std::string stroke_end_json(int device, int stroke, std::int64_t t_us);
std::string sample_json(const Sample& sample);
std::string phase_json(Phase phase);

// Writes a whole session (header, devices, then each stroke as begin, samples, end,
// with a phase marker whenever the phase changes).
void write_session(std::ostream& out, const Session& session);

}  // namespace sketch
