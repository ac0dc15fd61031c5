#include "hid/descriptor.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hid/trace.hpp"
#include "support/traces.hpp"

using namespace sketch::hid;

namespace {

ReportDescriptor parse(std::vector<std::uint8_t> bytes) {
  auto d = parse_descriptor(bytes);
  EXPECT_TRUE(d) << "byte " << d.error().position << ": " << d.error().reason;
  return d ? *d : ReportDescriptor{};
}

// The XP-Pen Deco 01's firmware pen report 7 (the project's one copy, which the examples
// are made from): Push/Pop around X/Y, a 4-byte Logical Maximum, inch units.
const std::vector<std::uint8_t> kDeco01 = sketch::test::deco01_descriptor();

}  // namespace

TEST(Descriptor, Deco01PenFieldsOffsetsRangesAndSize) {
  ReportDescriptor d = parse(kDeco01);
  EXPECT_TRUE(d.uses_report_ids);
  const ReportInfo* r = d.report(7);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->size_bits, 56u);  // 7 data bytes after the ID
  auto pens = find_pen_reports(d);
  ASSERT_EQ(pens.size(), 1u);
  const PenFields& p = pens[0];
  ASSERT_TRUE(p.x && p.y && p.pressure && p.tip && p.in_range && p.barrel && p.eraser);
  EXPECT_EQ(p.tip->bit_offset, 0u);
  EXPECT_EQ(p.barrel->bit_offset, 1u);
  EXPECT_EQ(p.eraser->bit_offset, 2u);
  EXPECT_EQ(p.in_range->bit_offset, 5u);  // after two constant padding bits
  EXPECT_EQ(p.x->bit_offset, 8u);
  EXPECT_EQ(p.x->logical_max, 25400);     // 4-byte Logical Maximum 27 38 63 00 00
  EXPECT_EQ(p.y->logical_max, 15875);
  EXPECT_EQ(p.pressure->logical_max, 8191);
  EXPECT_EQ(p.x->unit, 0x13u);
  EXPECT_EQ(p.x->unit_exponent, -3);
  EXPECT_NEAR(*p.x->physical_extent_mm(), 254.0, 1e-9);    // 10000 × 10⁻³ in
  EXPECT_NEAR(*p.y->physical_extent_mm(), 158.75, 1e-9);   // 6250 × 10⁻³ in
  // Pop restored the globals saved before X/Y: pressure is not in inches.
  EXPECT_EQ(p.pressure->unit, 0u);
  EXPECT_TRUE(p.in_digitizer);
}

TEST(Descriptor, ExtractsLittleEndianBitFields) {
  ReportDescriptor d = parse(kDeco01);
  auto pens = find_pen_reports(d);
  const std::vector<std::uint8_t> report = {0x07, 0xa1, 0x38, 0x63, 0x03, 0x3e, 0xff, 0x1f};
  EXPECT_EQ(*pens[0].tip->extract(report, 1), 1);
  EXPECT_EQ(*pens[0].in_range->extract(report, 1), 1);
  EXPECT_EQ(*pens[0].barrel->extract(report, 1), 0);
  EXPECT_EQ(*pens[0].x->extract(report, 1), 25400);
  EXPECT_EQ(*pens[0].y->extract(report, 1), 15875);
  EXPECT_EQ(*pens[0].pressure->extract(report, 1), 8191);
  const std::vector<std::uint8_t> short_report = {0x07, 0xa1, 0x38};
  EXPECT_FALSE(pens[0].x->extract(short_report, 1));
}

TEST(Descriptor, SignedValuesAndSignExtension) {
  // Logical Minimum -127 (15 81), Maximum 127, 8-bit tilt; Physical -60..60 degrees.
  ReportDescriptor d = parse({0x05, 0x0d, 0x09, 0x02, 0xa1, 0x01, 0x09, 0x3d, 0x09, 0x3e, 0x15, 0x81,
                              0x25, 0x7f, 0x35, 0xc4, 0x45, 0x3c, 0x65, 0x14, 0x75, 0x08, 0x95, 0x02,
                              0x81, 0x02, 0xc0});
  ASSERT_EQ(d.fields.size(), 2u);
  EXPECT_EQ(d.fields[0].logical_min, -127);
  EXPECT_EQ(d.fields[0].logical_max, 127);
  EXPECT_EQ(d.fields[0].physical_min, -60);
  EXPECT_TRUE(d.fields[0].is_signed);
  const std::vector<std::uint8_t> r = {0xc4, 0x3c};
  EXPECT_EQ(*d.fields[0].extract(r, 0), -60);
  EXPECT_EQ(*d.fields[1].extract(r, 0), 60);
  EXPECT_EQ(d.fields[1].usage, usages::y_tilt);
}

