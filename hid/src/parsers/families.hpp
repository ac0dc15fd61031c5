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
inline std::uint32_t le24(std::span<const std::uint8_t> d, std::size_t i) { return le16(d, i) | (std::uint32_t(d[i + 2]) << 16); }

constexpr ReportResult kPen{ReportKind::pen, ""};
inline ReportResult other(const char* why) { return {ReportKind::other, why}; }
inline ReportResult malformed(const char* why) { return {ReportKind::malformed, why}; }

// The ranges the device table gives (quirks win), over `r`.
PenRanges table_ranges(const DeviceEntry* entry, PenRanges r);

// A vendor protocol: its reports carry no ranges, so they come from the device table or a
// parameter string; the registry entry gives the report IDs and the shortest report.
class VendorParser : public PenParser {
 public:
  VendorParser(const Protocol& protocol, PenRanges r, Quirks q)
      : protocol_(protocol), r_(std::move(r)), quirks_(std::move(q)) {}
  PenRanges native_ranges() const final { return r_; }
  const char* protocol() const final { return protocol_.name.data(); }

 protected:
  // The checks every vendor report passes first: not empty, one of the protocol's pen
  // report IDs (else "not a pen report"; a protocol without IDs takes any), at least its
  // shortest length. kPen when it may be parsed.
  ReportResult check(std::span<const std::uint8_t> d) const;
  bool is_pen_id(std::uint8_t id) const;
  // A frame is done: reports the device table gives a scale of their own get it, and
  // the result is returned.
  ReportResult done(std::span<const std::uint8_t> d, const PenFrame& f, PenFrame& out) const;

  const Protocol& protocol_;
  PenRanges r_;
  Quirks quirks_;
};

// A Wacom touch ring's logical value `v` of [lmin, lmax] as hid-wacom reports it
// (Quirks::ring_reversed, ring_origin), as a position of [0, lmax - lmin].
std::int32_t wacom_ring_position(std::int64_t v, std::int64_t lmin, std::int64_t lmax, const Quirks& q);

// "Once seen" in-range bits: firmware that has the bit sets it on every report in range;
// firmware without one never sets it (then every report is in range).
class BitOnceSeen {
 public:
  bool in_range(bool bit) {
    seen_ = seen_ || bit;
    return bit || !seen_;
  }

 private:
  bool seen_ = false;
};

template <class Parser>
std::unique_ptr<PenParser> make(const Protocol& p, const PenRanges& r, const Quirks& q) {
  return std::make_unique<Parser>(p, r, q);
}

// generic.cpp: the descriptor-driven parser; nullptr when the descriptor has no pen report.
std::unique_ptr<PenParser> make_generic(ReportDescriptor descriptor, const DeviceEntry* entry);
// The same for the table's pen_descriptor: reports of IDs it does not declare are another
// interface's (ReportKind::other), not malformed.
std::unique_ptr<PenParser> make_generic_from_table(ReportDescriptor descriptor, const DeviceEntry* entry);
// frame.cpp: the pad's emulated controls (keys, buttons, a wheel) read by the descriptor;
// nullptr when it has none. Its parse() only ever gives pad frames.
std::unique_ptr<PenParser> make_frame(ReportDescriptor descriptor, const DeviceEntry* entry);

// Each family's parsers (registry.cpp names them).
using Factory = std::unique_ptr<PenParser> (*)(const Protocol&, const PenRanges&, const Quirks&);
// wacom.cpp
extern const Factory wacom_bpt, wacom_intuos, wacom_intuos_v2, wacom_intuos_v3, wacom_graphire, wacom_penpartner,
    wacom_pl, wacom_ptu, wacom_bamboo_pad;
// uclogic.cpp
extern const Factory huion_v1, huion_v2, tablet, tablet_skip1;
// xppen.cpp
extern const Factory xppen, xppen_gen2, xppen_offset_pressure, xppen_offset_aux, xencelabs;
// kye.cpp
extern const Factory kye, genius_v2, waltop, lifetec, viewsonic;
// veikk.cpp
extern const Factory veikk, veikk_tilt, veikk_v1, acepen;
// others.cpp
extern const Factory xenx, floogoo, robotpen;

}  // namespace sketch::hid::parsers
