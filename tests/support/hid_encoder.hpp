// Input reports built from a report descriptor, for tests: a walk of the descriptor's
// items written here on its own (HID 1.11 §6.2.2: main, global and local items; push and
// pop; collections), independent of the decoder's parser in hid/src/descriptor.cpp, so a
// report that a test encodes and the decoder reads back checks the decoder rather than
// agreeing with it. It lays out fields the way hid-tools' HidReport does (the kernel
// tests' encoder): a report with an ID starts at bit 8; each Variable item is one field
// per usage, the last usage repeated when the count exceeds them; a Constant item is one
// field of count × size bits; an Array item is one field of `count` slots.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace sketch::test::hidenc {

struct Field {
  std::uint32_t start = 0, size = 0, count = 1;  // bits; count > 1 for arrays only
  bool constant = false, variable = false, null_state = false;
  std::uint32_t usage = 0;                // page << 16 | id (variable items)
  std::vector<std::uint32_t> usages;      // the array's usages
  std::int64_t logical_min = 0, logical_max = 0;
  std::uint32_t application = 0, physical = 0;  // the innermost such collection's usage (0: none)
};

struct Report {
  int id = -1;  // -1: the descriptor uses no report IDs
  std::uint32_t bits = 0;
  std::uint32_t application = 0;
  std::vector<Field> fields;
  std::size_t bytes() const { return (bits + 7) / 8; }
};

// The input reports of `rdesc`, in the order their IDs first appear. Throws
// std::runtime_error on an item that runs past the end or a collection left open.
inline std::vector<Report> input_reports(std::span<const std::uint8_t> rdesc) {
  struct Globals {
    std::uint32_t page = 0, size = 0, count = 0;
    std::int64_t lmin = 0;
    std::uint32_t lmax = 0;  // as written, read once the minimum is known
    std::size_t lmax_size = 0;
    int id = -1;
  } g;
  std::vector<Globals> stack;
  std::vector<std::uint32_t> usages;
  std::uint32_t umin = 0, umax = 0;
  bool have_min = false, have_max = false;
  struct Collection {
    std::uint8_t kind;
    std::uint32_t usage;
  };
  std::vector<Collection> collections;
  std::vector<Report> reports;
  auto report = [&](int id) -> Report& {
    for (auto& r : reports)
      if (r.id == id) return r;
    Report r;
    r.id = id;
    r.bits = id >= 0 ? 8 : 0;
    reports.push_back(r);
    return reports.back();
  };
  auto full = [&](std::uint32_t u, std::size_t n) { return n <= 2 ? (g.page << 16) | u : u; };
  std::size_t i = 0;
  while (i < rdesc.size()) {
    const std::uint8_t prefix = rdesc[i];
    if (prefix == 0xfe) throw std::runtime_error("long items are not used by tablets");
    static constexpr std::size_t kSize[4] = {0, 1, 2, 4};
    const std::size_t n = kSize[prefix & 3];
    if (i + 1 + n > rdesc.size()) throw std::runtime_error("item past the end at byte " + std::to_string(i));
    std::uint32_t u = 0;
    for (std::size_t k = 0; k < n; ++k) u |= std::uint32_t(rdesc[i + 1 + k]) << (8 * k);
    std::int64_t s = u;  // the value sign-extended from its own size
    if (n == 1) s = static_cast<std::int8_t>(u);
    if (n == 2) s = static_cast<std::int16_t>(u);
    if (n == 4) s = static_cast<std::int32_t>(u);
    const std::uint8_t tag = prefix & 0xfc;
    switch (tag) {
      case 0x04: g.page = u; break;
      case 0x14: g.lmin = s; break;
      case 0x24: g.lmax = u, g.lmax_size = n; break;
      case 0x74: g.size = u; break;
      case 0x94: g.count = u; break;
      case 0x84: g.id = static_cast<int>(u); break;
      case 0xa4: stack.push_back(g); break;
      case 0xb4:
        if (stack.empty()) throw std::runtime_error("pop without push");
        g = stack.back(), stack.pop_back();
        break;
      case 0x08: usages.push_back(full(u, n)); break;
      case 0x18: umin = full(u, n), have_min = true; break;
      case 0x28: umax = full(u, n), have_max = true; break;
      case 0xa0: {  // Collection: its usage is the first pending one
        collections.push_back({static_cast<std::uint8_t>(u), usages.empty() ? 0 : usages.front()});
        usages.clear(), have_min = have_max = false;
        break;
      }
      case 0xc0:
        if (collections.empty()) throw std::runtime_error("end collection without collection");
        collections.pop_back();
        break;
      case 0x80: case 0x90: case 0xb0: {  // Input, Output, Feature
        if (tag == 0x80) {
          Report& r = report(g.id);
          Field f;
          f.size = g.size;
          f.constant = u & 0x01, f.variable = u & 0x02, f.null_state = u & 0x40;
          f.logical_min = g.lmin;
          // The maximum is signed when the minimum is negative, unsigned otherwise (the
          // kernel's hid_parser_global: 0x25 0xFF after a minimum of 0 is 255).
          f.logical_max = g.lmax;
          if (g.lmin < 0) {
            if (g.lmax_size == 1) f.logical_max = static_cast<std::int8_t>(g.lmax);
            if (g.lmax_size == 2) f.logical_max = static_cast<std::int16_t>(g.lmax);
            if (g.lmax_size == 4) f.logical_max = static_cast<std::int32_t>(g.lmax);
          }
          for (auto it = collections.rbegin(); it != collections.rend(); ++it) {
            if (it->kind == 0x01 && !f.application) f.application = it->usage;
            if (it->kind == 0x00 && !f.physical && !f.application) f.physical = it->usage;
          }
          if (!r.application) r.application = f.application;
          if (f.constant) {
            f.start = r.bits, f.size = g.size * g.count;
            r.bits += f.size;
            r.fields.push_back(f);
          } else if (f.variable) {
            std::uint32_t next = umin;
            for (std::uint32_t k = 0; k < g.count; ++k) {
              Field v = f;
              if (have_min && have_max) {
                v.usage = next;
                if (next < umax) ++next;
              } else if (!usages.empty()) {
                v.usage = usages[std::min<std::size_t>(k, usages.size() - 1)];
              }
              v.start = r.bits;
              r.bits += g.size;
              r.fields.push_back(v);
            }
          } else {
            f.count = g.count;
            if (have_min && have_max)
              for (std::uint32_t k = umin; k <= umax; ++k) f.usages.push_back(k);
            else
              f.usages = usages;
            f.start = r.bits;
            r.bits += g.size * g.count;
            r.fields.push_back(f);
          }
        }
        usages.clear(), have_min = have_max = false;
        break;
      }
      default: break;  // physical range, units, strings, designators: layout only
    }
    i += 1 + n;
  }
  if (!collections.empty()) throw std::runtime_error("a collection is left open");
  return reports;
}

