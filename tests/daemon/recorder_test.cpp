// sketchd --record's files: .part while the device is there, the final name after; a
// disk that fills up cuts the file back to its last whole report, and the recording
// resumes in a new segment once writing works again.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "hid/trace.hpp"
#include "recorder.hpp"
#include "support/process.hpp"

using namespace sketch;
namespace fs = std::filesystem;

namespace {

hid::DeviceDescription tablet() {
  hid::DeviceDescription d;
  d.name = "Test Tablet";
  d.vendor_id = 0x28bd, d.product_id = 0x0042, d.bus = 3;
  d.descriptor = {0x05, 0x0d, 0x09, 0x02, 0xa1, 0x01, 0xc0};
  d.has_descriptor = true;
  return d;
}

const std::vector<std::uint8_t> kReport = {0x07, 0xa1, 0x10, 0x20, 0x30, 0x40, 0x50, 0x60};

}  // namespace

TEST(Recorder, PartWhileOpenWholeAfter) {
  test::TempDir dir;
  const std::string base = (dir / "rec").string();
  {
    daemon::Recorder r(base, tablet());
    EXPECT_FALSE(fs::exists(base + ".hid.txt.part"));  // nothing until the first report
    for (int k = 0; k < 3; ++k) r.report(1000 + k * 1000, kReport);
    EXPECT_TRUE(fs::exists(base + ".hid.txt.part"));
    EXPECT_FALSE(fs::exists(base + ".hid.txt"));
    r.close();
  }
  EXPECT_FALSE(fs::exists(base + ".hid.txt.part"));
  auto t = hid::read_trace_file(base + ".hid.txt");
  ASSERT_TRUE(t) << t.error().reason;
  ASSERT_EQ(t->devices.size(), 1u);
  EXPECT_EQ(t->devices[0].events.size(), 3u);
  EXPECT_EQ(t->devices[0].events[2].t_us, 2000);
  EXPECT_EQ(t->devices[0].descriptor, tablet().descriptor);
}

// Two tablets of one model on one node within a second get the same name from sketchd:
// the second recording takes NAME.2 (and a third NAME.3), each with its own reports.
TEST(Recorder, ASecondRecordingOfTheSameNameKeepsTheFirst) {
  test::TempDir dir;
  const std::string base = (dir / "28bd-0042-hidraw0-17").string();
  for (int n = 1; n <= 3; ++n) {
    daemon::Recorder r(base, tablet());
    for (int k = 0; k < n; ++k) r.report(1000 + k * 1000, kReport);
    r.close();
  }
  const std::string names[] = {base + ".hid.txt", base + ".2.hid.txt", base + ".3.hid.txt"};
  for (std::size_t n = 0; n < 3; ++n) {
    auto t = hid::read_trace_file(names[n]);
    ASSERT_TRUE(t) << names[n] << ": " << t.error().reason;
    EXPECT_EQ(t->devices[0].events.size(), n + 1) << names[n];
  }
}

// RLIMIT_FSIZE stands in for a full disk (writes past it fail with EFBIG), in a child
// process: 400 reports with room for about a tenth, then room again. Every report is
// either in a segment that parses, or counted as lost.
TEST(Recorder, FullDiskCutsBackAndResumes) {
  test::TempDir dir;
  const std::string base = (dir / "rec").string();
  const pid_t child = ::fork();
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    rlimit lim{};
    ::getrlimit(RLIMIT_FSIZE, &lim);
    const rlim_t hard = lim.rlim_max;
    lim.rlim_cur = 3000;
    ::setrlimit(RLIMIT_FSIZE, &lim);
    daemon::Recorder r(base, tablet(), /*retry_us=*/50'000);
    std::int64_t t = 0;
    for (int k = 0; k < 200; ++k) r.report(t += 1000, kReport);  // 0.2 s: fills up, retries fail
    lim.rlim_cur = hard;
    ::setrlimit(RLIMIT_FSIZE, &lim);
    for (int k = 0; k < 200; ++k) r.report(t += 1000, kReport);  // room again: a new segment
    r.close();
    std::ofstream(base + ".counts") << r.segments() << " " << r.reports_lost() << "\n";
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  std::size_t segments = 0, lost = 0;
  std::ifstream(base + ".counts") >> segments >> lost;
  EXPECT_GE(segments, 2u);
  EXPECT_GT(lost, 0u);
  std::size_t kept = 0;
  for (std::size_t s = 1; s <= segments; ++s) {
    const std::string f = s == 1 ? base + ".hid.txt" : base + "-" + std::to_string(s) + ".hid.txt";
    if (!fs::exists(f)) continue;  // a retry that could not even write the header
    EXPECT_FALSE(fs::exists(f + ".part"));
    auto t = hid::read_trace_file(f);
    ASSERT_TRUE(t) << f << ":" << t.error().position << ": " << t.error().reason;
    kept += t->devices[0].events.size();
    if (s == 1) {
      EXPECT_LE(fs::file_size(f), 3000u);
    }
  }
  EXPECT_EQ(kept + lost, 400u);
  EXPECT_GT(kept, 200u);  // the whole second half, and some of the first
}
