#include "hid/descriptor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace sketch::hid {

std::uint32_t wacom_equivalent_usage(std::uint32_t u) {
  // linuxwacom/input-wacom wacom_wac.c wacom_equivalent_usage().
  if ((u & 0xffff0000u) != 0xff0d0000u) return u;
  if (u == usages::wacom_sense) return u;
  const std::uint32_t id = u & 0xffffu;
  if ((id & 0xff00u) == 0x0000u) return usage(0x0d, static_cast<std::uint16_t>(id & 0xff));
  if ((id & 0xff00u) == 0x0100u) return usage(0x01, static_cast<std::uint16_t>(id & 0xff));
  return u;
}

std::optional<std::int64_t> Field::extract(std::span<const std::uint8_t> data,
                                           std::size_t data_offset) const {
  if (bit_size == 0 || bit_size > 32) return std::nullopt;
  const std::size_t first_bit = data_offset * 8 + bit_offset;
  const std::size_t last_bit = first_bit + bit_size;  // exclusive
  if (last_bit > data.size() * 8) return std::nullopt;
  const std::size_t first_byte = first_bit / 8, end_byte = (last_bit + 7) / 8;
  std::uint64_t acc = 0;
  for (std::size_t i = first_byte; i < end_byte; ++i)
    acc |= std::uint64_t(data[i]) << (8 * (i - first_byte));
  acc >>= (first_bit % 8);
  std::uint64_t v = acc & ((std::uint64_t(1) << bit_size) - 1);
  if (is_signed && (v >> (bit_size - 1)) & 1) return static_cast<std::int64_t>(v) - (std::int64_t(1) << bit_size);
  return static_cast<std::int64_t>(v);
}

std::optional<double> Field::physical_extent_mm() const {
  // Unit: nibble 0 = system (1 SI linear → cm, 3 English linear → inch), nibble 1 =
  // length exponent. Only plain length (exponent 1, nothing else) gives millimetres.
  const std::uint32_t system = unit & 0xf, length = (unit >> 4) & 0xf, rest = unit >> 8;
  if (rest != 0 || length != 1) return std::nullopt;
  double per_unit_mm;
  if (system == 1)
    per_unit_mm = 10.0;
  else if (system == 3)
    per_unit_mm = 25.4;
  else
    return std::nullopt;
  const double span = static_cast<double>(physical_max - physical_min);
  if (span <= 0) return std::nullopt;
  return span * std::pow(10.0, unit_exponent) * per_unit_mm;
}

const ReportInfo* ReportDescriptor::report(std::uint8_t id, ReportType type) const {
  for (const auto& r : reports)
    if (r.id == id && r.type == type) return &r;
  return nullptr;
}

const Field* ReportDescriptor::find(std::uint8_t report_id, std::uint32_t u, ReportType type) const {
  for (const auto& f : fields)
    if (f.report_id == report_id && f.type == type && f.usage == u) return &f;
  return nullptr;
}

namespace {

struct Globals {
  std::uint16_t usage_page = 0;
  std::int64_t logical_min = 0, logical_max = 0, physical_min = 0, physical_max = 0;
  std::int8_t unit_exponent = 0;
  std::uint32_t unit = 0;
  std::uint32_t report_size = 0, report_count = 0;
  std::uint8_t report_id = 0;
};

struct Collection {
  std::uint8_t kind;
  std::uint32_t usage;
};

std::int64_t sign_extend(std::uint32_t v, int bytes) {
  if (bytes == 0) return 0;
  const int bits = 8 * bytes;
  if (bits == 32) return static_cast<std::int32_t>(v);
  const std::uint32_t sign = 1u << (bits - 1);
  return (v & sign) ? static_cast<std::int64_t>(v) - (std::int64_t(1) << bits) : v;
}

}  // namespace

