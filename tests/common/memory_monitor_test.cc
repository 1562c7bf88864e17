#include "common/memory_monitor.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <thread>
#include <vector>

#include "common/files.h"

namespace hbf {
namespace {

// A DAMON sysfs tree (Documentation/admin-guide/mm/damon/usage.rst) in a
// folder of the test's own.
class DamonTree {
 public:
  explicit DamonTree(const std::string& name)
      : root_(::testing::TempDir() + "/memory_monitor_test_" + name) {
    std::filesystem::remove_all(root_);
  }

  const std::string& root() const { return root_; }

  void Write(const std::string& path, const std::string& text) const {
    const std::string full = root_ + "/" + path;
    MakeDirectories(full.substr(0, full.rfind('/')));
    std::ofstream(full) << text << "\n";
  }

  // kdamond `k` in `state` with one context per sampling interval.
  void Kdamond(int k, const std::string& state,
               std::initializer_list<const char*> sample_us) const {
    const std::string d = "kdamonds/" + std::to_string(k);
    Write(d + "/state", state);
    Write(d + "/pid", std::to_string(1000 + k));
    Write(d + "/contexts/nr_contexts", std::to_string(sample_us.size()));
    int c = 0;
    for (const char* us : sample_us) {
      Write(d + "/contexts/" + std::to_string(c++) +
                "/monitoring_attrs/intervals/sample_us",
            us);
    }
  }

