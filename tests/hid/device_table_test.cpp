// The device table as a whole, in the spirit of OpenTabletDriver's configuration tests:
// every protocol has a parser, no two entries claim one device, every maximum is positive,
// every init step is well formed; matching by device strings; and the table is what its
// generator makes of its sources.
#include "hid/device_table.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <map>
#include <regex>
#include <set>
#include <tuple>

#include "hid/device_docs.hpp"
#include "hid/parser.hpp"

using namespace sketch::hid;

namespace {

std::vector<std::uint8_t> string_descriptor(const std::string& text) {
  std::vector<std::uint8_t> raw = {static_cast<std::uint8_t>(2 + 2 * text.size()), 0x03};
  for (char c : text) raw.push_back(static_cast<std::uint8_t>(c)), raw.push_back(0);
  return raw;
}

}  // namespace

TEST(DeviceTable, EveryEntryIsWellFormed) {
  const auto& table = device_table();
  ASSERT_GE(table.size(), 500u);  // OpenTabletDriver's 320 models and ours
  using Claim = std::tuple<int, int, bool, int, int, int, std::vector<std::pair<int, std::string>>>;
  std::map<Claim, std::string> claims;
  std::set<std::string> protocols_used;
  for (const auto& e : table) {
    SCOPED_TRACE(e.name + " (" + e.source + ")");
    auto strings = e.device_strings;
    std::sort(strings.begin(), strings.end());
    const Claim claim{e.vendor_id, e.product_id, e.aux, e.interface, e.input_report_length, e.output_report_length,
                      strings};
    EXPECT_TRUE(claims.emplace(claim, e.name).second) << "claims the same device as " << claims[claim];
    EXPECT_TRUE(is_tablet_vendor(e.vendor_id));
    EXPECT_FALSE(e.name.empty());
    EXPECT_FALSE(e.source.empty());
    if (e.aux) {
      EXPECT_EQ(e.protocol, "aux");
      continue;
    }
    ASSERT_NE(find_protocol(e.protocol), nullptr) << "protocol " << e.protocol << " has no parser";
    protocols_used.insert(std::string(find_protocol(e.protocol)->name));
    // "frame" reads the pad interfaces: used if some model's pad is read through it.
    if (!e.quirks.frame_descriptor.empty() || e.aux_buttons > 0) protocols_used.insert("frame");
    if (!e.vendor_protocol.empty()) {
      EXPECT_NE(find_protocol(e.vendor_protocol), nullptr) << e.vendor_protocol;
      protocols_used.insert(std::string(find_protocol(e.vendor_protocol)->name));
    }
    for (const auto* v : {&e.x_max, &e.y_max, &e.pressure_max, &e.quirks.x_max, &e.quirks.y_max, &e.quirks.pressure_max})
      if (*v) {
        EXPECT_GT(**v, 0);
      }
    if (e.width_mm || e.height_mm) {
      EXPECT_TRUE(e.width_mm && e.height_mm);
      if (e.width_mm && e.height_mm) {
        EXPECT_TRUE(*e.width_mm > 0 && *e.height_mm > 0);
      }
    }
    // Vendor protocols have no descriptor to give their ranges: the table must, or the
    // tablet's parameter string.
    const bool vendor = e.protocol != "generic" || !e.vendor_protocol.empty();
    if (vendor) {
      EXPECT_TRUE((e.x_max && e.y_max && e.pressure_max) || e.param_string != ParamString::none);
    }
    for (const auto& step : e.init) {
      if (step.kind == InitStep::Kind::read_string) {
        EXPECT_TRUE(step.string_index >= 0 && step.string_index < 256) << step.string_index;  // 0: the language table (PTH-460)
      } else {
        EXPECT_FALSE(step.bytes.empty());
        EXPECT_LE(step.bytes.size(), 64u);
        if (step.kind == InitStep::Kind::output_report && e.output_report_length > 0) {
          EXPECT_LE(step.bytes.size(), static_cast<std::size_t>(e.output_report_length));
        }
      }
    }
    for (const auto& [index, pattern] : e.device_strings) {
      EXPECT_TRUE(index >= 0 && index < 256);
      EXPECT_NO_THROW(std::regex(pattern, std::regex::ECMAScript)) << pattern;
    }
    for (const auto& s : e.quirks.report_scale) EXPECT_TRUE(s.x_max > 0 && s.y_max > 0);
    EXPECT_GE(e.pen_buttons, 0);
    EXPECT_GE(e.aux_buttons, 0);
  }
  // Every family the registry has serves a model of the table.
  for (const auto& p : protocols()) EXPECT_TRUE(protocols_used.count(std::string(p.name))) << p.name << " is unused";
  EXPECT_NE(find_device(0x28bd, 0x0042), nullptr);
  EXPECT_EQ(find_device(0x1234, 0x5678), nullptr);
}