Result<ReportDescriptor> parse_descriptor(std::span<const std::uint8_t> d) {
  ReportDescriptor out;
  Globals g;
  std::vector<Globals> stack;
  std::vector<Collection> collections;
  std::vector<std::uint32_t> local_usages;
  // Plain values with flags: GCC 12 misreads std::optional here (-Wmaybe-uninitialized).
  std::uint32_t usage_min = 0, usage_max = 0;
  bool has_usage_min = false, has_usage_max = false;
  std::map<std::pair<std::uint8_t, ReportType>, std::uint32_t> offsets;
  std::size_t pos = 0;

  auto clear_locals = [&] {
    local_usages.clear();
    has_usage_min = has_usage_max = false;
  };
  auto err = [&](std::size_t at, std::string why) -> Result<ReportDescriptor> {
    return ParseError{at, std::move(why)};
  };

  while (pos < d.size()) {
    const std::size_t item_at = pos;
    const std::uint8_t prefix = d[pos++];
    if (prefix == 0xfe) {  // long item: bDataSize, bLongItemTag, data (HID 6.2.2.3)
      if (pos + 2 > d.size()) return err(item_at, "truncated long item");
      const std::size_t size = d[pos];
      pos += 2;
      if (pos + size > d.size()) return err(item_at, "truncated long item data");
      pos += size;
      continue;
    }
    const int size_code = prefix & 3;
    const int nbytes = size_code == 3 ? 4 : size_code;
    const int type = (prefix >> 2) & 3, tag = prefix >> 4;
    if (pos + static_cast<std::size_t>(nbytes) > d.size())
      return err(item_at, fmt::format("truncated item 0x{:02x}: needs {} data bytes", prefix, nbytes));
    std::uint32_t u = 0;
    for (int i = 0; i < nbytes; ++i) u |= std::uint32_t(d[pos + i]) << (8 * i);
    pos += nbytes;
    const std::int64_t s = sign_extend(u, nbytes);

    if (type == 0) {  // Main
      switch (tag) {
        case 0x8:    // Input
        case 0x9:    // Output
        case 0xb: {  // Feature
          const ReportType rt = tag == 0x8 ? ReportType::input : tag == 0x9 ? ReportType::output : ReportType::feature;
          const bool constant = u & 1, variable = u & 2, relative = u & 4;
          if (g.report_count > 65536) return err(item_at, fmt::format("Report Count {} is implausible", g.report_count));
          if (g.report_size > 65536) return err(item_at, fmt::format("Report Size {} is implausible", g.report_size));
          std::vector<std::uint32_t> us = local_usages;
          if (has_usage_min && has_usage_max) {
            if (usage_max < usage_min) return err(item_at, "Usage Maximum below Usage Minimum");
            const std::uint32_t span = std::min<std::uint32_t>(usage_max - usage_min, 65536);
            for (std::uint32_t k = 0; k <= span; ++k) us.push_back(usage_min + k);
          }
          std::uint32_t& offset = offsets[{g.report_id, rt}];
          const std::uint64_t total = std::uint64_t(g.report_size) * g.report_count;
          if (offset + total > 8 * 65536) return err(item_at, "report longer than 64 KiB");
          if (!constant && g.report_size > 0) {
            std::uint32_t app = 0, phys = 0;
            for (const auto& c : collections) {
              if (c.kind == 1) app = c.usage;
              else phys = c.usage;
            }
            for (std::uint32_t i = 0; i < g.report_count; ++i) {
              Field f;
              f.type = rt;
              f.report_id = g.report_id;
              f.bit_offset = offset + i * g.report_size;
              f.bit_size = static_cast<std::uint16_t>(g.report_size);
              f.constant = false;
              f.variable = variable;
              f.relative = relative;
              if (!us.empty()) f.usage = variable ? us[std::min<std::size_t>(i, us.size() - 1)] : us.front();
              f.logical_min = g.logical_min;
              f.logical_max = g.logical_max;
              f.is_signed = g.logical_min < 0;
              if (g.physical_min == 0 && g.physical_max == 0) {
                f.physical_min = g.logical_min;
                f.physical_max = g.logical_max;
              } else {
                f.physical_min = g.physical_min;
                f.physical_max = g.physical_max;
              }
              f.unit = g.unit;
              f.unit_exponent = g.unit_exponent;
              f.application = app;
              f.physical = phys;
              out.fields.push_back(f);
            }
          }
          offset += static_cast<std::uint32_t>(total);
          clear_locals();
          break;
        }
        case 0xa:  // Collection
          if (collections.size() > 64) return err(item_at, "collections nested deeper than 64");
          collections.push_back({static_cast<std::uint8_t>(u & 0xff),
                                 local_usages.empty() ? (has_usage_min ? usage_min : 0) : local_usages.front()});
          clear_locals();
          break;
        case 0xc:  // End Collection
          if (collections.empty()) return err(item_at, "End Collection without Collection");
          collections.pop_back();
          clear_locals();
          break;
        default:
          return err(item_at, fmt::format("unknown main item tag 0x{:x}", tag));
      }
    } else if (type == 1) {  // Global
      switch (tag) {
        case 0x0: g.usage_page = static_cast<std::uint16_t>(u); break;
        case 0x1: g.logical_min = s; break;
        // A maximum is signed only when its minimum is (linux hid-core.c hid_parser_global).
        case 0x2: g.logical_max = g.logical_min < 0 ? s : std::int64_t(u); break;
        case 0x3: g.physical_min = s; break;
        case 0x4: g.physical_max = g.physical_min < 0 ? s : std::int64_t(u); break;
        case 0x5:  // Unit Exponent: a 4-bit two's complement nibble (HID 6.2.2.7)
          g.unit_exponent = static_cast<std::int8_t>(u <= 15 ? (u >= 8 ? int(u) - 16 : int(u)) : s);
          break;
        case 0x6: g.unit = u; break;
        case 0x7: g.report_size = u; break;
        case 0x8:
          if (u == 0 || u > 255) return err(item_at, fmt::format("Report ID {} is invalid", u));
          g.report_id = static_cast<std::uint8_t>(u);
          out.uses_report_ids = true;
          break;
        case 0x9: g.report_count = u; break;
        case 0xa:
          if (stack.size() >= 64) return err(item_at, "Push nested deeper than 64");
          stack.push_back(g);
          break;
        case 0xb:
          if (stack.empty()) return err(item_at, "Pop without Push");
          g = stack.back();
          stack.pop_back();
          break;
        default:
          return err(item_at, fmt::format("unknown global item tag 0x{:x}", tag));
      }
    } else if (type == 2) {  // Local
      auto extended = [&](std::uint32_t v) {
        return nbytes == 4 ? v : (std::uint32_t(g.usage_page) << 16) | (v & 0xffff);
      };
      switch (tag) {
        case 0x0: local_usages.push_back(extended(u)); break;
        case 0x1: usage_min = extended(u), has_usage_min = true; break;
        case 0x2: usage_max = extended(u), has_usage_max = true; break;
        default: break;  // designators, strings, delimiters: irrelevant to the data
      }
    } else {
      return err(item_at, fmt::format("reserved item type in prefix 0x{:02x}", prefix));
    }
  }
  if (!collections.empty()) return err(d.size(), fmt::format("{} collection(s) not closed", collections.size()));
  for (const auto& [key, bits] : offsets) out.reports.push_back({key.first, key.second, bits});
  return out;
}

