// The live path of sketchd against real hidraw nodes: Debian's kernel booted in QEMU,
// virtual tablets made with /dev/uhid from recorded traces (tests/live/uhid_replay.cpp),
// the scenario in tests/live/guest-init.sh. Checks enumeration and --list, reading the
// descriptor from sysfs, the samples of a device present at start (equal to `sketch
// decode` of the same trace, timestamps taken at read), hotplug, an unplug mid-stroke
// (the stroke ends as "device lost", the device is reported removed, the daemon goes on),
// the device table's vendor init (XP-Pen output report, Wacom feature report), --record
// (the reports byte for byte), --list without permission, and SIGTERM.
//
// Needs qemu-system-x86_64, a static busybox and the guest kernel (scripts/guest-kernel.sh);
// skipped without them unless SKETCH_REQUIRE_LIVE=1 (scripts/test.sh sets it), then failed.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>

#include "hid/decode.hpp"
#include "hid/strokes.hpp"
#include "hid/trace.hpp"
#include "support/process.hpp"
#include "support/traces.hpp"

using namespace sketch;
namespace fs = std::filesystem;

namespace {

const std::string kAlmond = std::string(SKETCH_SOURCE_DIR) + "/examples/almond.hid.txt";
const std::string kPenPartner =
    (test::bundled_traces() / "recordings" / "Wacom_PenPartner__hidrecord.hid.txt").string();

std::string kernel_dir() {
  const char* e = std::getenv("SKETCH_GUEST_KERNEL");
  return e && *e ? e : "/var/cache/sketchform/guest-kernel";
}

// What is missing to run the guest, or empty.
std::string missing_tools() {
  if (std::system("command -v qemu-system-x86_64 >/dev/null 2>&1") != 0)
    return "qemu-system-x86_64 (qemu-system-x86)";
  if (std::system("command -v busybox >/dev/null 2>&1") != 0) return "busybox (busybox-static)";
  if (!fs::exists(kernel_dir() + "/vmlinuz")) return "the guest kernel (scripts/guest-kernel.sh)";
  return {};
}

struct LiveSample {
  int device = 0;
  bool in_stroke = false;
  std::int64_t t_us = 0;
  double x = 0, y = 0, pressure = 0;
};

std::vector<LiveSample> json_samples(const std::string& jsonl) {
  std::vector<LiveSample> out;
  std::istringstream in(jsonl);
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || j.value("type", "") != "sample") continue;
    out.push_back({j["device"].get<int>(), !j["stroke"].is_null(), j["t_us"].get<std::int64_t>(),
                   j["x"].get<double>(), j["y"].get<double>(), j["pressure"].get<double>()});
  }
  return out;
}

// One device's live samples against the offline decode of what it sent: the same values,
// in order, with timestamps that never go back.
void expect_same_samples(const std::vector<LiveSample>& got, const std::vector<Sample>& want,
                         const std::string& context) {
  ASSERT_EQ(got.size(), want.size()) << context;
  for (std::size_t i = 0; i < want.size(); ++i) {
    ASSERT_DOUBLE_EQ(got[i].x, want[i].x) << i;
    ASSERT_DOUBLE_EQ(got[i].y, want[i].y) << i;
    ASSERT_DOUBLE_EQ(got[i].pressure, want[i].pressure) << i;
    ASSERT_EQ(got[i].in_stroke, want[i].stroke.has_value()) << i;
    if (i) {
      ASSERT_GE(got[i].t_us, got[i - 1].t_us) << i;
    }
  }
}

// A device's pad events (control, index, value) from sketchd's JSON stream.
using PadTuple = std::tuple<std::string, int, int>;
std::map<int, std::vector<PadTuple>> json_pads(const std::string& jsonl) {
  std::map<int, std::vector<PadTuple>> out;
  std::istringstream in(jsonl);
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || j.value("type", "") != "pad") continue;
    out[j["device"].get<int>()].emplace_back(j["control"].get<std::string>(), j["index"].get<int>(),
                                             j["value"].get<int>());
  }
  return out;
}

std::vector<PadTuple> decoded_pads(const hid::Trace& t) {
  std::vector<PadTuple> out;
  for (const auto& e : hid::decode_trace(t).events)
    if (const auto* p = std::get_if<PadEvent>(&e)) {
      const char* c = p->control == PadControl::button ? "button"
                      : p->control == PadControl::dial ? "dial"
                      : p->control == PadControl::ring ? "ring"
                                                       : "strip";
      out.emplace_back(c, p->index, p->value);
    }
  return out;
}

std::vector<Sample> decoded_samples(const hid::Trace& t) {
  std::vector<Sample> out;
  for (const auto& e : hid::decode_trace(t).events)
    if (const auto* s = std::get_if<Sample>(&e)) out.push_back(*s);
  return out;
}