TEST(DeviceTable, DeviceStringsTellModelsSharingAnIdApart) {
  DeviceDescription d;
  // The HS610's firmware id (string 201, as its recording has it) picks the HS610 out of
  // the dozens of models on 256c:006d.
  d.strings[201] = string_descriptor("HUION_T194_190307");
  DeviceMatch m = match_device(0x256c, 0x006d, d);
  ASSERT_NE(m.entry, nullptr);
  EXPECT_EQ(m.entry->name, "Huion HS610");
  EXPECT_NE(m.why.find("string 201 \"HUION_T194_190307\""), std::string::npos) << m.why;
  EXPECT_GT(m.candidates, 20u);
  // Another firmware id, another model.
  d.strings[201] = string_descriptor("HUION_T173_180604");
  EXPECT_EQ(match_device(0x256c, 0x006d, d).entry->name, "Huion H640P");
  // Without the string nothing can tell them apart: the entry that stands for them all.
  const DeviceMatch shared = match_device(0x256c, 0x006d, DeviceDescription{});
  ASSERT_NE(shared.entry, nullptr);
  EXPECT_TRUE(shared.entry->device_strings.empty());
  EXPECT_NE(shared.entry->name.find("shared id"), std::string::npos) << shared.entry->name;
  // A pad interface is not chosen for the pen.
  EXPECT_FALSE(match_device(0x056a, 0x0357, DeviceDescription{}).entry->aux);
  EXPECT_EQ(match_device(0x1234, 0x5678, d).entry, nullptr);
  EXPECT_EQ(identifying_strings(0x28bd, 0x0905), (std::vector<int>{4, 5}));
  EXPECT_EQ(string_descriptor_text(string_descriptor("H420")), "H420");
}

TEST(DeviceTable, IsWhatItsGeneratorMakesOfItsSources) {
  const std::string cmd = "python3 " + std::string(SKETCH_SOURCE_DIR) + "/scripts/import-devices.py --check 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << "hid/data/devices.json differs from what scripts/import-devices.py generates";
}

// The JSON library's own errors come out as the table's, without its "[json.exception...]"
// tag: not JSON at all, a field of the wrong type, a required one missing.
TEST(DeviceTable, JsonErrorsAreTheTablesErrors) {
  for (const char* text : {"{\"version\":1,\"devices\":[", R"({"version":1,"devices":[{"name":7}]})",
                           R"({"version":1,"devices":[{"vendor_id":"28bd"}]})", R"({"version":"one"})",
                           R"({"version":3.7e25})"}) {
    try {
      parse_device_table(text);
      ADD_FAILURE() << text;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("device table: ", 0), 0u) << what;
      EXPECT_EQ(what.find("json.exception"), std::string::npos) << what;
    }
  }
}