std::vector<PenFields> find_pen_reports(const ReportDescriptor& desc) {
  std::vector<PenFields> pens;
  for (const ReportInfo& r : desc.reports) {
    if (r.type != ReportType::input) continue;
    PenFields p;
    p.report_id = r.id;
    for (const Field& f : desc.fields) {
      if (f.report_id != r.id || f.type != ReportType::input || !f.variable) continue;
      const std::uint32_t u = wacom_equivalent_usage(f.usage);
      auto take = [&](const Field*& slot) {
        if (!slot) slot = &f;
      };
      switch (u) {
        case usages::x: take(p.x); break;
        case usages::y: take(p.y); break;
        case usages::tip_pressure: take(p.pressure); break;
        case usages::in_range: take(p.in_range); break;
        case usages::tip_switch: take(p.tip); break;
        case usages::barrel: take(p.barrel); break;
        case usages::secondary_barrel: take(p.secondary_barrel); break;
        case usages::secondary_tip: take(p.secondary_tip); break;
        case usages::eraser: take(p.eraser); break;
        case usages::invert: take(p.invert); break;
        case usages::x_tilt: take(p.x_tilt); break;
        case usages::y_tilt: take(p.y_tilt); break;
        case usages::twist: take(p.twist); break;
        case usages::serial: take(p.serial); break;
        case usages::serial_hi: take(p.serial_hi); break;
        case usages::tool_type: take(p.tool_type); break;
        case usages::z: take(p.z); break;
        case usages::wacom_sense: take(p.sense); break;
        case usages::button1: take(p.button1); break;
        case usages::button2: take(p.button2); break;
        case usages::button3: take(p.button3); break;
        default: break;
      }
      const std::uint32_t app = wacom_equivalent_usage(f.application);
      if ((app >> 16) == 0x0d) p.in_digitizer = true;
      // Touch is not a pen: finger collections, touch screens and touch pads.
      const std::uint32_t phys = wacom_equivalent_usage(f.physical);
      if (phys == usage(0x0d, 0x22) || app == usage(0x0d, 0x04) || app == usage(0x0d, 0x05))
        p.is_touch = true;
    }
    if (p.x && p.y && (p.tip || p.pressure) && !p.is_touch) pens.push_back(p);
  }
  std::stable_sort(pens.begin(), pens.end(),
                   [](const PenFields& a, const PenFields& b) { return a.in_digitizer > b.in_digitizer; });
  return pens;
}

