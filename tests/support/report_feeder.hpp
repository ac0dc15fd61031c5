// One device's decoder fed report by report, 5 ms apart, as the kernel's tests send them
// (tests/hid/kernel_*_test.cpp): throws when no decoder fits the device.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "hid/decode.hpp"

namespace sketch::test {

class ReportFeeder {
 public:
  explicit ReportFeeder(const hid::DeviceDescription& d) {
    std::string why;
    dec_ = hid::DeviceDecoder::create(d, 1, {}, why);
    if (!dec_) throw std::runtime_error("no decoder: " + why);
  }
  // The events one report makes.
  std::vector<TabletEvent> feed(const std::vector<std::uint8_t>& r) {
    std::vector<TabletEvent> out;
    t_ += 5000;
    dec_->feed(r, t_, out);
    return out;
  }

 private:
  std::unique_ptr<hid::DeviceDecoder> dec_;
  std::int64_t t_ = 0;
};

}  // namespace sketch::test
