#include "hid/trace.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

using namespace sketch::hid;
using ::testing::HasSubstr;

namespace {

Result<Trace> read(const std::string& text, bool allow_missing = false) {
  std::istringstream in(text);
  TraceReadOptions o;
  o.allow_missing_descriptor = allow_missing;
  return read_trace(in, o);
}

const char* kHidTools =
    "# XP-Pen Deco 01\n"
    "# 0x05, 0x0d, // Usage Page (Digitizers) 0\n"
    "R: 4 05 0d 09 02\n"
    "N: UGEE DECO 01\n"
    "I: 3 28bd 0042\n"
    "# ReportID: 7 / E: this comment mentions E: and R: but is a comment\n"
    "E: 000000.000000 8 07 a0 4a 27 2b 11 00 00\n"
    "E: 000001.000250 3 07 A1 ff\n"
    "B: 000001.000300 2 00 00\n";

}  // namespace

TEST(Trace, ReadsTheHidToolsFormat) {
  auto t = read(kHidTools);
  ASSERT_TRUE(t) << t.error().reason;
  ASSERT_EQ(t->devices.size(), 1u);
  const TraceDevice& d = t->devices[0];
  EXPECT_EQ(d.descriptor, (std::vector<std::uint8_t>{0x05, 0x0d, 0x09, 0x02}));
  EXPECT_EQ(d.name, "UGEE DECO 01");
  EXPECT_EQ(*d.bus, 3u);
  EXPECT_EQ(*d.vendor_id, 0x28bdu);
  EXPECT_EQ(*d.product_id, 0x0042u);
  ASSERT_EQ(d.events.size(), 2u);  // B: is ignored
  EXPECT_EQ(d.events[1].t_us, 1'000'250);
  EXPECT_EQ(d.events[1].line, 8u);
  auto data = d.data(d.events[1]);
  EXPECT_EQ(std::vector<std::uint8_t>(data.begin(), data.end()), (std::vector<std::uint8_t>{0x07, 0xa1, 0xff}));
}

TEST(Trace, ReadsTheCRecorderAndRustVariants) {
  // C recorder: D: before every header, P:, seconds not padded, unpadded I:; Rust: a
  // trailing space after the bytes.
  auto t = read("D: 0\nD: 0\nR: 2 05 01\nN: WACOM\nP: usb-0000:00:1d.0-1.8/input0\nI: 3 56a 61\n"
                "E: 0.007978 2 02 90 \n");
  ASSERT_TRUE(t) << t.error().reason;
  ASSERT_EQ(t->devices.size(), 1u);
  EXPECT_EQ(t->devices[0].phys, "usb-0000:00:1d.0-1.8/input0");
  EXPECT_EQ(*t->devices[0].vendor_id, 0x056au);
  EXPECT_EQ(t->devices[0].events[0].t_us, 7978);
}

TEST(Trace, SeveralDevicesInOneFile) {
  auto t = read("D: 0\nR: 1 05\nN: a\nI: 3 1 2\nD: 1\nR: 1 06\nN: b\nI: 3 1 3\n"
                "D: 0\nE: 000000.000001 1 01\nD: 1\nE: 000000.000002 1 02\nE: 000000.000003 1 03\n");
  ASSERT_TRUE(t) << t.error().reason;
  ASSERT_EQ(t->devices.size(), 2u);
  EXPECT_EQ(t->devices[0].events.size(), 1u);
  EXPECT_EQ(t->devices[1].events.size(), 2u);
  EXPECT_EQ(t->devices[1].name, "b");
}

TEST(Trace, KeepsRecordedStringDescriptors) {
  auto t = read("#   S C8: 13 03 70 C6 00 06 7C 00 FF 1F D8 13\n# S nonsense\nR: 1 05\nN: x\nI: 3 256c 6d\n");
  ASSERT_TRUE(t);
  ASSERT_EQ(t->devices[0].strings.count(0xc8), 1u);
  EXPECT_EQ(t->devices[0].strings[0xc8].size(), 12u);
}

