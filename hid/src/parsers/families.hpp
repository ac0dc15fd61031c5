// What the parser families share (private to hid/src/parsers): byte helpers, the result
// constructors, the vendor-protocol base class and each family's factories, which the
// registry (registry.cpp) lists.
#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include "hid/parser.hpp"

namespace sketch::hid::parsers {

inline std::uint32_t le16(std::span<const std::uint8_t> d, std::size_t i) { return d[i] | (std::uint32_t(d[i + 1]) << 8); }
inline std::uint32_t be16(std::span<const std::uint8_t> d, std::size_t i) { return (std::uint32_t(d[i]) << 8) | d[i + 1]; }
inline std::int8_t s8(std::uint8_t v) { return static_cast<std::int8_t>(v); }

constexpr ReportResult kPen{ReportKind::pen, ""};
inline ReportResult other(const char* why) { return {ReportKind::other, why}; }
inline ReportResult malformed(const char* why) { return {ReportKind::malformed, why}; }

// The ranges the device table gives (quirks win), over `r`.
PenRanges table_ranges(const DeviceEntry* entry, PenRanges r);

// A vendor protocol: its reports carry no ranges, so they come from the device table or a
// parameter string; the registry entry gives the report IDs and the shortest report.
class VendorParser : public PenParser {
 public:
  VendorParser(const Protocol& protocol, PenRanges r) : protocol_(protocol), r_(std::move(r)) {}
  PenRanges native_ranges() const final { return r_; }
  const char* protocol() const final { return protocol_.name.data(); }

 protected:
  // The checks every vendor report passes first: not empty, one of the protocol's pen
  // report IDs (else "not a pen report"), at least its shortest length. kPen when it may
  // be parsed.
  ReportResult check(std::span<const std::uint8_t> d) const;
  bool is_pen_id(std::uint8_t id) const;

  const Protocol& protocol_;
  PenRanges r_;
};

template <class Parser>
std::unique_ptr<PenParser> make(const Protocol& p, const PenRanges& r) {
  return std::make_unique<Parser>(p, r);
}

// generic.cpp: the descriptor-driven parser; nullptr when the descriptor has no pen report.
std::unique_ptr<PenParser> make_generic(ReportDescriptor descriptor, const DeviceEntry* entry);

// Each family's parsers (registry.cpp names them).
std::unique_ptr<PenParser> make_wacom_bpt(const Protocol&, const PenRanges&);
std::unique_ptr<PenParser> make_wacom_intuos(const Protocol&, const PenRanges&);
std::unique_ptr<PenParser> make_wacom_graphire(const Protocol&, const PenRanges&);
std::unique_ptr<PenParser> make_wacom_penpartner(const Protocol&, const PenRanges&);
std::unique_ptr<PenParser> make_huion_v1(const Protocol&, const PenRanges&);
std::unique_ptr<PenParser> make_huion_v2(const Protocol&, const PenRanges&);
std::unique_ptr<PenParser> make_xppen_v2(const Protocol&, const PenRanges&);

}  // namespace sketch::hid::parsers
