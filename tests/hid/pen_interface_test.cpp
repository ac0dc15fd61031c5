// Which hidraw node of a tablet carries the pen: decided from the report descriptor and
// the table entry before any report arrives (sketchd opens only those).
#include <gtest/gtest.h>

#include "hid/decode.hpp"
#include "hid/device_table.hpp"
#include "hid/libwacom.hpp"
#include "support/traces.hpp"

using namespace sketch;
using namespace sketch::hid;

namespace {

// HID 1.11 Appendix B.1: the boot keyboard (what a tablet's pad keys look like).
const std::vector<std::uint8_t> kKeyboard = {
    0x05, 0x01, 0x09, 0x06, 0xa1, 0x01, 0x05, 0x07, 0x19, 0xe0, 0x29, 0xe7, 0x15, 0x00, 0x25, 0x01, 0x75, 0x01,
    0x95, 0x08, 0x81, 0x02, 0x95, 0x01, 0x75, 0x08, 0x81, 0x01, 0x95, 0x06, 0x75, 0x08, 0x15, 0x00, 0x25, 0x65,
    0x05, 0x07, 0x19, 0x00, 0x29, 0x65, 0x81, 0x00, 0xc0};

// A vendor-page (ff00) application collection with one opaque input report `id` of 11
// bytes: how UC-Logic/Huion firmware describes the interface its vendor reports use.
std::vector<std::uint8_t> vendor_collection(std::uint8_t id) {
  return {0x06, 0x00, 0xff, 0x09, 0x01, 0xa1, 0x01, 0x85, id,   0x75, 0x08, 0x95,
          0x0b, 0x15, 0x00, 0x26, 0xff, 0x00, 0x09, 0x01, 0x81, 0x02, 0xc0};
}

DeviceDescription with_descriptor(std::vector<std::uint8_t> d, int interface = 0) {
  DeviceDescription out;
  out.vendor_id = 0x256c, out.product_id = 0x006d;
  out.descriptor = std::move(d);
  out.has_descriptor = true;
  out.interface = interface;
  return out;
}

DeviceEntry huion_v2() {
  DeviceEntry e;
  e.name = "test Huion";
  e.vendor_id = 0x256c, e.product_id = 0x006d;
  e.protocol = "generic";
  e.vendor_protocol = "huion-v2";
  return e;
}

}  // namespace

TEST(PenInterface, TheDigitizerDescriptorIsThePen) {
  const auto v = pen_interface(with_descriptor(test::deco01_descriptor()), nullptr);
  EXPECT_TRUE(v.pen);
  EXPECT_EQ(v.why, "declares digitizer pen report 7");
}

TEST(PenInterface, PadKeysAndMiceAreNot) {
  const DeviceEntry e = huion_v2();
  const auto v = pen_interface(with_descriptor(kKeyboard, 1), &e);
  EXPECT_FALSE(v.pen);
  EXPECT_EQ(v.why,
            "declares none of the huion-v2 layout's reports (8) and no pen report; its pad's keys, buttons or wheel "
            "as the firmware emulates them: read as the pad");
  // A keyboard interface of a tablet is its pad (the firmware's emulation of its buttons).
  EXPECT_TRUE(v.pad);
  EXPECT_FALSE(pen_interface(with_descriptor(kKeyboard, 1), nullptr).pen);
}

TEST(PenInterface, AnOpaqueVendorInterfaceByItsReportsOrItsUsagePage) {
  const DeviceEntry e = huion_v2();
  const auto by_id = pen_interface(with_descriptor(vendor_collection(0x08)), &e);
  EXPECT_TRUE(by_id.pen);
  EXPECT_EQ(by_id.why, "declares report 8 of the huion-v2 layout");
  const auto by_page = pen_interface(with_descriptor(vendor_collection(0x0b)), &e);
  EXPECT_TRUE(by_page.pen);
  EXPECT_EQ(by_page.why, "a vendor-defined interface (usage page ff00): the huion-v2 layout");
  // Not in the table: an opaque interface is nothing we can read.
  EXPECT_FALSE(pen_interface(with_descriptor(vendor_collection(0x08)), nullptr).pen);
}

TEST(PenInterface, TheTablesInterfaceNumberDecides) {
  DeviceEntry e = huion_v2();
  e.interface = 2;
  EXPECT_TRUE(pen_interface(with_descriptor(kKeyboard, 2), &e).pen);
  const auto v = pen_interface(with_descriptor(vendor_collection(0x08), 0), &e);
  EXPECT_FALSE(v.pen);
  EXPECT_EQ(v.why, "interface 0; the device table has the pen on interface 2");
}

TEST(PenInterface, NoDescriptorNeedsTheTable) {
  DeviceDescription d;
  d.vendor_id = 0x256c, d.product_id = 0x006d;
  const DeviceEntry e = huion_v2();
  EXPECT_TRUE(pen_interface(d, &e).pen);
  EXPECT_FALSE(pen_interface(d, nullptr).pen);
  d = with_descriptor({0x05, 0x01, 0xa1});  // truncated
  EXPECT_FALSE(pen_interface(d, &e).pen);
  EXPECT_NE(pen_interface(d, &e).why.find("report descriptor: byte"), std::string::npos);
}

