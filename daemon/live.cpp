#include "live.hpp"
#include "recorder.hpp"
#include "settings.hpp"

#include <fcntl.h>
#include <sys/eventfd.h>
#include <hidapi/hidapi.h>
#include <libudev.h>
#include <libusb-1.0/libusb.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iterator>
#include <set>

#include "hid/libwacom.hpp"
#include "log.hpp"

namespace sketch::daemon {

namespace fs = std::filesystem;

namespace {

std::string node_name(const std::string& path) { return fs::path(path).filename().string(); }

// hidapi 0.13 (Debian 12) has no hid_get_report_descriptor: read it from sysfs, which
// holds what HIDIOCGRDESC returns.
std::optional<std::vector<std::uint8_t>> sysfs_descriptor(const std::string& path) {
  std::ifstream in("/sys/class/hidraw/" + node_name(path) + "/device/report_descriptor", std::ios::binary);
  if (!in) return std::nullopt;
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The USB bus and device numbers behind a hidraw node (…/device is the HID device, two
// levels below the USB device directory that has busnum/devnum).
std::optional<std::pair<int, int>> usb_address(const std::string& path) {
  std::error_code ec;
  fs::path dev = fs::canonical("/sys/class/hidraw/" + node_name(path) + "/device", ec);
  for (int up = 0; !ec && up < 4 && !dev.empty(); ++up, dev = dev.parent_path()) {
    std::ifstream b(dev / "busnum"), d(dev / "devnum");
    int bus = 0, num = 0;
    if (b >> bus && d >> num) return std::make_pair(bus, num);
  }
  return std::nullopt;
}

// Raw string descriptors (bLength, 0x03, payload) through libusb, in one open of the
// USB device and without detaching the kernel driver: the strings that tell models
// sharing an id apart, and the parameter strings — reading string 200 (Huion) or 100
// (UC-Logic v1) switches tablets into vendor mode, which hidraw cannot do. `problem` says
// why nothing could be read (the USB node's permissions, most often).
std::map<int, std::vector<std::uint8_t>> read_string_descriptors(int bus, int devnum, const std::vector<int>& indices,
                                                                 std::string& problem) {
  std::map<int, std::vector<std::uint8_t>> out;
  if (indices.empty()) return out;
  libusb_context* ctx = nullptr;
  if (libusb_init(&ctx) != 0) {
    problem = "libusb could not start";
    return out;
  }
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(ctx, &list);
  problem = "its USB device was not found";
  for (ssize_t i = 0; i < n; ++i) {
    if (libusb_get_bus_number(list[i]) != bus || libusb_get_device_address(list[i]) != devnum) continue;
    libusb_device_handle* h = nullptr;
    const int r = libusb_open(list[i], &h);
    if (r != 0) {
      problem = r == LIBUSB_ERROR_ACCESS
                    ? fmt::format("permission denied on /dev/bus/usb/{:03}/{:03}: install the udev rules and replug", bus, devnum)
                    : fmt::format("USB device: {}", libusb_strerror(static_cast<libusb_error>(r)));
      break;
    }
    problem.clear();
    for (int index : indices) {
      unsigned char buf[256];
      const int len = libusb_get_string_descriptor(h, static_cast<std::uint8_t>(index), 0x0409, buf, sizeof buf);
      if (len > 2) out[index] = std::vector<std::uint8_t>(buf, buf + len);
    }
    libusb_close(h);
    break;
  }
  if (list) libusb_free_device_list(list, 1);
  libusb_exit(ctx);
  return out;
}

// The strings a node's USB device gives, read once per address: every interface of one
// tablet shares them, and each libusb open costs milliseconds.
std::map<int, std::vector<std::uint8_t>> identifying_strings_of(const std::string& path, std::uint16_t vid,
                                                                std::uint16_t pid, std::string& problem) {
  const std::vector<int> wanted = hid::identifying_strings(vid, pid);
  if (wanted.empty()) return {};
  const auto addr = usb_address(path);
  if (!addr) {
    problem = "not a USB device: its strings cannot be read";
    return {};
  }
  return read_string_descriptors(addr->first, addr->second, wanted, problem);
}

}  // namespace

// Whether the entry a node matched has vendor initialization for this interface.
bool LiveDevices::needs_init(const Candidate& c) {
  if (!c.entry) return false;
  for (const hid::InitStep& step : c.entry->init)
    if (step.interface < 0 || step.interface == c.interface) return true;
  return false;
}

// The entry's vendor initialization (worker thread: talks to the device only, logs
// nothing): its parameter and identifying strings through libusb, then its feature and
// output reports through hidapi, in the table's order.
LiveDevices::InitResult LiveDevices::vendor_init(const Candidate& c) {
  InitResult r;
  std::vector<int> strings;
  for (const hid::InitStep& step : c.entry->init)
    if (step.kind == hid::InitStep::Kind::read_string && (step.interface < 0 || step.interface == c.interface))
      strings.push_back(step.string_index);
  if (!strings.empty()) {
    if (auto addr = usb_address(c.path))
      r.strings = read_string_descriptors(addr->first, addr->second, strings, r.string_problem);
    else
      r.string_problem = "not a USB device";
  }
  for (const hid::InitStep& step : c.entry->init) {
    if (step.interface >= 0 && step.interface != c.interface) continue;
    if (step.kind == hid::InitStep::Kind::read_string) continue;
    const bool feature = step.kind == hid::InitStep::Kind::feature_report;
    hid_device* h = hid_open_path(c.path.c_str());
    const int n = !h ? -1 : feature ? hid_send_feature_report(h, step.bytes.data(), step.bytes.size())
                                    : hid_write(h, step.bytes.data(), step.bytes.size());
    if (h) hid_close(h);
    if (n < 0) r.failed.push_back(feature ? "feature" : "output");
  }
  return r;
}

struct LiveDevices::Open {
  int fd = -1;
  std::string path;
  hid::DeviceDescription description;  // descriptor, ids, strings: what the decoder needs
  std::unique_ptr<hid::DeviceDecoder> decoder;
  std::unique_ptr<Recorder> record;
  std::int64_t first_us = -1;
  // Input reports' lengths as the descriptor declares them, ID byte included (by ID; 0
  // without IDs), to tell once that the device sends longer ones.
  std::map<int, std::size_t> declared;
  bool told_longer = false;
  // Reports read since the node last had none waiting: the kernel's queue of a reader
  // (hidraw's) holds 63, and drops what comes while it is full, without a word. A reader
  // that finds that many waiting has found the queue full.
  std::size_t waiting_run = 0;
  std::uint64_t overruns = 0;
};

namespace {

// Reports read from one node before the loop turns to the others: a device that floods
// (a hostile one, a firmware gone wrong) cannot keep the others' reports waiting longer
// than this many of its own.
constexpr int kReadBatch = 16;
// hidraw's queue per reader (HIDRAW_BUFFER_SIZE 64, one slot kept empty).
constexpr std::size_t kKernelQueue = 63;

}  // namespace

std::vector<Candidate> enumerate_tablets() {
  std::vector<Candidate> out;
  if (hid_init() != 0) return out;
  hid_device_info* list = hid_enumerate(0, 0);
  std::set<std::string> seen;
  for (hid_device_info* d = list; d; d = d->next) {
    // hidapi 0.13 lists a node once per top-level collection (usage page/usage pair);
    // sketchd opens nodes, so each is listed once.
    if (!d->path || !seen.insert(d->path).second) continue;
    Candidate c;
    c.path = d->path;
    c.vendor_id = d->vendor_id;
    c.product_id = d->product_id;
    c.interface = d->interface_number;
    if (d->product_string) {
      std::wstring w(d->product_string);
      for (wchar_t ch : w) c.name += ch < 0x80 ? static_cast<char>(ch) : '?';
    }
    hid::DeviceDescription& desc = c.description;
    desc.vendor_id = c.vendor_id;
    desc.product_id = c.product_id;
    desc.bus = 3;
    desc.interface = c.interface;
    desc.name = c.name;
    if (auto bytes = sysfs_descriptor(c.path)) desc.descriptor = *bytes, desc.has_descriptor = true;
    const bool in_table = hid::find_device(c.vendor_id, c.product_id) != nullptr;
    if (auto lw = hid::libwacom_lookup(c.vendor_id, c.product_id)) c.libwacom = lw->name;
    if (!in_table && c.libwacom.empty()) {
      // Not a tablet we know: a tablet still when it describes a pen (generic decode).
      c.pen = hid::pen_interface(desc, nullptr);
      if (!c.pen.pen) continue;  // a keyboard, a mouse, ...
    }
    std::string strings_problem;
    if (in_table) desc.strings = identifying_strings_of(c.path, c.vendor_id, c.product_id, strings_problem);
    const hid::DeviceMatch m = hid::match_device(c.vendor_id, c.product_id, desc);
    c.entry = m.entry;
    if (m.entry)
      c.match = fmt::format("{} ({}): {}", m.entry->name, m.entry->source, m.why);
    else if (in_table)
      c.match = fmt::format("none of the {} entries for {:04x}:{:04x} fits{}", m.candidates, c.vendor_id, c.product_id,
                            strings_problem.empty() ? "" : " (string descriptors: " + strings_problem + ")");
    else
      c.match = "not in the device table" + (c.libwacom.empty() ? "" : fmt::format("; libwacom knows it as {}", c.libwacom));
    c.pen = hid::pen_interface(desc, c.entry);
    const int fd = ::open(c.path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd >= 0) {
      c.openable = true;
      ::close(fd);
    } else {
      c.problem = errno == EACCES ? "permission denied: install the udev rules (udev/70-sketchd.rules) and replug"
                                  : std::strerror(errno);
    }
    out.push_back(std::move(c));
  }
  hid_free_enumeration(list);
  return out;
}

LiveDevices::LiveDevices(Loop& loop, Publisher& pub, LiveOptions o, int& next_id)
    : loop_(loop), pub_(pub), opt_(std::move(o)), next_id_(next_id) {
  hid_init();
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ >= 0) loop_.add(wake_fd_, EPOLLIN, [this](std::uint32_t) { on_init_done(); });
  // Hotplug through libudev, not libusb: a hidraw node appears only after the kernel
  // driver bound the interface, and libudev tells us exactly then (subsystem hidraw);
  // libusb's hotplug fires for the USB device earlier, before there is anything to open.
  // Events come from udevd once its rules have run (the node then has its permissions);
  // a system without udevd (a minimal kiosk image, an initramfs, a container) gets the
  // kernel's own uevents, sent after devtmpfs made the node.
  udev_ = udev_new();
  const bool udevd = ::access("/run/udev/control", F_OK) == 0;
  if (udev_) monitor_ = udev_monitor_new_from_netlink(udev_, udevd ? "udev" : "kernel");
  if (monitor_ && udev_monitor_filter_add_match_subsystem_devtype(monitor_, "hidraw", nullptr) == 0 &&
      udev_monitor_enable_receiving(monitor_) == 0) {
    const int fd = udev_monitor_get_fd(monitor_);
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    loop_.add(fd, EPOLLIN, [this](std::uint32_t) {
      while (udev_device* dev = udev_monitor_receive_device(monitor_)) {
        const char* action = udev_device_get_action(dev);
        const char* node = udev_device_get_devnode(dev);
        if (action && node && std::strcmp(action, "remove") == 0) {
          // The node may still hold reports this loop has not read (a busy machine, or
          // this uevent handled before the node's own readiness): they are read first.
          // Unplugged, the node hands them out and then fails, which closes it.
          if (devices_.count(node)) on_readable(node, true);
          if (devices_.count(node)) close_device(node, StrokeEndReason::device_lost);
          // The next device on this node is told about afresh.
          skipped_.erase(node), unopenable_.erase(node);
        }
        udev_device_unref(dev);
        if (action && std::strcmp(action, "add") == 0) scan_off_loop();
      }
    });
  } else if (opt_.verbose) {
    log("no udev monitor: tablets plugged in later are not picked up");
  }
}

LiveDevices::~LiveDevices() {
  for (auto& [path, p] : pending_) p.worker.join();  // the inits under way end by the kernel's timeout
  if (scanner_.joinable()) scanner_.join();
  pending_.clear();
  if (wake_fd_ >= 0) loop_.remove(wake_fd_), ::close(wake_fd_);
  stop(StrokeEndReason::end_of_input);
  if (monitor_) {
    loop_.remove(udev_monitor_get_fd(monitor_));
    udev_monitor_unref(monitor_);
  }
  if (udev_) udev_unref(udev_);
  hid_exit();
}

void LiveDevices::scan() { open_candidates(enumerate_tablets()); }

void LiveDevices::scan_off_loop() {
  if (wake_fd_ < 0) return scan();  // no eventfd: on the loop, as a last resort
  if (scanning_.valid()) return void(scan_again_ = true);
  if (scanner_.joinable()) scanner_.join();  // the last one, past its result
  std::promise<std::vector<Candidate>> result;
  scanning_ = result.get_future();
  scanner_ = std::thread([fd = wake_fd_, result = std::move(result)]() mutable {
    result.set_value(enumerate_tablets());
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(fd, &one, sizeof one);
  });
}

void LiveDevices::open_candidates(std::vector<Candidate> found) {
  for (Candidate& c : found) {
    if (devices_.count(c.path)) continue;
    if (!c.pen.pen && !c.pen.pad) {
      // A descriptor that does not parse is the device's fault, and always told (once per
      // device); any other node that is not the pen (keyboards, mice, pads) only with -v.
      const bool broken = c.pen.why.rfind("report descriptor:", 0) == 0;
      if ((broken || opt_.verbose) && skipped_.insert(c.path).second) {
        if (broken)
          bugs_.bug(Culprit::device, fmt::format("{} ({:04x}:{:04x})", c.path, c.vendor_id, c.product_id),
                    fmt::format("{}; not opened", c.pen.why), monotonic_us());
        else
          log("{}: not the pen: {}", c.path, c.pen.why);
      }
      continue;
    }
    if (!c.openable) {
      if (unopenable_.insert(c.path).second) log("{} ({:04x}:{:04x}): {}", c.path, c.vendor_id, c.product_id, c.problem);
      continue;
    }
    if (pending_.count(c.path)) continue;  // its vendor init is under way
    // Vendor initialization of the entry the device matched, as data in the device table:
    // off the loop, since a device may take the kernel's whole timeout (5 s) to answer, or
    // never does, while the other tablets' reports wait in their 64-report hidraw buffers.
    if (needs_init(c) && wake_fd_ < 0) {  // no eventfd: on the loop, as a last resort
      InitResult r = vendor_init(c);
      finish_open(std::move(c), std::move(r));
      continue;
    }
    if (needs_init(c)) {
      const std::string path = c.path;
      Pending& p = pending_[path];
      p.candidate = std::move(c);
      std::promise<InitResult> result;
      p.done = result.get_future();
      // The result first, then the wake-up: the loop finds it ready when it wakes.
      p.worker = std::thread([cand = p.candidate, fd = wake_fd_, result = std::move(result)]() mutable {
        result.set_value(vendor_init(cand));
        const std::uint64_t one = 1;
        [[maybe_unused]] const ssize_t n = ::write(fd, &one, sizeof one);
      });
      continue;
    }
    finish_open(std::move(c), InitResult{});
  }
}

void LiveDevices::on_init_done() {
  std::uint64_t n = 0;
  [[maybe_unused]] const ssize_t r = ::read(wake_fd_, &n, sizeof n);
  if (scanning_.valid() && scanning_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    open_candidates(scanning_.get());
    if (scan_again_) scan_again_ = false, scan_off_loop();
  }
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (it->second.done.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
      ++it;
      continue;
    }
    InitResult result = it->second.done.get();
    it->second.worker.join();  // past its result: only the wake-up was left
    Candidate c = std::move(it->second.candidate);
    it = pending_.erase(it);
    finish_open(std::move(c), std::move(result));
  }
}

void LiveDevices::finish_open(Candidate c, InitResult init) {
  auto dev = std::make_unique<Open>();
  dev->path = c.path;
  dev->description = std::move(c.description);
  for (auto& [index, raw] : init.strings) dev->description.strings[index] = std::move(raw);
  if (!init.string_problem.empty()) log("{}: cannot switch it to its vendor reports: {}", c.path, init.string_problem);
  for (const std::string& what : init.failed)
    bugs_.bug(Culprit::device, c.path, fmt::format("its vendor initialization ({} report) failed", what), monotonic_us());
  // After a vendor switch the node's descriptor may have changed (uclogic rewrites it).
  if (c.entry)
    if (auto desc = sysfs_descriptor(c.path)) dev->description.descriptor = *desc;
  std::string why;
  dev->decoder = hid::DeviceDecoder::create(dev->description, next_id_, {}, why);
  if (!dev->decoder) {
    if (skipped_.insert(c.path).second) log("{}: cannot decode it: {}", c.path, why);
    return;
  }
  dev->fd = ::open(c.path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (dev->fd < 0) {
    log("{}: gone before it could be read ({}): not opened", c.path, std::strerror(errno));
    return;
  }
  if (opt_.settings) dev->decoder->set_settings(opt_.settings->for_device(c.vendor_id, c.product_id));
  ++next_id_;
  if (!opt_.record_dir.empty()) {
    std::error_code ec;
    fs::create_directories(opt_.record_dir, ec);  // a failure is told by the recorder's first write
    const fs::path base = fs::path(opt_.record_dir) / fmt::format("{:04x}-{:04x}-{}-{}", c.vendor_id, c.product_id,
                                                                   node_name(c.path), monotonic_us() / 1'000'000);
    dev->record = std::make_unique<Recorder>(base.string(), dev->description);
  }
  if (dev->description.has_descriptor)
    if (auto desc = hid::parse_descriptor(dev->description.descriptor))
      for (const hid::ReportInfo& r : desc->reports)
        if (r.type == hid::ReportType::input)
          dev->declared[desc->uses_report_ids ? r.id : 0] = (r.size_bits + 7) / 8 + (desc->uses_report_ids ? 1 : 0);
  pub_.add_device(dev->decoder->info());
  log("{}: {}, {} {} (matched {}; {})", c.path, dev->decoder->info().name, dev->decoder->family(),
      dev->decoder->protocol(), dev->decoder->match_why(), c.pen.why);
  if (!c.pen.caveat.empty()) log("{}: {}", c.path, c.pen.caveat);
  const std::string path = c.path;
  loop_.add(dev->fd, EPOLLIN, [this, path](std::uint32_t ev) {
    // An unplugged node still hands out the reports it holds (EPOLLIN with EPOLLHUP):
    // they are all read first, so an unplug loses nothing that reached the node.
    if (ev & EPOLLIN) on_readable(path, (ev & (EPOLLERR | EPOLLHUP)) != 0);
    if ((ev & (EPOLLERR | EPOLLHUP)) && devices_.count(path)) close_device(path, StrokeEndReason::device_lost);
  });
  devices_[path] = std::move(dev);
}

void LiveDevices::on_readable(const std::string& path, bool all) {
  auto it = devices_.find(path);
  if (it == devices_.end()) return;
  Open& d = *it->second;
  std::uint8_t buf[4096];
  std::vector<TabletEvent> events;
  // A batch, then the other devices: epoll is level-triggered, so what is left comes back
  // at the next turn of the loop. All of it when the node is going away.
  for (int batch = 0; all || batch < kReadBatch; ++batch) {
    const ssize_t n = ::read(d.fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) {
      d.waiting_run = 0;
      return;
    }
    if (n <= 0) return close_device(path, StrokeEndReason::device_lost);  // unplugged (ENODEV)
    const std::int64_t now = monotonic_us();  // the timestamp of the read
    if (++d.waiting_run == kKernelQueue) {
      // The queue was full: whatever came meanwhile is lost. Said to every client (a
      // DROPPED record naming the tablet) and in the log, rate-limited.
      d.waiting_run = 0;
      ++d.overruns;
      pub_.overrun(d.decoder->info().id);
      overruns_.note(path,
                     fmt::format("{} reports were waiting: the kernel's queue was full and may have dropped reports "
                                 "(this machine is too busy to read the tablet in time; {} times so far)",
                                 kKernelQueue, d.overruns),
                     now);
    }
    if (d.first_us < 0) d.first_us = now;
    if (d.record) d.record->report(now, {buf, static_cast<std::size_t>(n)});
    events.clear();
    const hid::ReportResult r = d.decoder->feed({buf, static_cast<std::size_t>(n)}, now, events);
    if (r.kind == hid::ReportKind::malformed) bugs_.bug(Culprit::device, path, r.reason, now);
    // Longer than declared: read as the protocol lays it out (firmware does this: Huion's
    // New 1060 Plus, KYE), and told once per device.
    if (!d.told_longer && !d.declared.empty()) {
      const auto it = d.declared.find(d.declared.count(0) ? 0 : buf[0]);
      if (it != d.declared.end() && static_cast<std::size_t>(n) > it->second) {
        d.told_longer = true;
        bugs_.bug(Culprit::device, path,
                  fmt::format("report {} is {} bytes, its descriptor declares {} (read by its protocol's layout; told once)",
                              it->first, n, it->second),
                  now);
      }
    }
    pub_.publish(events);
  }
}

void LiveDevices::close_device(const std::string& path, StrokeEndReason why) {
  auto it = devices_.find(path);
  if (it == devices_.end()) return;
  Open& d = *it->second;
  std::vector<TabletEvent> events;
  d.decoder->finish(monotonic_us(), why, events);  // an unplug mid-stroke ends the stroke
  pub_.publish(events);
  pub_.remove_device(d.decoder->info().id);
  loop_.remove(d.fd);
  ::close(d.fd);
  if (d.record) d.record->close();  // the .part file gets its final name
  if (d.overruns)
    log("{} removed; its kernel queue overflowed {} times (reports were lost: DROPPED records said so)", path,
        d.overruns);
  else
    log("{} removed", path);
  bugs_.forget(path);
  overruns_.forget(path);
  devices_.erase(it);
}

void LiveDevices::stop(StrokeEndReason why) {
  while (!devices_.empty()) close_device(devices_.begin()->first, why);
}

void LiveDevices::apply_settings() {
  if (!opt_.settings) return;
  for (auto& [path, dev] : devices_) {
    if (!dev->decoder) continue;
    const std::string monitor = dev->decoder->info().monitor;
    dev->decoder->set_settings(opt_.settings->for_device(static_cast<std::uint16_t>(dev->decoder->info().vendor_id),
                                                         static_cast<std::uint16_t>(dev->decoder->info().product_id)));
    // A new monitor mapping is news for the clients: the device record again, same id.
    if (dev->decoder->info().monitor != monitor) pub_.add_device(dev->decoder->info());
  }
}

}  // namespace sketch::daemon