TEST(Descriptor, MaximumIsUnsignedUnlessTheMinimumIsNegative) {
  // 26 ff ff with minimum 0 is 65535 (linux hid-core), not -1.
  ReportDescriptor d = parse({0x05, 0x01, 0x09, 0x30, 0x15, 0x00, 0x26, 0xff, 0xff, 0x75, 0x10, 0x95, 0x01, 0x81, 0x02});
  EXPECT_EQ(d.fields[0].logical_max, 65535);
  EXPECT_FALSE(d.fields[0].is_signed);
}

TEST(Descriptor, LastUsageRepeatsOverALargerReportCount) {
  // Huion firmware: 4 usages for 6 one-bit fields — bits 3-5 are all Invert.
  ReportDescriptor d = parse({0x05, 0x0d, 0x09, 0x02, 0xa1, 0x01, 0x85, 0x0a, 0x09, 0x42, 0x09, 0x44,
                              0x09, 0x45, 0x09, 0x3c, 0x15, 0x00, 0x25, 0x01, 0x75, 0x01, 0x95, 0x06,
                              0x81, 0x02, 0xc0});
  ASSERT_EQ(d.fields.size(), 6u);
  for (int i = 3; i < 6; ++i) EXPECT_EQ(d.fields[i].usage, usages::invert);
}

TEST(Descriptor, UsageRangesAndExtendedUsages) {
  // Buttons 1..3 by range; a 4-byte extended usage 0xFF0D0036 (Wacom Sense) on another page.
  ReportDescriptor d = parse({0x05, 0x09, 0x19, 0x01, 0x29, 0x03, 0x15, 0x00, 0x25, 0x01, 0x75, 0x01,
                              0x95, 0x03, 0x81, 0x02, 0x0b, 0x36, 0x00, 0x0d, 0xff, 0x95, 0x01, 0x81,
                              0x02, 0x95, 0x04, 0x81, 0x01});
  ASSERT_EQ(d.fields.size(), 4u);
  EXPECT_EQ(d.fields[2].usage, usages::button3);
  EXPECT_EQ(d.fields[3].usage, usages::wacom_sense);
  EXPECT_EQ(d.reports[0].size_bits, 8u);  // constant padding counts
}

TEST(Descriptor, WacomVendorPageMapsLikeTheKernel) {
  EXPECT_EQ(wacom_equivalent_usage(0xff0d0042), usages::tip_switch);
  EXPECT_EQ(wacom_equivalent_usage(0xff0d0130), usages::x);
  EXPECT_EQ(wacom_equivalent_usage(0xff0d0131), usages::y);
  EXPECT_EQ(wacom_equivalent_usage(0xff0d0036), usages::wacom_sense);
  EXPECT_EQ(wacom_equivalent_usage(0x000d0030), usages::tip_pressure);
  EXPECT_EQ(wacom_equivalent_usage(0xff0d1002), 0xff0d1002u);
}

TEST(Descriptor, LongItemsAreSkipped) {
  ReportDescriptor d = parse({0xfe, 0x02, 0x10, 0xaa, 0xbb, 0x05, 0x01, 0x09, 0x30, 0x75, 0x08, 0x95, 0x01, 0x81, 0x02});
  ASSERT_EQ(d.fields.size(), 1u);
  EXPECT_EQ(d.fields[0].usage, usages::x);
}

