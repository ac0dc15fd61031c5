// The pad as its firmware emulates it (hid/src/parsers/frame.cpp, the VEIKK and UC-Logic
// layouts): reports built here from descriptors written out byte by byte, each field's
// bits stated, through the decoder into PadEvents; then every capture of the shared
// corpus's traces/pad.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "hid/decode.hpp"
#include "hid/descriptor.hpp"
#include "hid/parser.hpp"
#include "support/traces.hpp"

using namespace sketch;
using namespace sketch::hid;

namespace {

using Bytes = std::vector<std::uint8_t>;

// A keyboard interface as XP-Pen's and Huion's firmware declare it: report 3, byte 1 the
// eight modifiers (bit 0 left Ctrl … bit 7 right GUI), byte 2 reserved, bytes 3–8 six key
// codes (0 none).
const Bytes kKeyboard = {
    0x05, 0x01, 0x09, 0x06, 0xa1, 0x01,  // Usage Page (Generic Desktop), Usage (Keyboard), Collection (Application)
    0x85, 0x03,                          //   Report ID (3)
    0x05, 0x07, 0x19, 0xe0, 0x29, 0xe7,  //   Usage Page (Keyboard), Usage Minimum (0xE0), Usage Maximum (0xE7)
    0x15, 0x00, 0x25, 0x01, 0x75, 0x01, 0x95, 0x08, 0x81, 0x02,  // 8 × 1 bit, Input (Data, Var): the modifiers
    0x95, 0x01, 0x75, 0x08, 0x81, 0x01,  //   1 × 8 bits, Input (Constant): reserved
    0x95, 0x06, 0x75, 0x08, 0x15, 0x00, 0x26, 0xff, 0x00,  // 6 × 8 bits, 0–255
    0x19, 0x00, 0x2a, 0xff, 0x00, 0x81, 0x00,              //   Usages 0–255, Input (Data, Array): the keys
    0xc0};

// A button interface with a wheel and horizontal pan (a tablet's mouse mode; 10moons):
// report 4, byte 1 buttons 1–8 (bit 0 button 1), byte 2 the wheel, byte 3 AC Pan, both
// signed.
const Bytes kButtonsWheel = {
    0x05, 0x01, 0x09, 0x02, 0xa1, 0x01, 0x85, 0x04,            // Mouse, Report ID (4)
    0x05, 0x09, 0x19, 0x01, 0x29, 0x08, 0x15, 0x00, 0x25, 0x01,  // Buttons 1–8
    0x75, 0x01, 0x95, 0x08, 0x81, 0x02,                        //   8 × 1 bit, Input (Data, Var)
    0x05, 0x01, 0x09, 0x38, 0x15, 0x81, 0x25, 0x7f, 0x75, 0x08, 0x95, 0x01, 0x81, 0x06,  // Wheel, −127…127, Rel
    0x05, 0x0c, 0x0a, 0x38, 0x02, 0x81, 0x06,                  // Consumer AC Pan, Input (Data, Var, Rel)
    0xc0};

// A bare button bitmap, 32 buttons in bytes 1–4 (UGTizer's report 6).
const Bytes kButtons32 = {0x05, 0x0c, 0x09, 0x01, 0xa1, 0x01, 0x85, 0x06,             // Consumer Control, Report ID (6)
                          0x05, 0x09, 0x19, 0x01, 0x29, 0x20, 0x15, 0x00, 0x25, 0x01,  // Buttons 1–32
                          0x95, 0x20, 0x75, 0x01, 0x81, 0x02, 0xc0};

TraceDevice device(const Bytes& descriptor, std::uint16_t vid, std::uint16_t pid) {
  TraceDevice d;
  d.vendor_id = vid, d.product_id = pid;
  if (!descriptor.empty()) d.descriptor = descriptor, d.has_descriptor = true;
  return d;
}

// Decodes `reports` (each at its time, µs) and gives the pad events.
std::vector<PadEvent> decode_pad(TraceDevice d, const std::vector<std::pair<std::int64_t, Bytes>>& reports,
                                 DeviceSummary* summary = nullptr) {
  for (const auto& [t, r] : reports) d.add_event(t, r);
  Trace t;
  t.devices.push_back(d);
  const Decoded dec = decode_trace(t);
  EXPECT_TRUE(dec.devices.at(0).error.empty()) << dec.devices.at(0).error;
  if (summary) *summary = dec.devices.at(0);
  std::vector<PadEvent> out;
  for (const auto& e : dec.events)
    if (const auto* p = std::get_if<PadEvent>(&e)) out.push_back(*p);
  return out;
}

std::string str(const PadEvent& e) {
  return std::string(to_string(e.control)) + " " + std::to_string(e.index) + " " + std::to_string(e.value);
}

std::vector<std::string> strs(const std::vector<PadEvent>& v) {
  std::vector<std::string> out;
  for (const auto& e : v) out.push_back(str(e));
  return out;
}

}  // namespace