// Every pen recording's node is a pen node, as the table matches it.
TEST(PenInterface, EveryRecordedPenInterfaceIsOne) {
  std::size_t checked = 0;
  for (const auto& path : test::all_recordings()) {
    const Trace t = test::load_trace(path, true);
    for (const TraceDevice& d : t.devices) {
      if (!d.vendor_id) continue;
      const DeviceMatch m = match_device(static_cast<std::uint16_t>(*d.vendor_id),
                                         static_cast<std::uint16_t>(*d.product_id), d);
      const auto v = pen_interface(d, m.entry);
      EXPECT_TRUE(v.pen) << path.filename() << ": " << v.why;
      ++checked;
    }
  }
  EXPECT_GT(checked, 0u);
}

// The Deco 01 V2's interface-1 descriptor declares reports 1, 6 and 9, while its pen
// sends report 7: a kernel without hid-uclogic drops those before hidraw. Said, not hidden.
TEST(PenInterface, UndeclaredVendorReportsAreACaveat) {
  SKETCH_REQUIRE_TRACE(path, "XP-Pen_Deco_01_v2_revb__dumps_pen_coords.hid.txt");
  const Trace t = test::load_trace(path);
  const DeviceMatch m = match_device(0x28bd, 0x0905, t.devices[0]);
  const auto v = pen_interface(t.devices[0], m.entry);
  EXPECT_TRUE(v.pen);
  EXPECT_EQ(v.caveat,
            "the descriptor declares none of the xppen layout's reports (2, 7): the kernel drops them unless the "
            "vendor's driver (hid-uclogic, hid-kye) fixes the descriptor");
  // The KYE descriptor declares its report 0x10: no caveat.
  SKETCH_REQUIRE_TRACE(kye, "KYE_EasyPen_M406__dumps_pen_coords.hid.txt");
  const Trace k = test::load_trace(kye);
  EXPECT_EQ(pen_interface(k.devices[0], match_device(0x0458, 0x5005, k.devices[0]).entry).caveat, "");
}

// A tablet libwacom knows and the table does not (Wacom DTH-1152, 056a:035a): its node
// is the pen when its descriptor says so, and it decodes generically with libwacom's
// name (and libwacom's size where the descriptor declares none; this one does).
TEST(PenInterface, LibwacomKnowsWhatTheTableDoesNot) {
  if (!hid::libwacom_lookup(0x056a, 0x035a)) GTEST_SKIP() << "libwacom's database does not know 056a:035a here";
  ASSERT_EQ(find_device(0x056a, 0x035a), nullptr) << "the table learned it: pick another id";
  const Trace pth = test::load_trace(test::bundled_traces() / "descriptors" / "wacom_pth660_v145_056a_0357.hid.txt");
  ASSERT_FALSE(pth.devices.empty());
  DeviceDescription d = pth.devices[0];
  d.vendor_id = 0x056a, d.product_id = 0x035a;
  EXPECT_TRUE(pen_interface(d, nullptr).pen);
  std::string why;
  auto dec = DeviceDecoder::create(d, 1, {}, why);
  ASSERT_NE(dec, nullptr) << why;
  EXPECT_STREQ(dec->protocol(), "generic");
  const auto lw = hid::libwacom_lookup(0x056a, 0x035a);
  EXPECT_EQ(dec->info().name, lw->name);
  // What the pad has, from libwacom as well (the table does not know the tablet).
  EXPECT_EQ(dec->info().pad_buttons, lw->buttons);
  EXPECT_EQ(dec->info().pad_wheels, lw->rings);
  EXPECT_EQ(dec->info().pad_strips, lw->strips);
}

// What a tablet has comes from its device-table entry: the pen's and the pad's buttons and
// the wheels, in the DeviceInfo that decode, replay and sketchd publish. (An imported
// entry: Adesso Cybertablet K8, 28bd:0910, on an XP-Pen descriptor.)
TEST(PenInterface, ButtonsAndWheelsFromTheTable) {
  const Trace t = test::load_trace(test::bundled_traces() / "descriptors" / "XPPen_Artist24_28bd_093a.hid.txt");
  ASSERT_FALSE(t.devices.empty());
  DeviceDescription d = t.devices[0];
  d.vendor_id = 0x28bd, d.product_id = 0x0910;
  const DeviceMatch m = match_device(0x28bd, 0x0910, d);
  ASSERT_NE(m.entry, nullptr);
  ASSERT_GT(m.entry->aux_buttons, 0) << "the table's entry lost its pad: pick another tablet";
  std::string why;
  auto dec = DeviceDecoder::create(d, 1, {}, why);
  ASSERT_NE(dec, nullptr) << why;
  EXPECT_EQ(dec->info().pen_buttons, m.entry->pen_buttons);
  EXPECT_EQ(dec->info().pad_buttons, m.entry->aux_buttons);
  EXPECT_EQ(dec->info().pad_wheels, m.entry->wheels);
}
