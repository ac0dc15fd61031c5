// Where the tests find HID recordings: the bundled copies in tests/data/traces (licences
// in tests/data/SOURCES.md) and the shared corpus at SKETCH_SHARED_TRACES. A test that
// needs the shared corpus skips with a message when it is absent — and fails instead when
// SKETCH_REQUIRE_SHARED=1 (scripts/test.sh sets it: CI always has the corpus).
#pragma once

#include <gtest/gtest.h>

#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "hid/trace.hpp"

namespace sketch::test {

inline std::filesystem::path bundled_traces() {
  return std::filesystem::path(SKETCH_SOURCE_DIR) / "tests" / "data" / "traces";
}

inline std::filesystem::path shared_traces() { return std::filesystem::path(SKETCH_SHARED_TRACES); }

// The shared recording `name` (under recordings/ or descriptors/), or a bundled copy.
inline std::filesystem::path find_trace(const std::string& name) {
  for (const auto& root : {shared_traces(), bundled_traces()})
    for (const char* sub : {"recordings", "descriptors", "pad"}) {
      auto p = root / sub / name;
      if (std::filesystem::exists(p)) return p;
    }
  return {};
}

inline bool shared_required() {
  const char* v = std::getenv("SKETCH_REQUIRE_SHARED");
  return v && std::strcmp(v, "1") == 0;
}

// Why a test cannot run without the shared corpus, for the message.
inline const char* shared_missing() {
  static const std::string m = (shared_required() ? "SKETCH_REQUIRE_SHARED=1 and the shared traces are not at "
                                                  : "shared traces not at ") +
                               shared_traces().string();
  return m.c_str();
}

// Skips the test for want of the shared corpus, or fails it where the corpus is required;
// one statement (GTEST_SKIP's own form), so it can follow an `if` and take `<<`.
#define SKETCH_SKIP_WITHOUT_SHARED()                                                                   \
  return ::testing::internal::AssertHelper(::sketch::test::shared_required()                          \
                                               ? ::testing::TestPartResult::kFatalFailure              \
                                               : ::testing::TestPartResult::kSkip,                     \
                                           __FILE__, __LINE__, ::sketch::test::shared_missing()) =     \
             ::testing::Message()

#define SKETCH_REQUIRE_TRACE(var, name)                               \
  const std::filesystem::path var = ::sketch::test::find_trace(name); \
  if (var.empty()) SKETCH_SKIP_WITHOUT_SHARED() << "recording " << (name) << " not found"

// A recording's test name: its file's stem with every character that is not a letter or a
// digit made '_' (for INSTANTIATE_TEST_SUITE_P over all_recordings() and the like).
inline std::string param_name(const ::testing::TestParamInfo<std::filesystem::path>& info) {
  std::string n = info.param.stem().string();
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

inline hid::Trace load_trace(const std::filesystem::path& p, bool allow_missing_descriptor = false) {
  hid::TraceReadOptions o;
  o.allow_missing_descriptor = allow_missing_descriptor;
  auto t = hid::read_trace_file(p.string(), o);
  if (!t) ADD_FAILURE() << p << ":" << t.error().position << ": " << t.error().reason;
  return t ? std::move(*t) : hid::Trace{};
}

// The XP-Pen Deco 01 report-7 descriptor the examples are made from (its one copy,
// tests/data/descriptors/XPPen_Deco01_report7.hid.txt).
inline std::vector<std::uint8_t> deco01_descriptor() {
  const auto t = load_trace(std::filesystem::path(SKETCH_SOURCE_DIR) / "tests" / "data" / "descriptors" /
                            "XPPen_Deco01_report7.hid.txt");
  return t.devices.empty() ? std::vector<std::uint8_t>{} : t.devices.front().descriptor;
}

// Every recording in the shared corpus plus the bundled ones (by file name, deduplicated).
inline std::vector<std::filesystem::path> all_recordings() {
  std::vector<std::filesystem::path> out;
  std::vector<std::string> seen;
  auto scan = [&](const std::filesystem::path& dir) {
    if (!std::filesystem::is_directory(dir)) return;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      const std::string n = e.path().filename().string();
      if (std::find(seen.begin(), seen.end(), n) != seen.end()) continue;
      seen.push_back(n);
      out.push_back(e.path());
    }
  };
  scan(shared_traces() / "recordings");
  scan(bundled_traces() / "recordings");
  std::sort(out.begin(), out.end());
  return out;
}

// Every capture of a pad's controls in the shared corpus (traces/pad: buttons pressed one
// by one, dials turned both ways), in name order.
inline std::vector<std::filesystem::path> all_pad_captures() {
  std::vector<std::filesystem::path> out;
  const auto dir = shared_traces() / "pad";
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".txt") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// What a recording needs besides itself: the two captures without descriptor or ids
// (their names say which tablet they are) get the protocol and ids a user would give with
// --protocol and --device. Empty for every other recording.
struct RecordingHints {
  std::string protocol;
  std::uint16_t vendor_id = 0, product_id = 0;
};
inline RecordingHints recording_hints(const std::filesystem::path& p) {
  const std::string n = p.filename().string();
  if (n.find("no_descriptor") != std::string::npos) return {"wacom-bpt", 0x056a, 0x037a};
  if (n.find("Kamvas13Gen3") != std::string::npos) return {"huion-v2", 0x256c, 0x2008};
  return {};
}

}  // namespace sketch::test
