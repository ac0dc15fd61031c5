// Live tablets: enumeration with hidapi (hidraw backend), reading the hidraw nodes in the
// epoll loop, hotplug through a libudev monitor, vendor initialization (libusb for string
// descriptors, hidapi for output/feature reports), and recording to hid-recorder traces.
#pragma once

#include <future>
#include <thread>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "hid/decode.hpp"
#include "log.hpp"
#include "loop.hpp"
#include "publisher.hpp"

struct udev;
struct udev_monitor;

namespace sketch::daemon {

class SettingsStore;

struct LiveOptions {
  std::string record_dir;  // empty: no recording
  bool verbose = false;
  SettingsStore* settings = nullptr;  // the tablets' settings files (none: defaults)
};

// What enumeration found, for --list and for opening: one hidraw node of a tablet.
struct Candidate {
  std::string path, name;
  std::uint16_t vendor_id = 0, product_id = 0;
  int interface = -1;
  hid::DeviceDescription description;  // ids, descriptor and the identifying strings read
  const hid::DeviceEntry* entry = nullptr;  // the table entry it matched, if any
  std::string match;                         // why that entry (ids, strings), or why none
  std::string libwacom;                      // libwacom's name for it, if libwacom knows it
  hid::InterfaceVerdict pen;                 // whether this node carries the pen, and why
  bool openable = false;
  std::string problem;  // why it cannot be used
};

std::vector<Candidate> enumerate_tablets();

class LiveDevices {
 public:
  LiveDevices(Loop& loop, Publisher& publisher, LiveOptions options, int& next_device_id);
  ~LiveDevices();
  void scan();  // opens every tablet not yet open (on the loop: at start-up)
  // Ends open strokes and reports every device removed (shutdown).
  void stop(StrokeEndReason why);
  std::size_t open_devices() const { return devices_.size(); }
  // Every open device takes its settings again (the files changed).
  void apply_settings();

 private:
  struct Open;
  // What a device's vendor initialization gave (strings) and what of it failed.
  struct InitResult {
    std::map<int, std::vector<std::uint8_t>> strings;
    std::string string_problem;
    std::vector<std::string> failed;  // "feature", "output": the reports the device refused
  };
  struct Pending {
    Candidate candidate;
    std::future<InitResult> done;
    std::thread worker;
  };
  static bool needs_init(const Candidate& c);
  static InitResult vendor_init(const Candidate& c);
  void on_init_done();
  // A hotplug's scan: the enumeration (sysfs, udev, libusb string descriptors, each node
  // opened once) runs off the loop, as the vendor inits do — on a slow or loaded machine
  // it takes long enough for the tablets already open to fill their kernel queues.
  void scan_off_loop();
  void open_candidates(std::vector<Candidate> found);
  void finish_open(Candidate c, InitResult init);
  void on_readable(const std::string& path, bool all);
  void close_device(const std::string& path, StrokeEndReason why);

  Loop& loop_;
  Publisher& pub_;
  LiveOptions opt_;
  int& next_id_;
  std::map<std::string, std::unique_ptr<Open>> devices_;
  std::map<std::string, Pending> pending_;  // nodes whose vendor init runs off the loop
  std::future<std::vector<Candidate>> scanning_;  // a hotplug's enumeration under way
  std::thread scanner_;
  bool scan_again_ = false;                  // a hotplug came while it ran
  int wake_fd_ = -1;                         // eventfd: an init or a scan finished
  struct udev* udev_ = nullptr;
  struct udev_monitor* monitor_ = nullptr;
  std::set<std::string> unopenable_;  // told once that they cannot be opened
  std::set<std::string> skipped_;     // nodes that are not the pen, told once (verbose)
  RateLimitedLog bugs_;                // device bugs, one message a minute per device
  RateLimitedLog overruns_{10'000'000};  // a device's kernel queue overflowed, one message in 10 s
};

}  // namespace sketch::daemon