// The trace's first `n` reports, as a device unplugged after them sent them.
hid::Trace first_reports(const hid::Trace& t, std::size_t n) {
  hid::Trace cut = t;
  cut.devices.resize(1);
  cut.devices[0].events.resize(std::min(n, cut.devices[0].events.size()));
  return cut;
}

// A report in the middle of the trace's first stroke (17 samples): the unplug happens there.
std::size_t mid_stroke_report(const hid::Trace& t) {
  std::string why;
  auto dec = hid::DeviceDecoder::create(t.devices[0], 1, {}, why);
  std::vector<TabletEvent> ev;
  std::size_t open_since = 0;
  bool open = false;
  for (std::size_t i = 0; i < t.devices[0].events.size(); ++i) {
    ev.clear();
    dec->feed(t.devices[0].data(t.devices[0].events[i]), t.devices[0].events[i].t_us, ev);
    for (const auto& e : ev) {
      if (std::holds_alternative<StrokeBegin>(e)) open = true, open_since = i;
      if (std::holds_alternative<StrokeEnd>(e)) open = false;
    }
    if (open && i - open_since == 8) return i + 1;
  }
  return 0;
}

// A Huion in vendor mode, made from the almond's samples: an opaque vendor report
// descriptor (report 8, as the tablets' interface 0 has), the v2 reports (status, X, Y,
// pressure, high bytes of X and Y, tilt) and the parameter string 200 that gives the
// ranges — the id 256c:006d is shared by several models, so the device table has none.
hid::Trace huion_from(const std::vector<Sample>& samples) {
  hid::Trace t;
  t.devices.resize(1);
  hid::TraceDevice& d = t.devices[0];
  d.name = "Huion Tablet_H640P";
  d.bus = 3, d.vendor_id = 0x256c, d.product_id = 0x006d;
  // clang-format off
  d.descriptor = {0x06, 0x00, 0xff, 0x09, 0x01, 0xa1, 0x01, 0x85, 0x08, 0x75, 0x08, 0x95,
                  0x0b, 0x15, 0x00, 0x26, 0xff, 0x00, 0x09, 0x01, 0x81, 0x02, 0xc0};
  d.has_descriptor = true;
  constexpr int kX = 40000, kY = 25000, kP = 8191, kLpi = 5080;
  d.strings[200] = {18, 0x03, kX & 0xff, (kX >> 8) & 0xff, 0, kY & 0xff, (kY >> 8) & 0xff, 0,
                    kP & 0xff, kP >> 8, kLpi & 0xff, kLpi >> 8, 0, 0, 0, 0, 0, 0};
  // clang-format on
  for (const auto& e : samples) {
    const auto x = static_cast<int>(std::lround(e.x * kX));
    const auto y = static_cast<int>(std::lround(e.y * kY));
    const auto p = static_cast<int>(std::lround(e.pressure * kP));
    const std::uint8_t status = 0x80 | (e.stroke ? 0x01 : 0x00);
    // clang-format off
    const std::uint8_t r[12] = {0x08, status, std::uint8_t(x), std::uint8_t(x >> 8),
                                std::uint8_t(y), std::uint8_t(y >> 8), std::uint8_t(p),
                                std::uint8_t(p >> 8), std::uint8_t(x >> 16), std::uint8_t(y >> 16),
                                0, 0};
    // clang-format on
    d.add_event(e.t_us, r);
  }
  return t;
}

// The hostile devices of stage 6, made from the PenPartner's trace (tests/live/guest-init.sh
// says what each does): the flood's reports — too short, too long (and all zero, so
// out of range), of an undeclared ID; the same tablet with a descriptor of 4096 bytes
// (its own items, then vendor reports 0x10.. and push/pop pairs up to the kernel's limit);
// and one whose descriptor ends in a reserved item, which the kernel skips and ours refuses.
hid::Trace hostile_flood(const hid::Trace& pen) {
  hid::Trace t = pen;
  t.devices.resize(1);
  auto& d = t.devices[0];
  std::vector<std::uint8_t> longer(64, 0x00);
  longer[0] = 0x02;
  d.events.clear();
  d.add_event(0, std::vector<std::uint8_t>{0x02, 0x00});
  d.add_event(0, longer);
  d.add_event(0, std::vector<std::uint8_t>{0x77, 0x01, 0x02, 0x03});
  return t;
}

hid::Trace hostile_big_descriptor(const hid::Trace& pen) {
  hid::Trace t = pen;
  t.devices.resize(1);
  auto& desc = t.devices[0].descriptor;
  for (int id = 0x10; desc.size() + 18 <= 4096; ++id)
    desc.insert(desc.end(), {0x06, 0x00, 0xff, 0x09, 0x01, 0xa1, 0x01, 0x85, std::uint8_t(id), 0x75, 0x08, 0x95, 0x01,
                             0x09, 0x01, 0x81, 0x02, 0xc0});
  while (desc.size() + 2 <= 4096) desc.insert(desc.end(), {0xa4, 0xb4});
  return t;
}