TEST(DeviceTable, BadDataNamesTheEntry) {
  EXPECT_THROW(parse_device_table(R"({"version":1,"devices":[{"name":"x","vendor_id":"12","product_id":"0042"}]})"),
               std::runtime_error);
  EXPECT_THROW(parse_device_table(R"({"version":3,"devices":[]})"), std::runtime_error);
  EXPECT_THROW(parse_device_table(
                   R"({"version":2,"devices":[{"name":"x","vendor_id":"1234","product_id":"0042","device_strings":{"x":"a"}}]})"),
               std::runtime_error);
  try {
    parse_device_table(R"({"version":1,"devices":[{"name":"Broken","vendor_id":"28bd","product_id":"0042","init":[{"kind":"teleport"}]}]})");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("Broken"), std::string::npos);
  }
}

// docs/devices.md is what `sketch devices --markdown` makes of the table: regenerate it
// with that command when the table changes.
TEST(DeviceTable, DevicesPageIsCurrent) {
  std::ifstream in(std::string(SKETCH_SOURCE_DIR) + "/docs/devices.md");
  ASSERT_TRUE(in) << "docs/devices.md missing";
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(page == sketch::hid::devices_markdown(sketch::hid::device_table()))
      << "docs/devices.md differs from the device table: run build/release/tools/sketch devices --markdown -o "
         "docs/devices.md";
}

// Every entry is in the text listing and the JSON, and the JSON parses with one object
// per entry and the family of its protocol.
TEST(DeviceTable, ListingsNameEveryEntry) {
  const auto& table = sketch::hid::device_table();
  const std::string text = sketch::hid::devices_text(table);
  EXPECT_EQ(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')), table.size());
  const auto j = nlohmann::json::parse(sketch::hid::devices_json(table));
  ASSERT_EQ(j.size(), table.size());
  for (std::size_t k = 0; k < table.size(); ++k) {
    EXPECT_EQ(j[k]["name"], table[k].name);
    EXPECT_NE(j[k]["family"], "?") << table[k].name;
  }
}

// Every pen entry says what the tablet has: its pen's buttons, its pad's buttons and
// wheels (0 where it has none) — from OpenTabletDriver, libwacom, the kernel drivers'
// descriptors or DIGImend's specs. Only the entries that stand for every model of a
// shared id may leave the pad's out (their models differ; the plugged-in one is told
// apart by its strings).
TEST(DeviceTable, EveryEntryHasItsCounts) {
  std::ifstream in(std::string(SKETCH_SOURCE_DIR) + "/hid/data/devices.json");
  const auto table = nlohmann::json::parse(in);
  int pens = 0;
  for (const auto& e : table.at("devices")) {
    if (e.value("role", "pen") != "pen") continue;
    ++pens;
    const std::string name = e.at("name").get<std::string>();
    const bool shared = name.find("shared id") != std::string::npos;
    EXPECT_TRUE(e.contains("pen_buttons")) << name;
    if (!shared) {
      EXPECT_TRUE(e.contains("aux_buttons")) << name;
      EXPECT_TRUE(e.contains("wheels")) << name;
    }
    for (const char* k : {"pen_buttons", "aux_buttons", "wheels", "strips"})
      if (e.contains(k)) {
        EXPECT_GE(e[k].get<int>(), 0) << name << " " << k;
        EXPECT_LE(e[k].get<int>(), k == std::string("aux_buttons") ? 32 : 4) << name << " " << k;
      }
  }
  EXPECT_GT(pens, 500);
  // The tablets the issue named: the Kamvas 13 Gen 3 (its 7 buttons and the wheel, as
  // OpenTabletDriver's entry says), the PTH-660 (libwacom: 9 buttons, a ring).
  const DeviceEntry* kamvas = find_device(0x256c, 0x2008);
  ASSERT_NE(kamvas, nullptr);
  EXPECT_EQ(kamvas->aux_buttons, 7);
  EXPECT_EQ(kamvas->wheels, 1);
  const DeviceEntry* pth660 = find_device(0x056a, 0x0357);
  ASSERT_NE(pth660, nullptr);
  EXPECT_EQ(pth660->aux_buttons, 8);  // OpenTabletDriver's 8 ExpressKeys (libwacom counts the ring's centre: 9)
  EXPECT_EQ(pth660->wheels, 1);
}