TEST(Descriptor, UnitExponentNibbleAndCentimetres) {
  // Unit 0x11 (cm), exponent 0x0e = -2: 0..2000 → 20 cm = 200 mm.
  ReportDescriptor d = parse({0x05, 0x01, 0x09, 0x30, 0x65, 0x11, 0x55, 0x0e, 0x35, 0x00, 0x46, 0xd0,
                              0x07, 0x26, 0xff, 0x7f, 0x75, 0x10, 0x95, 0x01, 0x81, 0x02});
  EXPECT_EQ(d.fields[0].unit_exponent, -2);
  EXPECT_NEAR(*d.fields[0].physical_extent_mm(), 200.0, 1e-9);
}

TEST(Descriptor, ErrorsCarryTheByteOffset) {
  struct Case {
    std::vector<std::uint8_t> bytes;
    std::size_t at;
    const char* what;
  } cases[] = {
      {{0x05, 0x0d, 0x26, 0xff}, 2, "truncated item"},
      {{0xb4}, 0, "Pop without Push"},
      {{0xc0}, 0, "End Collection without Collection"},
      {{0xa1, 0x01, 0x05, 0x01}, 4, "not closed"},
      {{0x85, 0x00}, 0, "Report ID 0"},
      {{0xfe, 0x05, 0x00, 0x01}, 0, "truncated long item"},
      {{0x0c}, 0, "reserved item type"},
      {{0x75, 0x10, 0x97, 0xff, 0xff, 0x01, 0x00, 0x81, 0x02}, 7, "implausible"},
  };
  for (const auto& c : cases) {
    auto d = parse_descriptor(c.bytes);
    ASSERT_FALSE(d);
    EXPECT_EQ(d.error().position, c.at);
    EXPECT_THAT(d.error().reason, ::testing::HasSubstr(c.what));
  }
}

TEST(Descriptor, EmptyDescriptorHasNoPen) {
  auto d = parse_descriptor({});
  ASSERT_TRUE(d);
  EXPECT_TRUE(find_pen_reports(*d).empty());
}

// The real descriptors: every one parses, and the pen reports carry what the kernel
// and hid-tools say they carry.
TEST(DescriptorRecordings, Pth660Report16IsThePenAfterTheWacomMapping) {
  SKETCH_REQUIRE_TRACE(path, "wacom_pth660_v145_056a_0357.hid.txt");
  auto t = sketch::test::load_trace(path);
  auto d = parse_descriptor(t.devices.at(0).descriptor);
  ASSERT_TRUE(d) << d.error().reason;
  auto pens = find_pen_reports(*d);
  ASSERT_FALSE(pens.empty());
  const PenFields& p = pens[0];
  EXPECT_EQ(p.report_id, 0x10);
  ASSERT_TRUE(p.x && p.y && p.pressure && p.tip && p.in_range && p.x_tilt && p.y_tilt && p.sense);
  // hid-protocols.md §3.2.5: X u24 @2, Y u24 @5, pressure u16 @8, tilt s8 @10/@11.
  EXPECT_EQ(p.x->bit_offset, 8u);
  EXPECT_EQ(p.x->bit_size, 24u);
  EXPECT_EQ(p.y->bit_offset, 32u);
  EXPECT_EQ(p.pressure->bit_offset, 56u);
  EXPECT_EQ(p.x_tilt->bit_offset, 72u);
  EXPECT_EQ(p.x->logical_max, 44800);
  EXPECT_EQ(p.y->logical_max, 29600);
  EXPECT_EQ(p.pressure->logical_max, 8191);
  EXPECT_EQ(p.x_tilt->logical_min, -64);
  EXPECT_NEAR(*p.x->physical_extent_mm(), 224.0, 0.5);
  EXPECT_NEAR(*p.y->physical_extent_mm(), 148.0, 0.5);
}

TEST(DescriptorRecordings, EveryDescriptorParses) {
  const auto dir = sketch::test::shared_traces() / "descriptors";
  if (!std::filesystem::is_directory(dir)) SKETCH_SKIP_WITHOUT_SHARED() << "no descriptors/";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    auto t = sketch::test::load_trace(e.path());
    for (const auto& dev : t.devices) {
      auto d = parse_descriptor(dev.descriptor);
      EXPECT_TRUE(d) << e.path() << ": byte " << d.error().position << ": " << d.error().reason;
      ++n;
    }
  }
  EXPECT_GE(n, 10);
}
