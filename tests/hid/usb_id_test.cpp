#include "hid/usb_id.hpp"

#include <gtest/gtest.h>

using namespace sketch::hid;

TEST(UsbId, ParsesWhatPeopleType) {
  auto id = parse_usb_id("056a:037A");
  ASSERT_TRUE(id);
  EXPECT_EQ(id->vendor_id, 0x056a);
  EXPECT_EQ(id->product_id, 0x037a);
  EXPECT_EQ(parse_usb_id("0x256c:0x006d")->product_id, 0x006d);
  EXPECT_EQ(parse_usb_id("28bd:42")->product_id, 0x0042);
  for (const char* bad : {"", ":", "056a", "056a:", ":037a", "10000:0001", "056a:037g", "056a:037a:1", " 056a:037a",
                          "056a-037a"})
    EXPECT_FALSE(parse_usb_id(bad)) << bad;
}
