#include "settings.hpp"

#include <sys/inotify.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "log.hpp"

namespace sketch::daemon {

SettingsStore::SettingsStore(Loop* loop, std::string dir) : dir_(std::move(dir)), loop_(loop) {
  if (!loop_) return;
  fd_ = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (fd_ < 0) return;
  // Editors write a new file and rename it over the old one (IN_MOVED_TO), or write in
  // place (IN_CLOSE_WRITE); a removed file brings back the defaults.
  if (::inotify_add_watch(fd_, dir_.c_str(), IN_CLOSE_WRITE | IN_MOVED_TO | IN_DELETE | IN_MOVED_FROM) < 0) {
    ::close(fd_);
    fd_ = -1;
    return;
  }
  loop_->add(fd_, EPOLLIN, [this](std::uint32_t) { on_inotify(); });
}

SettingsStore::~SettingsStore() {
  if (fd_ < 0) return;
  loop_->remove(fd_);
  ::close(fd_);
}

SettingsStore::File& SettingsStore::load(const std::string& path) {
  File& f = files_[path];
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  std::string error;
  if (!in) {
    error = "cannot read it";
  } else {
    try {
      f.good = hid::parse_settings(text.str());
      f.ever_good = true;
    } catch (const std::invalid_argument& e) {
      error = e.what();
    }
  }
  if (!error.empty() && error != f.error)
    log("settings {}: {}; {}", path, error, f.ever_good ? "keeping the last good settings" : "using the defaults");
  f.error = error;
  return f;
}

hid::PenSettings SettingsStore::for_device(std::uint16_t vid, std::uint16_t pid) {
  const auto path = hid::settings_file(dir_, vid, pid);
  if (!path) return {};
  auto it = files_.find(*path);
  const File& f = it != files_.end() ? it->second : load(*path);
  return f.ever_good ? f.good : hid::PenSettings{};
}

std::string SettingsStore::describe(std::uint16_t vid, std::uint16_t pid) {
  const auto path = hid::settings_file(dir_, vid, pid);
  if (!path) return fmt::format("defaults (no {:04x}-{:04x}.json or default.json in {})", vid, pid, dir_);
  const hid::PenSettings s = for_device(vid, pid);
  const File& f = files_[*path];
  if (!f.error.empty())
    return fmt::format("{} is bad ({}); {} {}", *path, f.error, f.ever_good ? "keeping" : "defaults:",
                       hid::settings_json(s));
  return fmt::format("from {}: {}", *path, hid::settings_json(s));
}

void SettingsStore::on_inotify() {
  alignas(inotify_event) char buf[4096];
  while (::read(fd_, buf, sizeof buf) > 0) {
  }
  // Read every file again that a device uses (the others are read when one appears).
  for (auto it = files_.begin(); it != files_.end();) {
    std::error_code ec;
    if (std::filesystem::exists(it->first, ec)) load((it++)->first);
    else it = files_.erase(it);  // gone: the next lookup finds default.json or the defaults
  }
  if (on_change) on_change();
}

}  // namespace sketch::daemon