 private:
  std::string root_;
};

// A test's monitor of its own stands in for the machine's where
// HBF_DAMON_ADMIN names it; unset or empty, the kernel's interface.
TEST(MemoryMonitorTest, HbfDamonAdminNamesTheInterfaceToRead) {
  DamonTree tree("env");
  tree.Write("kdamonds/nr_kdamonds", "1");
  tree.Kdamond(0, "on", {"300000"});
  ASSERT_EQ(setenv("HBF_DAMON_ADMIN", tree.root().c_str(), 1), 0);
  EXPECT_EQ(DamonAdminDir(), tree.root());
  const MemoryMonitors found = FindMemoryMonitors();
  EXPECT_EQ(found.running, 1);
  EXPECT_EQ(found.shortest_sample_us, 300000);
  ASSERT_EQ(setenv("HBF_DAMON_ADMIN", "", 1), 0);
  EXPECT_EQ(DamonAdminDir(), "/sys/kernel/mm/damon/admin");
  ASSERT_EQ(unsetenv("HBF_DAMON_ADMIN"), 0);
  EXPECT_EQ(DamonAdminDir(), "/sys/kernel/mm/damon/admin");
}

TEST(MemoryMonitorTest, NoInterfaceIsNoMonitor) {
  const MemoryMonitors found =
      FindMemoryMonitors(::testing::TempDir() + "/no_such_damon_admin");
  EXPECT_EQ(found.running, 0);
  EXPECT_EQ(found.Describe(), "");
}

TEST(MemoryMonitorTest, CountsTheKdamondsThatAreOnAndTheirShortestSampling) {
  DamonTree tree("on");
  tree.Write("kdamonds/nr_kdamonds", "3");
  tree.Kdamond(0, "on", {"500000"});
  tree.Kdamond(1, "off", {"1000"});  // off: its interval does not count
  tree.Kdamond(2, "on", {"5000000", "200000"});
  const MemoryMonitors found = FindMemoryMonitors(tree.root());
  EXPECT_EQ(found.running, 2);
  EXPECT_EQ(found.shortest_sample_us, 200000);
  EXPECT_EQ(found.pids, (std::vector<int64_t>{1000, 1002}));
  EXPECT_EQ(found.Describe(),
            "this machine runs a DAMON memory monitor (2 kdamonds, sampling "
            "every 200 ms): the first step after each of its samples is "
            "slower (docs/real-time.md, \"The machine's memory monitor\")");
}

TEST(MemoryMonitorTest, OneThatIsOffIsNone) {
  DamonTree tree("off");
  tree.Write("kdamonds/nr_kdamonds", "1");
  tree.Kdamond(0, "off", {"500000"});
  EXPECT_EQ(FindMemoryMonitors(tree.root()).running, 0);
}

TEST(MemoryMonitorTest, UnreadableIntervalsLeaveTheSamplingUnsaid) {
  DamonTree tree("garbled");
  tree.Write("kdamonds/nr_kdamonds", "2");
  tree.Kdamond(0, "on", {"soon"});
  tree.Write("kdamonds/1/state", "on");  // no contexts at all
  const MemoryMonitors found = FindMemoryMonitors(tree.root());
  EXPECT_EQ(found.running, 2);
  EXPECT_EQ(found.shortest_sample_us, 0);
  EXPECT_EQ(found.Describe(),
            "this machine runs a DAMON memory monitor (2 kdamonds): the first "
            "step after each of its samples is slower (docs/real-time.md, "
            "\"The machine's memory monitor\")");
}

TEST(MemoryMonitorTest, AGarbledCountIsNoMonitor) {
  DamonTree tree("count");
  tree.Write("kdamonds/nr_kdamonds", "-1");
  tree.Kdamond(0, "on", {"500000"});
  EXPECT_EQ(FindMemoryMonitors(tree.root()).running, 0);
}

// The machine's own interface, where it has one, agrees with what its
// files say: each kdamond counted is "on".
TEST(MemoryMonitorTest, ThisMachinesMonitorsAreTheOnesItsSysfsListsAsOn) {
  const std::string admin = "/sys/kernel/mm/damon/admin/kdamonds";
  std::ifstream count(admin + "/nr_kdamonds");
  int n = 0;
  if (!(count >> n)) GTEST_SKIP() << "no DAMON sysfs interface here";
  int on = 0;
  for (int k = 0; k < n; ++k) {
    std::ifstream state(admin + "/" + std::to_string(k) + "/state");
    std::string s;
    if (state >> s && s == "on") on++;
  }
  EXPECT_EQ(FindMemoryMonitors().running, on);
}

// The watch reads each thread's run count (schedstat's third field) and
// tells whether any changed since it last asked; threads without a
// readable file are left out.
TEST(MemoryMonitorWatchTest, TellsWhetherAThreadRanSinceItLastAsked) {
  DamonTree proc("proc");
  proc.Write("7/schedstat", "1000 20 5");
  proc.Write("8/schedstat", "3000 40 9");
  proc.Write("9/schedstat", "garbled");
  MemoryMonitorWatch watch({7, 8, 9, 10}, proc.root());
  EXPECT_EQ(watch.watched(), 2);
  EXPECT_FALSE(watch.RanSinceLastAsked());
  proc.Write("8/schedstat", "3500 40 10");
  EXPECT_TRUE(watch.RanSinceLastAsked());
  EXPECT_FALSE(watch.RanSinceLastAsked());
  proc.Write("7/schedstat", "1200 25 6");
  EXPECT_TRUE(watch.RanSinceLastAsked());
  EXPECT_FALSE(watch.RanSinceLastAsked());
}

// On this machine, where a monitor runs: its threads are watched, and
// within its sampling interval (and a second more) they run.
TEST(MemoryMonitorWatchTest, ThisMachinesMonitorRunsWithinItsInterval) {
  const MemoryMonitors found = FindMemoryMonitors();
  if (found.running == 0 || found.shortest_sample_us == 0) {
    GTEST_SKIP() << "no DAMON monitor runs here";
  }
  MemoryMonitorWatch watch(found.pids);
  ASSERT_EQ(watch.watched(), static_cast<int>(found.pids.size()));
  const auto give_up = std::chrono::steady_clock::now() +
                       std::chrono::microseconds(found.shortest_sample_us) +
                       std::chrono::seconds(1);
  bool ran = false;
  while (!ran && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ran = watch.RanSinceLastAsked();
  }
  EXPECT_TRUE(ran);
}

}  // namespace
}  // namespace hbf