std::vector<PadFields> find_pad_reports(const ReportDescriptor& desc) {
  std::vector<PadFields> pads;
  const auto pens = find_pen_reports(desc);
  constexpr std::uint32_t function_keys = usage(0x0d, 0x39), wacom_function_keys = 0xff0d0039;
  auto in_function_keys = [&](const Field& f) {
    for (std::uint32_t c : {f.application, f.physical})
      if (c == function_keys || c == wacom_function_keys) return true;
    return false;
  };
  for (const ReportInfo& r : desc.reports) {
    if (r.type != ReportType::input) continue;
    if (std::any_of(pens.begin(), pens.end(), [&](const PenFields& p) { return p.report_id == r.id; })) continue;
    PadFields p;
    p.report_id = r.id;
    // Buttons as hid-wacom numbers them (wacom_wac_pad_usage_mapping): ExpressKeys
    // (0910-091f) and the Home/Up/Down/Left/Right/Center buttons (0990-0995) in the
    // descriptor's order, BTN_0 on; then the keys it gives a key code of their own (touch
    // on/off, control panel, on-screen keyboard, button config: 0981-0983, 0986).
    std::vector<const Field*> named;
    for (const Field& f : desc.fields) {
      if (f.report_id != r.id || f.type != ReportType::input || !f.variable || f.constant || f.bit_size == 0 ||
          f.bit_size > 32)
        continue;
      const std::uint32_t u = f.usage;
      const bool wacom_key = (u >= 0xff0d0910 && u <= 0xff0d091f) || (u >= 0xff0d0990 && u <= 0xff0d0995);
      const bool wacom_named = (u >= 0xff0d0981 && u <= 0xff0d0983) || u == 0xff0d0986;
      if (f.bit_size == 1 && wacom_named) {
        named.push_back(&f);
      } else if (f.bit_size == 1 && (wacom_key || ((u >> 16) == 0x09 && in_function_keys(f)))) {
        if (p.buttons.size() < 32) p.buttons.push_back(&f);
      } else if (u == 0xff0d0138 || (u == usage(0x01, 0x38) && in_function_keys(f))) {
        if (!p.ring) p.ring = &f;
      } else if (u == 0xff0d0139) {
        if (!p.ring_status) p.ring_status = &f;
      } else if (u == 0xff0d0136) {
        if (!p.strip) p.strip = &f;
      } else if (u == 0xff0d0137) {  // TouchStrip2: the second strip (hid-wacom's ABS_RY)
        if (!p.strip2) p.strip2 = &f;
      }
    }
    for (const Field* f : named)
      if (p.buttons.size() < 32) p.buttons.push_back(f);
    if (!p.empty()) pads.push_back(std::move(p));
  }
  return pads;
}

}  // namespace sketch::hid
