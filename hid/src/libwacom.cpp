#include "hid/libwacom.hpp"

extern "C" {  // libwacom.h has no C++ guards
#include <libwacom/libwacom.h>
}

#include <mutex>

namespace sketch::hid {

std::optional<LibwacomInfo> libwacom_lookup(std::uint16_t vid, std::uint16_t pid) {
  // The database is loaded once (it reads a few hundred files).
  static std::mutex mu;
  static WacomDeviceDatabase* db = nullptr;
  static bool tried = false;
  std::lock_guard<std::mutex> lock(mu);
  if (!tried) {
    tried = true;
    db = libwacom_database_new();
  }
  if (!db) return std::nullopt;
  WacomError* err = libwacom_error_new();
  WacomDevice* dev = libwacom_new_from_usbid(db, vid, pid, err);
  libwacom_error_free(&err);
  if (!dev) return std::nullopt;
  LibwacomInfo info;
  if (const char* n = libwacom_get_name(dev)) info.name = n;
  info.width_mm = libwacom_get_width(dev) * 25.4;  // libwacom sizes are in inches
  info.height_mm = libwacom_get_height(dev) * 25.4;
  info.buttons = libwacom_get_num_buttons(dev);
  info.rings = (libwacom_has_ring(dev) ? 1 : 0) + (libwacom_has_ring2(dev) ? 1 : 0);
  info.strips = libwacom_get_num_strips(dev);
  libwacom_destroy(dev);
  return info;
}

}  // namespace sketch::hid
