// Tests run/run_watcher.cc over the in-process transport (memq://): which
// run a late joiner joins, and how it learns that the joined run ends.
#include "run/run_watcher.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "common/channels.h"
#include "common/lcm_bus.h"
#include "hbf/run_announce_t.hpp"

namespace hbf {
namespace {

run_announce_t Announce(int64_t run_id, int8_t phase) {
  run_announce_t a{};
  a.run_id = run_id;
  a.phase = phase;
  a.env = "pendulum";
  a.num_members = 2;
  a.strategy = "DC-ED-DC";
  return a;
}

TEST(RunWatcherTest, ARunAnnouncedAsEndingIsNotJoinedTheNextOneIs) {
  // A learner started as an earlier run on the same group ends: it must
  // wait for the next run, not join the one that is going away.
  LcmBus bus("memq://");
  RunWatcher watcher(&bus, /*run_id=*/0);
  ASSERT_TRUE(bus.Publish(kRunChannel, Announce(5, run_announce_t::ENDING)));
  ASSERT_TRUE(bus.Publish(kRunChannel, Announce(6, run_announce_t::WAITING)));
  ASSERT_TRUE(watcher.WaitForRun(5, "test"));
  EXPECT_EQ(watcher.announce().run_id, 6);
  EXPECT_FALSE(watcher.run_ending());
}

TEST(RunWatcherTest, ARunGivenByIdThatIsEndingIsRefusedWithAMessage) {
  LcmBus bus("memq://");
  RunWatcher watcher(&bus, /*run_id=*/5);
  ASSERT_TRUE(bus.Publish(kRunChannel, Announce(5, run_announce_t::ENDING)));
  try {
    watcher.WaitForRun(5, "test");
    FAIL() << "joined an ending run";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "run 5 is ending: nothing to join");
  }
}

TEST(RunWatcherTest, TheJoinedRunsEndingAnnouncementEndsIt) {
  // The sim's last announcements (phase ENDING) go with HBF_RUN_END: a
  // process that subscribed to HBF_RUN_END too late still learns the end.
  LcmBus bus("memq://");
  RunWatcher watcher(&bus, /*run_id=*/0);
  ASSERT_TRUE(bus.Publish(kRunChannel, Announce(6, run_announce_t::RUNNING)));
  ASSERT_TRUE(watcher.WaitForRun(5, "test"));
  // Another run's end is not this one's.
  ASSERT_TRUE(bus.Publish(kRunChannel, Announce(7, run_announce_t::ENDING)));
  while (bus.HandleTimeout(0) > 0) {
  }
  EXPECT_FALSE(watcher.run_ending());
  ASSERT_TRUE(bus.Publish(kRunChannel, Announce(6, run_announce_t::ENDING)));
  while (bus.HandleTimeout(0) > 0) {
  }
  EXPECT_TRUE(watcher.run_ending());
}

}  // namespace
}  // namespace hbf