TEST(Trace, ErrorsNameTheLine) {
  struct Case {
    const char* text;
    std::size_t line;
    const char* what;
  } cases[] = {
      {"R: 2 05\n", 1, "declares 2 bytes but has 1"},
      {"R: 1 05\nE: 000000.000000 3 01 02\n", 2, "declares 3 bytes"},
      {"R: 1 05\nE: 000000.000000 2 01 zz\n", 2, "not a hex byte"},
      {"R: 1 05\nE: 000000.000000 2 01 123\n", 2, "not a hex byte"},
      {"# header\nE: 000000.000000 1 01\n", 2, "E: before any R:"},
      {"R: 1 05\nE: 12 1 01\n", 2, "not seconds.microseconds"},
      {"R: 1 05\nE: 000000.1234567 1 01\n", 2, "not seconds.microseconds"},
      {"R: x 05\n", 1, "is not a number"},
      {"R: 1 05\nI: 3 zz 1\n", 2, "not a hex number"},
      {"R: 1 05\nI: 3 12345 1\n", 2, "16-bit"},
      {"R: 1 05\nR: 1 06\n", 2, "second R:"},
      {"D: -1\n", 1, "device number"},
      {"R: 1 05\nE: 000000.000000 8 07 a0 4a\n", 2, "truncated line"},
      {"# only comments\n", 1, "not a hid-recorder trace"},
      {"", 0, "not a hid-recorder trace"},
      {"R: 1 05\nE: 0.0 99999 00\n", 2, "too large"},
  };
  for (const Case& c : cases) {
    auto t = read(c.text);
    ASSERT_FALSE(t) << c.text;
    EXPECT_EQ(t.error().position, c.line) << c.text;
    EXPECT_THAT(t.error().reason, HasSubstr(c.what)) << c.text;
  }
}

TEST(Trace, MissingDescriptorAllowedOnRequest) {
  auto t = read("E: 000000.000000 2 02 80\n", true);
  ASSERT_TRUE(t);
  EXPECT_FALSE(t->devices[0].has_descriptor);
  EXPECT_EQ(t->devices[0].events.size(), 1u);
}

TEST(Trace, BinaryGarbageIsAnErrorNotACrash) {
  std::string junk("R: 1 05\n\x00\x01\x02", 11);
  auto t = read(junk);
  EXPECT_FALSE(t);
}

TEST(Trace, WriteThenReadRoundTrips) {
  auto a = read(kHidTools);
  ASSERT_TRUE(a);
  a->devices[0].strings[0x64] = {0x0c, 0x03, 0x38, 0x63};
  std::ostringstream out;
  write_trace(out, *a);
  const std::string text = out.str();
  // The exact shapes hid-tools writes (hidtools/hidraw.py).
  EXPECT_THAT(text, HasSubstr("R: 4 05 0d 09 02\n"));
  EXPECT_THAT(text, HasSubstr("N: UGEE DECO 01\n"));
  EXPECT_THAT(text, HasSubstr("I: 3 28bd 0042\n"));
  EXPECT_THAT(text, HasSubstr("E: 000001.000250 3 07 a1 ff\n"));
  EXPECT_THAT(text, ::testing::Not(HasSubstr("D: ")));  // one device: no D: lines
  auto b = read(text);
  ASSERT_TRUE(b) << b.error().reason;
  ASSERT_EQ(b->devices.size(), 1u);
  EXPECT_EQ(b->devices[0].descriptor, a->devices[0].descriptor);
  EXPECT_EQ(b->devices[0].bytes, a->devices[0].bytes);
  EXPECT_EQ(b->devices[0].strings, a->devices[0].strings);
  ASSERT_EQ(b->devices[0].events.size(), a->devices[0].events.size());
  for (std::size_t i = 0; i < a->devices[0].events.size(); ++i)
    EXPECT_EQ(b->devices[0].events[i].t_us, a->devices[0].events[i].t_us);
}

TEST(Trace, WritesDLinesForSeveralDevices) {
  Trace t;
  for (int i = 0; i < 2; ++i) {
    TraceDevice d;
    d.index = i;
    d.has_descriptor = true;
    d.descriptor = {0x05, 0x0d};
    d.name = "dev" + std::to_string(i);
    std::uint8_t b = static_cast<std::uint8_t>(i);
    d.add_event(10 + i, std::span<const std::uint8_t>(&b, 1));
    d.add_event(20 + i, std::span<const std::uint8_t>(&b, 1));
    t.devices.push_back(d);
  }
  std::ostringstream out;
  write_trace(out, t);
  auto back = read(out.str());
  ASSERT_TRUE(back) << back.error().reason;
  ASSERT_EQ(back->devices.size(), 2u);
  EXPECT_EQ(back->devices[1].events.size(), 2u);
  EXPECT_EQ(back->devices[1].events[1].t_us, 21);
}
