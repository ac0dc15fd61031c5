// The parser sketchd would make for a device: the protocol forced by name (or "" for the
// table's and the descriptor's choice), the ids looked up in the device table, the
// descriptor when there is one. Fails the test when none fits.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hid/parser.hpp"

namespace sketch::test {

inline std::unique_ptr<hid::PenParser> parser_for(const std::string& protocol,
                                                  std::uint16_t vid = 0, std::uint16_t pid = 0,
                                                  std::vector<std::uint8_t> desc = {}) {
  std::string why;
  auto p = hid::make_pen_parser(hid::find_device(vid, pid), desc, !desc.empty(), protocol, why);
  EXPECT_TRUE(p) << why;
  return p;
}

}  // namespace sketch::test
