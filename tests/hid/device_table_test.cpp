#include "hid/device_table.hpp"

#include <gtest/gtest.h>

#include <set>

#include "hid/parser.hpp"

using namespace sketch::hid;

TEST(DeviceTable, ParsesAndIsConsistent) {
  const auto& table = device_table();
  ASSERT_GE(table.size(), 25u);
  std::set<std::pair<int, int>> ids;
  for (const auto& e : table) {
    EXPECT_TRUE(ids.insert({e.vendor_id, e.product_id}).second) << e.name << ": duplicate id";
    EXPECT_NE(find_protocol(e.protocol), nullptr) << e.name;
    if (!e.vendor_protocol.empty()) { EXPECT_NE(find_protocol(e.vendor_protocol), nullptr) << e.name; }
    // Vendor protocols have opaque descriptors: the table must give their ranges, or the
    // device must have a parameter string to read them from.
    if (e.protocol != "generic") { EXPECT_TRUE(e.x_max && e.y_max && e.pressure_max) << e.name; }
    if (!e.vendor_protocol.empty()) { EXPECT_TRUE((e.x_max && e.y_max) || e.param_string != ParamString::none) << e.name; }
    EXPECT_TRUE(is_tablet_vendor(e.vendor_id)) << e.name;
  }
  EXPECT_NE(find_device(0x28bd, 0x0042), nullptr);
  EXPECT_EQ(find_device(0x1234, 0x5678), nullptr);
}

TEST(DeviceTable, BadDataNamesTheEntry) {
  EXPECT_THROW(parse_device_table(R"({"version":1,"devices":[{"name":"x","vendor_id":"12","product_id":"0042"}]})"),
               std::runtime_error);
  EXPECT_THROW(parse_device_table(R"({"version":2,"devices":[]})"), std::runtime_error);
  try {
    parse_device_table(R"({"version":1,"devices":[{"name":"Broken","vendor_id":"28bd","product_id":"0042","init":[{"kind":"teleport"}]}]})");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("Broken"), std::string::npos);
  }
}
