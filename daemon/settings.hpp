// The tablets' settings files (hid/settings.hpp) as the daemon keeps them: read when a
// device appears, read again when the folder changes (inotify, no restart), and a bad
// file gets one log line naming the line and the key while the last good settings stay.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "hid/settings.hpp"
#include "loop.hpp"

namespace sketch::daemon {

class SettingsStore {
 public:
  // Watches `dir` (when it exists) on `loop`; `loop` may be null (sketchd --list).
  SettingsStore(Loop* loop, std::string dir);
  ~SettingsStore();
  SettingsStore(const SettingsStore&) = delete;
  SettingsStore& operator=(const SettingsStore&) = delete;

  // The settings in force for a device: its file's, the last good ones of a file that
  // went bad, or the defaults.
  hid::PenSettings for_device(std::uint16_t vendor_id, std::uint16_t product_id);
  // "from FILE: {json}", "FILE is bad (…), keeping …", or "defaults (no FILE or default.json in DIR)".
  std::string describe(std::uint16_t vendor_id, std::uint16_t product_id);
  const std::string& dir() const { return dir_; }

  // Called after a file in the folder changed, so that open devices take the new settings.
  std::function<void()> on_change;

 private:
  struct File {
    hid::PenSettings good;  // the last settings that parsed
    bool ever_good = false;
    std::string error;      // the current error ("" when it parses)
  };
  File& load(const std::string& path);
  void on_inotify();

  std::string dir_;
  Loop* loop_ = nullptr;
  int fd_ = -1;
  std::map<std::string, File> files_;
};

}  // namespace sketch::daemon