hid::Trace hostile_bad_descriptor(const hid::Trace& pen) {
  hid::Trace t = pen;
  t.devices.resize(1);
  t.devices[0].descriptor.push_back(0x0c);  // item type 3, tag 0: reserved
  return t;
}

// "device N added: NAME (VVVV:PPPP)" lines in order: the ids of the devices with `usb_id`.
std::vector<int> added_ids(const std::string& listen, const std::string& usb_id) {
  std::vector<int> ids;
  const std::regex re(R"(device (\d+) added: .*\()" + usb_id + R"(\))");
  for (auto it = std::sregex_iterator(listen.begin(), listen.end(), re); it != std::sregex_iterator(); ++it)
    ids.push_back(std::stoi((*it)[1]));
  return ids;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

}  // namespace

TEST(Live, TabletsThroughARealKernel) {
  if (const std::string m = missing_tools(); !m.empty()) {
    const char* req = std::getenv("SKETCH_REQUIRE_LIVE");
    if (req && std::string(req) == "1")
      FAIL() << "SKETCH_REQUIRE_LIVE=1 but this machine lacks " << m;
    GTEST_SKIP() << "needs " << m;
  }
  auto almond = hid::read_trace_file(kAlmond);
  auto pen = hid::read_trace_file(kPenPartner);
  ASSERT_TRUE(almond && pen);
  const std::size_t unplug_after = mid_stroke_report(*pen);
  ASSERT_GT(unplug_after, 0u);

  test::TempDir dir;
  const hid::Trace huion = huion_from(decoded_samples(*almond));
  const std::string huion_file = (dir / "huion-usb.hid.txt").string();
  {
    std::ofstream out(huion_file);
    hid::write_trace(out, huion);
  }
  const std::string initrd = (dir / "guest.cpio.gz").string(),
                    serial = (dir / "serial.log").string();
  // The family recordings of stage 5 come from the shared corpus (their licence keeps
  // them out of tests/data); without it the stage is skipped and said so.
  const std::vector<std::string> family_names = {"KYE_EasyPen_M406__dumps_pen_coords.hid.txt",
                                                 "Huion_580__dumps_proprietary_pen_pressure.hid.txt",
                                                 "XP-Pen_Deco_01_v2_revb__dumps_pen_coords.hid.txt",
                                                 "XP-Pen_Deco_03__dumps_frame_buttons.hid.txt",
                                                 "XP-Pen_Deco_03__dumps_frame_dials.hid.txt"};
  std::vector<fs::path> families;
  for (const auto& n : family_names)
    if (auto p = test::find_trace(n); !p.empty()) families.push_back(p);
  if (families.size() != family_names.size()) {
    if (test::shared_required())
      FAIL() << "SKETCH_REQUIRE_SHARED=1 and the stage 5 recordings are not at " << test::shared_traces();
    std::printf("stage 5 (KYE, UC-Logic v1, XP-Pen v2 recordings, XP-Pen frame captures) skipped: shared traces not at %s\n",
                test::shared_traces().c_str());
    families.clear();
  }
  // The Deco 01 V2's capture has its interface-1 descriptor, which declares reports 1, 6
  // and 9 while the pen sends report 7; a kernel drops reports of undeclared IDs before
  // hidraw (hid-uclogic fixes the descriptor on a real machine). The guest's copy declares
  // report 7 as an opaque vendor report after the original items — nothing else changes,
  // and the offline decode of both is the same (checked below).
  std::string hostile_args;
  for (const auto& [name, trace] : {std::pair{"hostile-flood.hid.txt", hostile_flood(*pen)},
                                    std::pair{"hostile-4k.hid.txt", hostile_big_descriptor(*pen)},
                                    std::pair{"hostile-baddesc.hid.txt", hostile_bad_descriptor(*pen)}}) {
    std::ofstream out(dir / name);
    hid::write_trace(out, trace);
    hostile_args += " '" + (dir / name).string() + "'";
  }
  std::string family_args;
  for (std::size_t k = 0; k < families.size(); ++k) {
    if (k == 2) {
      hid::Trace t = *hid::read_trace_file(families[k].string());
      const std::vector<std::uint8_t> report7 = {0x06, 0x00, 0xff, 0x09, 0x01, 0xa1, 0x01, 0x85, 0x07, 0x75, 0x08,
                                                 0x95, 0x09, 0x15, 0x00, 0x26, 0xff, 0x00, 0x09, 0x01, 0x81, 0x02,
                                                 0xc0};
      t.devices[0].descriptor.insert(t.devices[0].descriptor.end(), report7.begin(), report7.end());
      families[k] = dir / families[k].filename();
      std::ofstream out(families[k]);
      hid::write_trace(out, t);
    }
    family_args += " '" + families[k].string() + "'";
  }
  const std::string make = fmt::format(
      "bash {}/tests/live/make-guest.sh {} {} {} {} {} {} {} {} {} {}{}{} 2>&1", SKETCH_SOURCE_DIR,
      initrd, kernel_dir(), SKETCHD_BINARY, SKETCH_BINARY, UHID_REPLAY_BINARY, USBIP_TABLET_BINARY,
      unplug_after, kAlmond, kPenPartner, huion_file, hostile_args, family_args);
  ASSERT_EQ(std::system(make.c_str()), 0) << make;
  // TCG (no KVM on CI machines): two emulated CPUs, the serial console on stdout.
  const std::string qemu = fmt::format(
      "timeout 600 qemu-system-x86_64 -M q35 -m 512 -smp 2 -nographic -no-reboot -net none -kernel "
      "{}/vmlinuz "
      "-initrd {} -append 'console=ttyS0 quiet panic=-1' </dev/null >{} 2>&1",
      kernel_dir(), initrd, serial);
  ASSERT_EQ(std::system(qemu.c_str()), 0) << qemu;

  // SKETCH_LIVE_LOG=FILE keeps the guest's console (the temporary directory goes).
  if (const char* keep = std::getenv("SKETCH_LIVE_LOG"); keep && *keep)
    fs::copy_file(serial, keep, fs::copy_options::overwrite_existing);
  std::ifstream in(serial);
  std::map<std::string, std::string> files;
  std::string line, current;
  bool done = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // The console's first line starts with the firmware's terminal escapes.
    if (const auto at = line.find("@@ FILE "); at != std::string::npos)
      current = line.substr(at + 8), files[current];
    else if (line == "@@ END")
      current.clear();
    else if (line == "@@ DONE")
      done = true;
    else if (line.rfind("@@ FAIL", 0) == 0)
      ADD_FAILURE() << line;
    else if (!current.empty())
      files[current] += line + "\n";
  }
  ASSERT_TRUE(done) << "the guest did not finish; serial log: " << serial;
  const std::string context = "\nsketchd.log:\n" + files["sketchd.log"] + "listen.txt (head):\n" +
                              files["listen.txt"].substr(0, 2000);

  // --list: the tablet plugged in before the daemon, openable.
  EXPECT_NE(files["list.txt"].find("28bd:0042"), std::string::npos) << files["list.txt"];
  EXPECT_EQ(files["list.txt"].find("permission"), std::string::npos) << files["list.txt"];

  // The same as a user without access: the reason and the way out.
  EXPECT_NE(files["list-nobody.txt"].find("permission denied: install the udev rules"),
            std::string::npos)
      << files["list-nobody.txt"];
  // The device table's init for the Deco 01: the XP-Pen output report.
  EXPECT_NE(files["replay1.log"].find("OUTPUT 02 b0 02"), std::string::npos)
      << files["replay1.log"];

  // --record: one hid-recorder trace per live device, the reports byte for byte.
  auto recording = [&](const std::string& prefix) -> std::optional<hid::Trace> {
    for (const auto& [name, text] : files)
      if (name.rfind("rec/" + prefix, 0) == 0) {
        const fs::path p = dir / "recorded.hid.txt";
        std::ofstream(p) << text;
        auto t = hid::read_trace_file(p.string());
        if (t) return *t;
        ADD_FAILURE() << name << ":" << t.error().position << ": " << t.error().reason;
      }
    return std::nullopt;
  };
  auto check_recording = [&](const std::string& prefix, const hid::Trace& original,
                             std::size_t reports) {
    auto rec = recording(prefix);
    ASSERT_TRUE(rec) << "no recording " << prefix;
    ASSERT_EQ(rec->devices.size(), 1u);
    const auto& r = rec->devices[0];
    const auto& o = original.devices[0];
    EXPECT_EQ(r.descriptor, o.descriptor);
    EXPECT_EQ(r.vendor_id, o.vendor_id);
    EXPECT_EQ(r.product_id, o.product_id);
    ASSERT_EQ(r.events.size(), reports) << prefix;
    for (std::size_t i = 0; i < reports; ++i) {
      const auto a = r.data(r.events[i]), b = o.data(o.events[i]);
      ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end())) << prefix << " report " << i;
      if (i) {
        ASSERT_GE(r.events[i].t_us, r.events[i - 1].t_us);
      }
    }
  };
  check_recording("28bd-0042-", *almond, almond->devices[0].events.size());
  check_recording("056a-0061-", *pen, unplug_after);

  // 1. The device present at start: every sample equal to the offline decode, in order.
  std::map<int, std::vector<LiveSample>> live;
  for (const auto& sample : json_samples(files["listen.jsonl"]))
    live[sample.device].push_back(sample);
  const auto want = decoded_samples(*almond);
  ASSERT_NO_FATAL_FAILURE(expect_same_samples(live[1], want, context));
  // Timestamps are taken at read: the span follows the replay (recorded span / --speed 2),
  // within what an emulated machine's scheduling adds or a late first read removes, and
  // the time the replay itself was stalled (it moves its later reports by as much).
  const double span = double(live[1].back().t_us - live[1].front().t_us);
  const double recorded = double(want.back().t_us - want.front().t_us) / 2;
  std::smatch stalled;
  const double stalled_us = std::regex_search(files["replay1.log"], stalled, std::regex(R"(, (\d+) ms in all)"))
                                ? 1000.0 * std::stod(stalled[1].str())
                                : 0.0;
  EXPECT_GT(span, 0.7 * recorded);
  EXPECT_LT(span, 2.0 * recorded + stalled_us) << files["replay1.log"];

  // 2. Hotplug, then an unplug mid-stroke: the samples of the reports sent, the open
  //    stroke ended as "device lost", the device reported removed.
  const auto want2 = decoded_samples(first_reports(*pen, unplug_after));
  ASSERT_FALSE(want2.empty());
  ASSERT_TRUE(want2.back().stroke.has_value());  // the unplug is mid-stroke
  EXPECT_NE(files["replay2.log"].find(fmt::format("SENT {}", unplug_after)), std::string::npos)
      << files["replay2.log"];
  ASSERT_NO_FATAL_FAILURE(expect_same_samples(live[2], want2, context));
  const std::string& text = files["listen.txt"];
  EXPECT_NE(text.find("device 2 added: Wacom PenStation2 (056a:0061)"), std::string::npos)
      << context;
  EXPECT_TRUE(std::regex_search(
      text, std::regex(R"(stroke \d+ ends on device 2 at \d+ us \(device_lost\))")))
      << context;
  EXPECT_NE(text.find("device 2 removed"), std::string::npos) << context;

  // 3. Vendor init from the device table: the Graphire4's feature report reached the
  //    device before its reports were read; the daemon, still running, opened it.
  EXPECT_NE(files["replay3.log"].find("SET_REPORT 02 02"), std::string::npos)
      << files["replay3.log"];
  EXPECT_NE(text.find("device 3 added: Wacom Graphire4 4x5 (056a:0015)"), std::string::npos)
      << context;
  EXPECT_NE(text.find("device 3 removed"), std::string::npos) << context;

  // 4. The USB tablet: the daemon read its parameter string 200 through libusb before
  //    the tablet sent anything (it starts its vendor reports only then), decoded them as
  //    huion-v2 with the string's ranges — every sample equal to the offline decode of
  //    the same reports and string — and saw the USB unplug.
  EXPECT_NE(files["usbip.log"].find("STRING 200"), std::string::npos) << files["usbip.log"];
  EXPECT_NE(files["usbip.log"].find(fmt::format("SENT {}", want.size())), std::string::npos)
      << files["usbip.log"];
  const auto want4 = decoded_samples(huion);
  ASSERT_NO_FATAL_FAILURE(expect_same_samples(live[4], want4, context + files["usbip.log"]));
  EXPECT_NE(text.find("device 4 added"), std::string::npos) << context;
  EXPECT_NE(text.find("device 4 removed"), std::string::npos) << context;
  EXPECT_NE(files["sketchd.log"].find("huion-v2"), std::string::npos) << context;

  // --list names the entry the tablet matched and why, and that its node is the pen.
  EXPECT_NE(files["list.txt"].find("matched: XP-Pen Deco 01 (overlay): 28bd:0042"), std::string::npos)
      << files["list.txt"];
  EXPECT_NE(files["list.txt"].find("pen: declares digitizer pen report 7"), std::string::npos) << files["list.txt"];

  // 5. A recording of each family read by its layout: every sample equal to the offline
  //    decode of what the device could tell (a uhid device has no USB strings), and the
  //    table's init where it has one.
  if (!families.empty()) {
    auto load = [&](const fs::path& p, bool keep_strings) {
      hid::TraceReadOptions ro;
      auto t = hid::read_trace_file(p.string(), ro);
      EXPECT_TRUE(t) << p;
      if (t && !keep_strings) t->devices[0].strings.clear();
      return t ? *t : hid::Trace{};
    };
    const hid::Trace kye = load(families[0], false), huion580 = load(families[1], true),
                     deco2 = load(families[2], false);
    // (The Deco 01 V2 goes in with its report 7 declared: see deco2_declared below.)
    EXPECT_NE(files["replay-kye.log"].find("SET_REPORT 05 12 10 11 12 00 00 00"), std::string::npos)
        << files["replay-kye.log"];
    ASSERT_NO_FATAL_FAILURE(expect_same_samples(live[5], decoded_samples(kye), context + files["replay-kye.log"]));
    EXPECT_NE(text.find("device 5 added: Genius EasyPen M406 (0458:5005)"), std::string::npos) << context;
    EXPECT_NE(files["sketchd.log"].find("KYE/Genius kye"), std::string::npos) << context;

    EXPECT_NE(files["usbip-580.log"].find("STRING 100"), std::string::npos) << files["usbip-580.log"];
    ASSERT_NO_FATAL_FAILURE(
        expect_same_samples(live[6], decoded_samples(huion580), context + files["usbip-580.log"]));
    EXPECT_NE(text.find("device 6 added"), std::string::npos) << context;

    {
      const auto declared = decoded_samples(deco2);
      hid::Trace original = *hid::read_trace_file(test::find_trace(family_names[2]).string());
      original.devices[0].strings.clear();
      const auto as_captured = decoded_samples(original);
      ASSERT_EQ(declared.size(), as_captured.size());
      for (std::size_t i = 0; i < declared.size(); ++i) {
        ASSERT_EQ(declared[i].x, as_captured[i].x);
        ASSERT_EQ(declared[i].pressure, as_captured[i].pressure);
      }
      ASSERT_NO_FATAL_FAILURE(expect_same_samples(live[7], declared, context + files["replay-deco2.log"]));
    }
    EXPECT_NE(text.find("device 7 added"), std::string::npos) << context;
    EXPECT_NE(files["sketchd.log"].find("XP-Pen xppen"), std::string::npos) << context;

    // The XP-Pen Deco 03's pad (its keyboard interface: the buttons' shortcuts and the
    // dial's Ctrl +/-): through the kernel, sketchd reads every report of the capture, byte
    // for byte (its recording says what it read, and when), and publishes the pad events
    // the offline decode of that gives — the same buttons and dial steps, in order, as the
    // capture's own decode. A dial step is a key down for less than 30 ms (at 4× speed it
    // is down 0.5 ms): only where this machine held the replay or sketchd back between a
    // key's press and its release for longer than that (an emulated CPU on a loaded host
    // can stall for a tenth of a second), or read a held button's press and release at
    // once, do they differ, and the recording shows it.
    const auto pads = json_pads(files["listen.jsonl"]);
    std::vector<hid::Trace> deco3_recordings;
    for (const auto& [name, body] : files) {
      if (name.rfind("rec/28bd-0096-", 0) != 0) continue;
      const fs::path p = dir / "recorded.hid.txt";
      std::ofstream(p) << body;
      auto t = hid::read_trace_file(p.string());
      ASSERT_TRUE(t) << name << ": " << t.error().reason;
      deco3_recordings.push_back(*t);
    }
    for (const auto& [k, device, log] : {std::tuple{3u, 8, "replay-deco3-buttons.log"}, std::tuple{4u, 9, "replay-deco3-dials.log"}}) {
      const hid::Trace capture = load(families[k], false);
      const auto want_pads = decoded_pads(capture);
      ASSERT_FALSE(want_pads.empty()) << families[k];
      const auto it = pads.find(device);
      ASSERT_NE(it, pads.end()) << "no pad events from device " << device << "\n" << context << files[log];
      const auto& o = capture.devices[0];
      const hid::Trace* read = nullptr;
      for (const hid::Trace& r : deco3_recordings) {
        const auto& d = r.devices[0];
        bool same = d.events.size() == o.events.size();
        for (std::size_t i = 0; same && i < o.events.size(); ++i) {
          const auto a = d.data(d.events[i]), b = o.data(o.events[i]);
          same = std::equal(a.begin(), a.end(), b.begin(), b.end());
        }
        if (same) read = &r;
      }
      ASSERT_NE(read, nullptr) << "no recording with every report of " << families[k] << "\n" << files["sketchd.log"];
      EXPECT_EQ(it->second, decoded_pads(*read)) << families[k] << "\n" << files[log];
      const auto& d = read->devices[0];
      // Whether some report came 30 ms or more after the one before where the capture at
      // 4× speed has less, or the other way round (both read at once after a stall).
      bool crossed = false;
      for (std::size_t i = 1; i < o.events.size(); ++i)
        crossed = crossed || ((d.events[i].t_us - d.events[i - 1].t_us >= hid::PadTracker::kDetentUs) !=
                              ((o.events[i].t_us - o.events[i - 1].t_us) / 4 >= hid::PadTracker::kDetentUs));
      if (!crossed) {
        EXPECT_EQ(it->second, want_pads) << families[k] << "\n" << files[log];
      } else {
        std::printf("note: %s: this machine moved a report across the 30 ms of a dial step (%s)\n",
                    families[k].c_str(), files[log].c_str());
      }
      EXPECT_NE(text.find(fmt::format("device {} added: XP-Pen Deco 03 (28bd:0096)", device)), std::string::npos)
          << context;
    }
  }

  // 6. Hostile tablets. The healthy one beside them lost nothing: every sample of the
  //    almond again, equal to the offline decode.
  const auto decks = added_ids(text, "28bd:0042");
  ASSERT_EQ(decks.size(), 2u) << context;
  ASSERT_NO_FATAL_FAILURE(expect_same_samples(live[decks[1]], want, context + files["replay-healthy.log"]));
  //    The flood reached 10 000 reports a second, and the log said once what the device
  //    did wrong (rate-limited), not once per report.
  std::smatch fm;
  const std::string& flood = files["flood.log"];
  ASSERT_TRUE(std::regex_search(flood, fm, std::regex(R"(FLOOD (\d+) reports in (\d+) ms)"))) << flood;
  const double rate = std::stod(fm[1]) / (std::stod(fm[2]) / 1000.0);
  EXPECT_GE(rate, 10000.0 * 0.95) << flood;  // the pacing's last millisecond may fall short
  const auto pens = added_ids(text, "056a:0061");
  ASSERT_GE(pens.size(), 3u) << context;  // stage 2, the flood, the 4 KiB descriptor, the cycles
  const std::string& log = files["sketchd.log"];
  // Of the flood, Debian 12's kernel hands on only the long reports: it drops those of an
  // undeclared ID and, since 6.1.x stable, those shorter than declared ("Event data for
  // report 2 was too short") before hidraw. The long ones are told once, not per report.
  EXPECT_EQ(count_of(log, "report 2 is 64 bytes, its descriptor declares 8"), 1u) << log;
  EXPECT_TRUE(live[pens[1]].empty());  // nothing it sent was a sample
  //    The 4 KiB descriptor: read from sysfs and parsed; its samples as the offline decode.
  auto big = hostile_big_descriptor(*pen);
  EXPECT_EQ(big.devices[0].descriptor.size(), 4096u);
  ASSERT_NO_FATAL_FAILURE(expect_same_samples(live[pens[2]], decoded_samples(first_reports(big, 200)),
                                              context + files["big.log"]));
  //    The descriptor the kernel takes and ours refuses: told, not opened.
  EXPECT_TRUE(std::regex_search(
      log, std::regex(R"(device bug: /dev/hidraw\d+ \(056a:0061\): report descriptor: byte 110: reserved item type.*not opened)")))
      << log;
  EXPECT_TRUE(files["baddesc.log"].find("NOT OPENED") != std::string::npos ||
              files["baddesc.log"].find("NOT ANNOUNCED") != std::string::npos)
      << files["baddesc.log"];
  //    The tablet that never answers its init: it cost the healthy one nothing (above);
  //    after the kernel's timeout its init is told as failed, and it is read as it is.
  EXPECT_NE(files["silent.log"].find("IGNORED SET_REPORT 02 02"), std::string::npos) << files["silent.log"];
  EXPECT_NE(files["silent.log"].find("SENT 50"), std::string::npos) << files["silent.log"];
  EXPECT_GE(count_of(log, "its vendor initialization (feature report) failed"), 2u) << log;
  //    The tablet that vanished during its init: the daemon went on (and said so).
  EXPECT_NE(files["vanish.log"].find("VANISHED"), std::string::npos) << files["vanish.log"];
  EXPECT_TRUE(std::regex_search(log, std::regex(R"(device bug: /dev/hidraw\d+: its vendor initialization \(feature report\) failed)")))
      << log;
  // It may have been opened before the kernel removed it (then it was removed at once),
  // or not at all.
  const auto graphires = added_ids(text, "056a:0015");  // stage 3, the silent one, maybe the vanishing one
  ASSERT_GE(graphires.size(), 2u) << context;
  ASSERT_LE(graphires.size(), 3u) << context;
  hid::Trace as_graphire4 = first_reports(*pen, 50);
  as_graphire4.devices[0].product_id = 0x0015;  // --id 056a:0015: the Graphire4's ranges
  // The silent one and the vanishing one start one after the other, but the silent one is
  // added only after the kernel's timeout on its init: either may come first. The silent
  // one is the one that sent samples; the vanishing one sent none and was removed.
  std::vector<int> later(graphires.begin() + 1, graphires.end());
  const auto silent = std::find_if(later.begin(), later.end(), [&](int id) { return !live[id].empty(); });
  ASSERT_NE(silent, later.end()) << context;
  ASSERT_NO_FATAL_FAILURE(expect_same_samples(live[*silent], decoded_samples(as_graphire4), context));
  for (int id : later)
    if (id != *silent) {
      EXPECT_TRUE(live[id].empty());
      EXPECT_NE(text.find(fmt::format("device {} removed", id)), std::string::npos) << context;
    }

  // 7. A hundred plugs and unplugs mid-stroke: each an added device with the samples of
  //    the reports it sent, its stroke ended as "device lost", and removed.
  EXPECT_NE(files["cycles.log"].find("CYCLES 100"), std::string::npos) << files["cycles.log"];
  ASSERT_EQ(pens.size(), 103u) << context;
  for (std::size_t k = 3; k < pens.size(); ++k) {
    SCOPED_TRACE(k);
    ASSERT_NO_FATAL_FAILURE(expect_same_samples(live[pens[k]], want2, ""));
    EXPECT_TRUE(std::regex_search(
        text, std::regex(fmt::format(R"(stroke \d+ ends on device {} at \d+ us \(device_lost\))", pens[k]))));
    EXPECT_NE(text.find(fmt::format("device {} removed", pens[k])), std::string::npos);
  }
  //    What sketchd holds: the same file descriptors after as before, and its memory
  //    bounded (without the sanitizers, whose quarantine keeps freed memory on purpose).
  std::map<std::string, std::pair<long, long>> res;
  {
    std::istringstream in(files["resources.txt"]);
    std::string what;
    long rss, fds;
    while (in >> what >> rss >> fds) res[what] = {rss, fds};
  }
  ASSERT_EQ(res.size(), 3u) << files["resources.txt"];
  EXPECT_EQ(res["after-hostile"].second, res["before-hostile"].second) << files["resources.txt"];
  EXPECT_EQ(res["after-cycles"].second, res["before-hostile"].second) << files["resources.txt"];