// `v` into bits [start, start + size) of `r`, least significant bit first (HID 1.11
// §5.8: fields are packed little-endian); a negative value in two's complement.
inline void put_bits(std::vector<std::uint8_t>& r, std::uint32_t start, std::uint32_t size, std::int64_t v) {
  const auto bits = static_cast<std::uint64_t>(v);
  for (std::uint32_t k = 0; k < size; ++k) {
    const std::uint32_t bit = start + k;
    if (bit / 8 >= r.size()) return;
    const auto mask = static_cast<std::uint8_t>(1u << (bit % 8));
    if ((bits >> k) & 1u)
      r[bit / 8] |= mask;
    else
      r[bit / 8] &= static_cast<std::uint8_t>(~mask);
  }
}

// The report with each variable field set to value(usage); constant fields and arrays 0.
inline std::vector<std::uint8_t> encode(const Report& r, const std::function<std::int64_t(std::uint32_t)>& value) {
  std::vector<std::uint8_t> out(r.bytes(), 0);
  if (r.id >= 0) out[0] = static_cast<std::uint8_t>(r.id);
  for (const Field& f : r.fields)
    if (f.variable && !f.constant) put_bits(out, f.start, f.size, value(f.usage));
  return out;
}

// The first input report whose innermost application collection has usage `application`.
inline const Report* find_report(const std::vector<Report>& reports, std::uint32_t application) {
  for (const auto& r : reports)
    if (r.application == application) return &r;
  return nullptr;
}

}  // namespace sketch::test::hidenc