// A key is button 256 + its usage; the modifiers held with it are its chord, a modifier
// alone a button of its own. XP-Pen's Deco 03 sends Ctrl+S (modifiers 0x01, key 0x16) and
// Ctrl+Alt+Z (0x05, 0x1d); 10moons an Alt alone (0x04: usage 0xE2).
TEST(FrameKeys, ChordsAreButtonsByTheirKey) {
  const auto ev = decode_pad(device(kKeyboard, 0x28bd, 0x0096),
                             {{0, {0x03, 0x01, 0x00, 0x16, 0, 0, 0, 0, 0}},
                              {200'000, {0x03, 0x00, 0x00, 0x00, 0, 0, 0, 0, 0}},
                              {400'000, {0x03, 0x05, 0x00, 0x1d, 0, 0, 0, 0, 0}},
                              {600'000, {0x03, 0x00, 0x00, 0x00, 0, 0, 0, 0, 0}},
                              {800'000, {0x03, 0x04, 0x00, 0x00, 0, 0, 0, 0, 0}},
                              {900'000, {0x03, 0x00, 0x00, 0x00, 0, 0, 0, 0, 0}}});
  const std::vector<std::string> want = {"button 278 1", "button 278 0",   // 256 + 0x16 ('s')
                                         "button 285 1", "button 285 0",   // 256 + 0x1d ('z')
                                         "button 482 1", "button 482 0"};  // 256 + 0xe2 (left Alt)
  EXPECT_EQ(strs(ev), want);
}

// The dial as keys: Ctrl+'=' and Ctrl+'−' released within 30 ms are detents (+1, −1);
// held longer, the same key is a button (told at its release, its press at its own time).
TEST(FrameKeys, ShortDirectionalKeysAreDetents) {
  const auto ev = decode_pad(device(kKeyboard, 0x28bd, 0x0096),
                             {{0, {0x03, 0x01, 0x00, 0x2e, 0, 0, 0, 0, 0}},  // Ctrl + '='
                              {2'000, {0x03, 0x00, 0x00, 0x00, 0, 0, 0, 0, 0}},
                              {100'000, {0x03, 0x01, 0x00, 0x2d, 0, 0, 0, 0, 0}},  // Ctrl + '-'
                              {102'000, {0x03, 0x00, 0x00, 0x00, 0, 0, 0, 0, 0}},
                              {200'000, {0x03, 0x01, 0x00, 0x57, 0, 0, 0, 0, 0}},  // Ctrl + keypad '+', held
                              {450'000, {0x03, 0x00, 0x00, 0x00, 0, 0, 0, 0, 0}}});
  ASSERT_EQ(ev.size(), 4u) << ::testing::PrintToString(strs(ev));
  EXPECT_EQ(str(ev[0]), "dial 0 1");
  EXPECT_EQ(str(ev[1]), "dial 0 -1");
  EXPECT_EQ(str(ev[2]), "button 343 1");  // 256 + 0x57
  EXPECT_EQ(ev[2].t_us, 200'000);
  EXPECT_EQ(str(ev[3]), "button 343 0");
  EXPECT_EQ(ev[3].t_us, 450'000);
}

TEST(FrameKeys, ButtonsWheelAndPan) {
  const auto ev = decode_pad(device(kButtonsWheel, 0x08f2, 0x6811),
                             {{0, {0x04, 0x02, 0x00, 0x00}},     // button 2 down
                              {100, {0x04, 0x00, 0x00, 0x00}},   // up
                              {200, {0x04, 0x00, 0x01, 0x00}},   // the wheel one detent
                              {300, {0x04, 0x00, 0xff, 0x00}},   // and back (−1)
                              {400, {0x04, 0x00, 0x00, 0x02}}}); // pan +2
  const std::vector<std::string> want = {"button 1 1", "button 1 0", "dial 0 1", "dial 0 -1", "dial 1 2"};
  EXPECT_EQ(strs(ev), want);
}

// UGTizer's roller: buttons 31 and 32 (bits 6 and 7 of byte 4) turn through the Gray code
// 00 → 01 → 11 → 10 → 00 one way and back the other; each cycle back at rest is a detent.
// The device table names the two bits (pad_encoder_buttons); the other buttons stay buttons.
TEST(FrameKeys, RollerFromTwoButtonBits) {
  auto r = [](std::uint8_t b1, std::uint8_t b4) { return Bytes{0x06, b1, 0x00, 0x00, b4}; };
  const auto ev = decode_pad(device(kButtons32, 0x2179, 0x0053),
                             {{0, r(0x01, 0x00)},      // button 1
                              {10, r(0x00, 0x00)},
                              {20, r(0x00, 0x40)},     // one way: 01
                              {30, r(0x00, 0xc0)},     // 11
                              {40, r(0x00, 0x80)},     // 10
                              {50, r(0x00, 0x00)},     // 00: a detent
                              {60, r(0x00, 0x80)},     // the other way: 10
                              {70, r(0x00, 0xc0)},     // 11
                              {80, r(0x00, 0x40)},     // 01
                              {90, r(0x00, 0x00)}});   // 00: a detent back
  const std::vector<std::string> want = {"button 0 1", "button 0 0", "dial 0 1", "dial 0 -1"};
  EXPECT_EQ(strs(ev), want);
}

// VEIKK (OpenTabletDriver's VeikkAuxReport, VeikkGestureTouchpadReport): 0x42 keys, byte
// 3 bit 0 down and byte 4 which; 0x43 a swipe, byte 2 bit 0 while it lasts and byte 3 bit
// 0 up, 1 down, 2 left, 3 right — a step of dial 0 (up +1) or 1 (right +1) as it begins.
TEST(FrameKeys, VeikkKeysAndSwipes) {
  TraceDevice d;
  d.vendor_id = 0x2feb, d.product_id = 0x0002;  // VEIKK A30: no descriptor, the table's layout
  const auto ev = decode_pad(d, {{0, {0x09, 0x42, 0x01, 0x01, 0x04, 0, 0, 0, 0}},
                                 {10, {0x09, 0x42, 0x01, 0x00, 0x04, 0, 0, 0, 0}},
                                 {20, {0x09, 0x43, 0x01, 0x01, 0x00, 0, 0, 0, 0}},  // up
                                 {30, {0x09, 0x43, 0x00, 0x01, 0x00, 0, 0, 0, 0}},
                                 {40, {0x09, 0x43, 0x01, 0x04, 0x00, 0, 0, 0, 0}},  // left
                                 {50, {0x09, 0x43, 0x01, 0x04, 0x00, 0, 0, 0, 0}},  // (still the same swipe)
                                 {60, {0x09, 0x43, 0x00, 0x04, 0x00, 0, 0, 0, 0}}});
  const std::vector<std::string> want = {"button 2 1", "button 2 0", "dial 0 1", "dial 1 -1"};
  EXPECT_EQ(strs(ev), want);
}

// UC-Logic's report 5 (TWHA60, WP1700U) comes on an interface whose firmware gives no
// usable descriptor: read by the one the device table holds for it (the layout of
// hid-uclogic's replacement: byte 1 constant, then F1–F12 and F13–F24, one bit each from
// bit 0 of byte 2). F17 is byte 4 bit 0; F2 byte 2 bit 1.
TEST(FrameKeys, UcLogicReportFiveByTheTablesDescriptor) {
  TraceDevice d;
  d.vendor_id = 0x5543, d.product_id = 0x0781;
  DeviceSummary sum;
  const auto ev = decode_pad(d,
                             {{0, {0x05, 0x00, 0x00, 0x00, 0x01, 0x00}},
                              {100, {0x05, 0x00, 0x00, 0x00, 0x00, 0x00}},
                              {200, {0x05, 0x00, 0x02, 0x00, 0x00, 0x00}},
                              {300, {0x05, 0x00, 0x00, 0x00, 0x00, 0x00}},
                              {400, {0x05, 0x00}}},  // too short for its descriptor
                             &sum);
  const std::vector<std::string> want = {"button 364 1", "button 364 0",   // 256 + 0x68 (F13) + 4
                                         "button 315 1", "button 315 0"};  // 256 + 0x3a (F1) + 1
  EXPECT_EQ(strs(ev), want);
  EXPECT_EQ(sum.malformed_reports, 1u);
  EXPECT_EQ(sum.not_parsed.count("pad report shorter than its descriptor says"), 1u);
}

// Every capture of traces/pad decodes its controls: every device decodes (none refused),
// pad events come, no report is taken for a pen sample; a frame_buttons capture shows at
// least the buttons its header's spec line names, a frame_dials capture turns both ways.
class EveryPadCapture : public ::testing::TestWithParam<std::filesystem::path> {};

TEST_P(EveryPadCapture, DecodesItsControls) {
  const auto& path = GetParam();
  hid::TraceReadOptions ro;
  ro.allow_missing_descriptor = true;
  const auto trace = hid::read_trace_file(path.string(), ro);
  ASSERT_TRUE(trace) << trace.error().reason;
  const Decoded d = decode_trace(*trace);
  std::size_t pad_reports = 0, samples = 0;
  for (const auto& dev : d.devices) {
    EXPECT_TRUE(dev.error.empty()) << dev.info.name << ": " << dev.error;
    pad_reports += dev.pad_reports, samples += dev.stats.samples;
    EXPECT_EQ(dev.malformed_reports, 0u) << summary_text(d);
  }
  EXPECT_EQ(samples, 0u) << summary_text(d);
  EXPECT_GT(pad_reports, 0u) << summary_text(d);
  std::set<int> buttons;
  int up = 0, down = 0;
  for (const auto& e : d.events) {
    const auto* p = std::get_if<PadEvent>(&e);
    if (!p) continue;
    if (p->control == PadControl::button && p->value == 1) buttons.insert(p->index);
    if (p->control == PadControl::dial) (p->value > 0 ? up : down) += 1;
  }
  // "index.md specs: ...; frame_controls=6 buttons, one wheel; ..."
  std::string header;
  for (std::ifstream in(path); std::getline(in, header);)
    if (header.find("frame_controls=") != std::string::npos) break;
  std::smatch m;
  const std::string name = path.filename().string();
  if (name.find("frame_buttons") != std::string::npos) {
    if (std::regex_search(header, m, std::regex(R"(frame_controls=(\d+) buttons)"))) {
      EXPECT_GE(buttons.size(), std::stoul(m[1])) << summary_text(d);
    } else {
      EXPECT_FALSE(buttons.empty()) << summary_text(d);
    }
  }
  if (name.find("frame_dials") != std::string::npos) {
    EXPECT_GT(up, 0);
    EXPECT_GT(down, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Shared, EveryPadCapture, ::testing::ValuesIn(test::all_pad_captures()),
                         test::param_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(EveryPadCapture);

// ---- the pen the table describes (Quirks::pen_descriptor)

namespace {

std::vector<Sample> decode_samples(const Trace& t) {
  std::vector<Sample> out;
  for (const auto& e : decode_trace(t).events)
    if (const auto* s = std::get_if<Sample>(&e)) out.push_back(*s);
  return out;
}

}  // namespace

// The ViewSonic PD1011 hides its pen behind vendor usages (report 2 an array of nine
// opaque bytes, as its own descriptor declares it); the kernel's hid-viewsonic substitutes
// a descriptor, and so does the table: X bytes 1-2 of 43392, Y 3-4 of 27120, byte 5 bit 1
// In Range and bit 2 Tip Switch, pressure bytes 6-7 from 5 to 2047.
TEST(TablePen, ViewSonicPd1011ByTheKernelsDescriptor) {
  const Bytes hidden = {0x05, 0x0d, 0x09, 0x01, 0xa1, 0x01,  // Digitizer, Application
                        0x85, 0x02, 0x09, 0x20, 0xa1, 0x00,  // Report ID 2, Stylus, Physical
                        0x09, 0x00, 0x15, 0x00, 0x26, 0xff, 0x00, 0x75, 0x08, 0x95, 0x09, 0x81, 0x02,  // 9 opaque bytes
                        0xc0, 0xc0};
  TraceDevice d;
  d.vendor_id = 0x0543, d.product_id = 0xe621, d.descriptor = hidden, d.has_descriptor = true;
  std::string why;
  const InterfaceVerdict v = pen_interface(d, match_device(0x0543, 0xe621, d).entry);
  EXPECT_TRUE(v.pen) << v.why;
  EXPECT_NE(v.why.find("report 2"), std::string::npos) << v.why;
  auto report = [](int x, int y, bool range, bool tip, int p) {
    return Bytes{0x02, std::uint8_t(x), std::uint8_t(x >> 8), std::uint8_t(y), std::uint8_t(y >> 8),
                 std::uint8_t((range ? 0x02 : 0) | (tip ? 0x04 : 0)), std::uint8_t(p), std::uint8_t(p >> 8), 0, 0};
  };
  d.add_event(0, report(21696, 13560, true, false, 5));
  d.add_event(4000, report(21696, 13560, true, true, 1026));
  d.add_event(8000, report(43392, 27120, true, true, 2047));
  d.add_event(12000, report(43392, 27120, false, false, 5));
  Trace t;
  t.devices.push_back(d);
  const auto s = decode_samples(t);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[0].x, 0.5);
  EXPECT_DOUBLE_EQ(s[0].y, 0.5);
  EXPECT_FALSE(s[0].stroke);
  EXPECT_TRUE(s[1].stroke);
  // Pressure of 2047, with the worn-tip offset taking the 5 read while hovering as zero
  // (libinput's, on by default): (1026 − 5) / (2047 − 5).
  EXPECT_NEAR(s[1].pressure, (1026.0 - 5) / (2047.0 - 5), 1e-12);
  EXPECT_DOUBLE_EQ(s[2].x, 1.0);
  EXPECT_DOUBLE_EQ(s[2].y, 1.0);
}

// A capture of the Huion K26's pen reports (report 7) that came with another interface's
// descriptor — here a mouse's, which declares report 1 only — decodes as the same capture
// with the pen's own descriptor does: the pen's reports are read by what they are.
TEST(TablePen, SharedIdPenReadByWhatItSendsWhateverDescriptorCameWithIt) {
  SKETCH_REQUIRE_TRACE(path, "Huion_K26__dumps_pen_coords_1.hid.txt");
  const Trace original = test::load_trace(path);
  ASSERT_EQ(original.devices.size(), 1u);
  Trace other = original;
  other.devices[0].descriptor = {0x05, 0x01, 0x09, 0x02, 0xa1, 0x01, 0x85, 0x01, 0x09, 0x01, 0xa1, 0x00,  // Mouse, report 1
                                 0x05, 0x09, 0x19, 0x01, 0x29, 0x03, 0x15, 0x00, 0x25, 0x01, 0x75, 0x01, 0x95, 0x03,
                                 0x81, 0x02, 0x95, 0x05, 0x81, 0x03,  // buttons 1-3, padding
                                 0x05, 0x01, 0x09, 0x30, 0x09, 0x31, 0x09, 0x38, 0x15, 0x81, 0x25, 0x7f, 0x75, 0x08,
                                 0x95, 0x03, 0x81, 0x06,  // X, Y, Wheel: relative bytes
                                 0xc0, 0xc0};
  const auto want = decode_samples(original), got = decode_samples(other);
  ASSERT_GT(want.size(), 4000u);
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    ASSERT_DOUBLE_EQ(got[i].x, want[i].x) << i;
    ASSERT_DOUBLE_EQ(got[i].y, want[i].y) << i;
    ASSERT_DOUBLE_EQ(got[i].pressure, want[i].pressure) << i;
    ASSERT_EQ(got[i].stroke.has_value(), want[i].stroke.has_value()) << i;
  }
}