#ifndef SKETCH_SANITIZED
  EXPECT_LT(res["after-cycles"].first - res["before-hostile"].first, 2048) << files["resources.txt"];
#endif
  std::printf("sketchd: %s", files["resources.txt"].c_str());

  // 8. The disk that filled up, then went read-only: one line each, every sample published.
  const std::string& log2 = files["sketchd2.log"];
  EXPECT_EQ(count_of(log2, "No space left on device; the tablet is still published"), 1u) << log2;
  EXPECT_EQ(count_of(log2, "Read-only file system; the tablet is still published"), 1u) << log2;
  std::map<int, std::vector<LiveSample>> live2;
  for (const auto& sample : json_samples(files["listen2.jsonl"])) live2[sample.device].push_back(sample);
  ASSERT_NO_FATAL_FAILURE(expect_same_samples(live2[1], want, "\nsketchd2.log:\n" + log2));
  ASSERT_NO_FATAL_FAILURE(expect_same_samples(live2[2], decoded_samples(first_reports(*pen, 200)), log2));
  //    What reached the full disk is a whole trace: its reports a prefix of the almond's.
  bool checked = false;
  for (const auto& [name, body] : files) {
    if (name.rfind("small/28bd-0042-", 0) != 0) continue;
    EXPECT_EQ(name.find(".part"), std::string::npos) << name;
    const fs::path p = dir / "full.hid.txt";
    std::ofstream(p) << body;
    auto t = hid::read_trace_file(p.string());
    ASSERT_TRUE(t) << t.error().reason;
    const auto& r = t->devices.at(0);
    const auto& o = almond->devices[0];
    ASSERT_GT(r.events.size(), 10u);
    ASSERT_LT(r.events.size(), o.events.size());
    for (std::size_t i = 0; i < r.events.size(); ++i) {
      const auto a = r.data(r.events[i]), b = o.data(o.events[i]);
      ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end())) << i;
    }
    checked = true;
  }
  EXPECT_TRUE(checked) << files["small.txt"];
  EXPECT_EQ(files["exit2.txt"], "sketchd exit 0\n") << log2;

  // 9. The reader stopped while 200 reports came: the kernel's queue kept 63, the rest were
  //    lost before sketchd could read them, and sketchd said so to its client and in its
  //    log — never silently.
  EXPECT_NE(files["replay-stopped.log"].find("SENT 200"), std::string::npos) << files["replay-stopped.log"];
  const std::string& log3 = files["sketchd3.log"];
  EXPECT_NE(log3.find("the kernel's queue was full and may have dropped reports"), std::string::npos) << log3;
  EXPECT_NE(files["listen3.err"].find("device 1 may have lost reports (its kernel queue overflowed)"), std::string::npos)
      << files["listen3.err"];
  //    What the kernel kept: the first 63 reports, exactly.
  std::map<int, std::vector<LiveSample>> live3;
  for (const auto& sample : json_samples(files["listen3.jsonl"])) live3[sample.device].push_back(sample);
  ASSERT_NO_FATAL_FAILURE(expect_same_samples(live3[1], decoded_samples(first_reports(*pen, 63)), log3));

  // 10. A tablet unplugged while 40 reports waited unread and its unplug's uevent was read
  //     first: all 40 read before the node was closed, and nothing said lost.
  EXPECT_NE(files["replay-unread.log"].find("SENT 40"), std::string::npos) << files["replay-unread.log"];
  ASSERT_NO_FATAL_FAILURE(expect_same_samples(live3[2], decoded_samples(first_reports(*almond, 40)),
                                              log3 + files["replay-unread.log"] + files["replay-other.log"]));
  EXPECT_EQ(count_of(log3, "may have dropped reports"), 1u) << log3;  // stage 9's only

  // SIGTERM: a clean exit.
  EXPECT_EQ(files["exit.txt"], "sketchd exit 0\n") << context;
}
