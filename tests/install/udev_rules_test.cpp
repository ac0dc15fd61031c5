// The committed udev rules (udev/70-sketchd.rules): every tablet of the sources the device
// table is made from — each OpenTabletDriver configuration's digitizer and auxiliary ids
// and each entry of our overlay, read here as plain JSON — is matched (hidraw and USB
// device nodes, lower-case hex); the file sorts before 73-seat-late.rules, nothing is
// 0666, every line parses as udev rule syntax (Debian 12's udevadm has no offline
// verify); and it is what `sketch devices --udev-rules` makes of the table today.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "hid/device_docs.hpp"
#include "hid/device_table.hpp"

namespace {

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// KEY[{attr}] OP "value" pairs separated by commas, as udev(7) defines them.
bool parses(const std::string& line) {
  static const std::regex pair(R"re(\s*([A-Z_]+)(\{[A-Za-z0-9_]+\})?\s*(==|!=|\+=|-=|:=|=)\s*"([^"]*)"\s*)re");
  std::size_t pos = 0;
  while (pos < line.size()) {
    std::smatch m;
    const std::string rest = line.substr(pos);
    if (!std::regex_search(rest, m, pair, std::regex_constants::match_continuous)) return false;
    pos += m.length(0);
    if (pos < line.size()) {
      if (line[pos] != ',') return false;
      ++pos;
    }
  }
  return true;
}

}  // namespace

TEST(UdevRules, EveryTableDeviceIsMatchedAndTheRulesParse) {
  const std::string path = SKETCH_UDEV_RULES;
  EXPECT_EQ(std::filesystem::path(path).filename().string().substr(0, 3), "70-");  // before 73-seat-late
  const auto lines = lines_of(path);
  ASSERT_GT(lines.size(), 20u);
  std::set<std::string> hidraw, usb;
  const std::regex kernels(R"re(KERNELS=="\*:([0-9A-F]{4}):([0-9A-F]{4})\.\*")re");
  const std::regex usbids(R"re(ATTR\{idVendor\}=="([0-9a-f]{4})", ATTR\{idProduct\}=="([0-9a-f]{4})")re");
  for (const auto& l : lines) {
    if (l.empty() || l[0] == '#') continue;
    EXPECT_TRUE(parses(l)) << l;
    EXPECT_EQ(l.find("0666"), std::string::npos) << l;
    std::smatch m;
    if (std::regex_search(l, m, kernels)) {
      EXPECT_NE(l.find(R"(TAG+="uaccess")"), std::string::npos) << l;
      std::string id = m[1].str() + ":" + m[2].str();
      for (char& c : id) c = static_cast<char>(std::tolower(c));
      hidraw.insert(id);
    }
    if (std::regex_search(l, m, usbids)) usb.insert(m[1].str() + ":" + m[2].str());
  }
  // Every tablet the sources name.
  const std::filesystem::path data = std::filesystem::path(SKETCH_SOURCE_DIR) / "hid" / "data";
  auto hex = [](int v) {
    char id[8];
    std::snprintf(id, sizeof id, "%04x", v);
    return std::string(id);
  };
  std::size_t named = 0;
  for (const auto& f : std::filesystem::recursive_directory_iterator(data / "opentabletdriver")) {
    if (f.path().extension() != ".json") continue;
    std::ifstream in(f.path());
    const auto c = nlohmann::json::parse(in);
    for (const char* key : {"DigitizerIdentifiers", "AuxiliaryDeviceIdentifiers"}) {
      if (!c.contains(key) || c[key].is_null()) continue;
      for (const auto& d : c[key]) {
        const std::string id = hex(d["VendorID"].get<int>()) + ":" + hex(d["ProductID"].get<int>());
        EXPECT_TRUE(hidraw.count(id)) << f.path().filename() << " " << id << ": no hidraw rule";
        EXPECT_TRUE(usb.count(id)) << f.path().filename() << " " << id << ": no USB device rule";
        ++named;
      }
    }
  }
  {
    std::ifstream in(data / "overlay.json");
    const auto overlay = nlohmann::json::parse(in);
    for (const auto& e : overlay["entries"]) {
      const std::string id = e["vendor_id"].get<std::string>() + ":" + e["product_id"].get<std::string>();
      EXPECT_TRUE(hidraw.count(id)) << e["name"] << " " << id << ": no hidraw rule";
      EXPECT_TRUE(usb.count(id)) << e["name"] << " " << id << ": no USB device rule";
      ++named;
    }
  }
  EXPECT_GT(named, 350u);  // 320 configurations (some with several ids) and the overlay's entries
  // The vendors the rules once left out (UC-Logic, KYE, VEIKK, Waltop) are there.
  for (const char* vendor : {"5543:", "0458:", "2feb:", "172f:"}) {
    const bool any = std::any_of(hidraw.begin(), hidraw.end(), [&](const std::string& id) { return id.rfind(vendor, 0) == 0; });
    EXPECT_TRUE(any) << vendor;
  }
  // The committed file is what `sketch devices --udev-rules` makes of the table now.
  {
    std::ifstream in(path);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_TRUE(text == sketch::hid::udev_rules(sketch::hid::device_table()))
        << path << " is not what the device table gives: regenerate it with "
        << "`sketch devices --udev-rules -o udev/70-sketchd.rules` and review the difference";
  }
  // The commented kiosk variant is there, with group access and never 0666.
  bool kiosk = false;
  for (const auto& l : lines) kiosk = kiosk || l.find(R"(# kiosk: SUBSYSTEM=="hidraw")") == 0;
  EXPECT_TRUE(kiosk);
  EXPECT_TRUE(parses(R"(SUBSYSTEM=="usb", ATTR{idVendor}=="28bd", TAG+="uaccess")"));
  EXPECT_FALSE(parses(R"(SUBSYSTEM=="usb" ATTR{idVendor}=="28bd")"));  // the parser can fail
}

TEST(SystemdUnits, SocketsAndServices) {
  auto text = [](const std::string& name) {
    std::ifstream in(std::string(SKETCH_SYSTEMD_DIR) + "/" + name);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string sock = text("sketchd.socket"), svc = text("sketchd.service");
  EXPECT_NE(sock.find("ListenSequentialPacket=%t/sketchd/samples.sock"), std::string::npos);
  EXPECT_NE(sock.find("ListenStream=%t/sketchd/samples.jsonl.sock"), std::string::npos);
  EXPECT_NE(sock.find("SocketMode=0600"), std::string::npos);
  EXPECT_NE(svc.find("Type=notify"), std::string::npos);
  EXPECT_NE(svc.find("Restart=on-failure"), std::string::npos);
  EXPECT_NE(svc.find("ExecStart=/"), std::string::npos);
  const std::string ksock = text("sketchd-kiosk.socket");
  EXPECT_NE(ksock.find("SocketGroup=sketchd"), std::string::npos);
  EXPECT_NE(ksock.find("SocketMode=0660"), std::string::npos);
}
