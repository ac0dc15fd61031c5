#include "sketch/quickdraw.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

namespace sketch {

namespace {

constexpr double kWidthMm = 320, kHeightMm = 240, kDrawingMm = 200;
constexpr std::int64_t kSampleUs = 5000, kGapUs = 120000;

}  // namespace

QuickDrawing read_quickdraw(const std::string& text, const std::string& file, std::size_t line) {
  auto fail = [&](const std::string& why) { return InputError(file, line, why); };
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw fail("not a JSON object");
  if (!j.contains("drawing") || !j["drawing"].is_array()) throw fail("no \"drawing\" list");
  QuickDrawing d;
  d.word = j.value("word", "");
  d.country = j.value("countrycode", "");
  d.key_id = j.value("key_id", "");
  d.recognized = j.value("recognized", false);
  DeviceInfo dev;
  dev.id = 1;
  dev.name = "Quick, Draw! drawing (synthesized timing and pressure)";
  dev.width_mm = kWidthMm, dev.height_mm = kHeightMm;
  dev.max_pressure = 1000;
  d.session.devices.push_back(dev);
  const double ox = 0.5 * (kWidthMm - kDrawingMm), oy = 0.5 * (kHeightMm - kDrawingMm), mm = kDrawingMm / 255.0;
  std::int64_t t = 0;
  std::uint64_t seq = 0;
  int id = 0;
  for (const auto& s : j["drawing"]) {
    if (!s.is_array() || s.size() < 2 || !s[0].is_array() || !s[1].is_array() || s[0].size() != s[1].size() ||
        s[0].empty())
      throw fail(fmt::format("stroke {}: x and y must be lists of the same, non-zero length", id + 1));
    std::vector<std::pair<double, double>> pts;
    for (std::size_t k = 0; k < s[0].size(); ++k) {
      if (!s[0][k].is_number() || !s[1][k].is_number()) throw fail(fmt::format("stroke {}: a coordinate is not a number", id + 1));
      pts.push_back({s[0][k].get<double>(), s[1][k].get<double>()});
    }
    Stroke st;
    st.device = 1;
    st.id = ++id;
    st.phase = Phase::silhouette;
    st.t_begin_us = t;
    auto emit = [&](double x, double y) {
      Sample smp;
      smp.device = 1;
      smp.stroke = st.id;
      smp.seq = ++seq;
      smp.t_us = t;
      smp.x = std::clamp((ox + x * mm) / kWidthMm, 0.0, 1.0);
      smp.y = std::clamp((oy + y * mm) / kHeightMm, 0.0, 1.0);
      smp.pressure = 0.6;
      smp.pressure_raw = 600;
      st.samples.push_back(smp);
      t += kSampleUs;
    };
    emit(pts[0].first, pts[0].second);
    for (std::size_t k = 1; k < pts.size(); ++k) {
      const auto [x0, y0] = pts[k - 1];
      const auto [x1, y1] = pts[k];
      const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(x1 - x0, y1 - y0))));
      for (int q = 1; q <= n; ++q) emit(x0 + (x1 - x0) * q / n, y0 + (y1 - y0) * q / n);
    }
    st.t_end_us = t;
    st.ended = true;
    st.end_reason = StrokeEndReason::tip_up;
    d.session.strokes.push_back(std::move(st));
    t += kGapUs;
  }
  if (d.session.strokes.empty()) throw fail("the drawing has no strokes");
  return d;
}

std::vector<QuickDrawing> read_quickdraw_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open");
  std::vector<QuickDrawing> out;
  std::string text;
  for (std::size_t line = 1; std::getline(in, text); ++line) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    out.push_back(read_quickdraw(text, path, line));
  }
  return out;
}

}  // namespace sketch
