// A real logged run with non-preset arbiter keys, re-arbitrated offline
// from its own log: hbf-arbiter-offline must take every arbiter.* key from
// the logged announcement and reproduce every online action. An
// authenticated run's log, verified with the run key (--key-file): the same
// decisions as online; another key, a changed event and a replayed one are
// refused and counted. The log replayed with replay.sh --key-file: a
// process with the key that has not heard its messages accepts each once,
// and refuses them all as replays the second time.
#include <atomic>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "common/lcm_bus.h"
#include "tests/integration/run_helpers.h"

namespace hbf {
namespace {

using testing::FreshDir;
using testing::ReadCsv;
using testing::ReadText;
using testing::RunCommand;

TEST(OfflineReplayRunTest, CustomAlphaAndPercentileReplayFromTheLog) {
  const std::string dir = FreshDir("offline_custom");
  // 4 small pendulum members, 300 learning steps, a test episode after
  // each learning episode; alpha and percentile of no preset.
  const auto run = RunCommand(
      "launch_scripts/run_local.sh configs/pendulum/pendulum.ini --log "
      "--run.members 4 --run.steps 300 --run.test_interval 1 --run.seed 3 "
      "--ddpg.layer1 32 --ddpg.layer2 32 --ddpg.observation_steps 100 "
      "--arbiter.alpha 0.05 --arbiter.percentile 0.5 --run.out " +
      dir + "/run");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string config = ReadText(dir + "/run/config.ini");
  ASSERT_NE(config.find("alpha = 0.05"), std::string::npos) << config;
  ASSERT_NE(config.find("percentile = 0.5"), std::string::npos) << config;

  const auto offline = RunCommand(
      "'" + testing::BinaryDir() + "/arbiter/hbf-arbiter-offline' --input " +
      dir + "/run/run.lcmlog --compare --output " + dir + "/offline.csv");
  EXPECT_EQ(offline.exit_code, 0) << offline.output;
  EXPECT_NE(offline.output.find("alpha=0.05 percentile=0.5"), std::string::npos)
      << offline.output;
  // Every decided step matches: "compare: S of S steps match".
  const size_t decided = ReadCsv(dir + "/offline.csv").size() - 1;
  EXPECT_GE(decided, 300u);
  const std::string all = std::to_string(decided);
  EXPECT_NE(offline.output.find("compare: " + all + " of " + all + " steps"),
            std::string::npos)
      << offline.output;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// `from` copied to `to`, with one byte of the payload of the 10th HBF_STEP
// event changed and the 20th HBF_ACTION event appended again at the end (a
// replay). Returns false when the log has fewer such events.
bool TamperLog(const std::string& from, const std::string& to) {
  lcm::LogFile in(from, "r");
  lcm::LogFile out(to, "w");
  if (!in.good() || !out.good()) return false;
  int steps = 0;
  int actions = 0;
  std::vector<uint8_t> replayed;
  std::string replayed_channel;
  bool changed = false;
  while (const lcm::LogEvent* e = in.readNextEvent()) {
    std::vector<uint8_t> data(
        static_cast<const uint8_t*>(e->data),
        static_cast<const uint8_t*>(e->data) + e->datalen);
    if (e->channel == "HBF_STEP" && ++steps == 10 && data.size() > 40) {
      data[30] ^= 0x01;
      changed = true;
    }
    if (e->channel == "HBF_ACTION" && ++actions == 20) {
      replayed = data;
      replayed_channel = e->channel;
    }
    lcm::LogEvent copy;
    copy.timestamp = e->timestamp;
    copy.channel = e->channel;
    copy.datalen = e->datalen;
    copy.data = data.data();
    if (out.writeEvent(&copy) != 0) return false;
  }
  if (!changed || replayed.empty()) return false;
  lcm::LogEvent copy;
  copy.timestamp = 0;
  copy.channel = replayed_channel;
  copy.datalen = static_cast<int32_t>(replayed.size());
  copy.data = replayed.data();
  return out.writeEvent(&copy) == 0;
}

TEST(OfflineReplayRunTest, AnAuthenticatedRunsLogIsVerifiedWithItsKey) {
  const std::string dir = FreshDir("offline_auth");
  const std::string keygen =
      "'" + testing::BinaryDir() + "/common/hbf-keygen' ";
  ASSERT_EQ(RunCommand(keygen + dir + "/run.key").exit_code, 0);
  ASSERT_EQ(RunCommand(keygen + dir + "/other.key").exit_code, 0);
  const auto run = RunCommand(
      "launch_scripts/run_local.sh configs/pendulum/pendulum.ini --log "
      "--key-file " +
      dir +
      "/run.key --run.members 4 --run.steps 300 --run.test_interval 1 "
      "--run.seed 4 --ddpg.layer1 32 --ddpg.layer2 32 "
      "--ddpg.observation_steps 100 --run.out " +
      dir + "/run");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string log = dir + "/run/run.lcmlog";
  const std::string offline =
      "'" + testing::BinaryDir() + "/arbiter/hbf-arbiter-offline' --input ";

  // With the run's key: every event verifies (hbf-logger with the key
  // records authenticated messages only), and every decision is the
  // online arbiter's.
  const auto keyed = RunCommand(offline + log + " --compare --key-file " + dir +
                                "/run.key --output " + dir + "/offline.csv");
  EXPECT_EQ(keyed.exit_code, 0) << keyed.output;
  const size_t decided = ReadCsv(dir + "/offline.csv").size() - 1;
  EXPECT_GE(decided, 300u);
  const std::string all = std::to_string(decided);
  EXPECT_TRUE(Contains(keyed.output, "compare: " + all + " of " + all))
      << keyed.output;
  // "CHANNEL EVENTS" lines, and the summary (stderr, "hbf-arbiter-offline:
  // ...").
  const auto counted = RunCommand(offline + log + " --count-channels");
  ASSERT_EQ(counted.exit_code, 0) << counted.output;
  long events = 0;
  for (size_t at = 0; at < counted.output.size();) {
    const size_t end = counted.output.find('\n', at);
    const std::string line = counted.output.substr(at, end - at);
    if (line.rfind("hbf-arbiter-offline:", 0) != 0) {
      events += std::stol(line.substr(line.rfind(' ') + 1));
    }
    at = end == std::string::npos ? end : end + 1;
  }
  EXPECT_GT(events, 1000);
  EXPECT_TRUE(
      Contains(keyed.output, "authentication: " + std::to_string(events) +
                                 " events verified, 0 refused"))
      << keyed.output;

  // Another key: not one event verifies; refused, exit 2.
  const auto wrong =
      RunCommand(offline + log + " --compare --key-file " + dir + "/other.key");
  EXPECT_EQ(wrong.exit_code, 2) << wrong.output;
  EXPECT_TRUE(Contains(wrong.output, "not one event verifies with the key (" +
                                         std::to_string(events) + " refused"))
      << wrong.output;
  EXPECT_TRUE(Contains(wrong.output, "another key")) << wrong.output;

  // Without a key: read as it is, with a note that nothing was verified.
  const auto plain = RunCommand(offline + log + " --compare");
  EXPECT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_TRUE(Contains(plain.output, "note: " + std::to_string(events) +
                                         " events carry an authentication "
                                         "trailer; none was verified"))
      << plain.output;

  // A changed step and a replayed final action: refused and counted (exit
  // 3), the decisions still the online ones.
  const std::string tampered = dir + "/tampered.lcmlog";
  ASSERT_TRUE(TamperLog(log, tampered));
  const auto refused = RunCommand(offline + tampered +
                                  " --compare --key-file " + dir + "/run.key");
  EXPECT_EQ(refused.exit_code, 3) << refused.output;
  EXPECT_TRUE(Contains(refused.output,
                       "authentication: " + std::to_string(events - 1) +
                           " events verified, 2 refused (0 without a trailer, "
                           "1 with a MAC that is not the key's, 1 replayed)"))
      << refused.output;
  EXPECT_TRUE(Contains(refused.output, "compare: " + all + " of " + all))
      << refused.output;

  // replay.sh --key-file: the log verifies, and is replayed with its
  // original signatures. A process with the key that never heard them
  // accepts every replayed final action once; the second replay is refused
  // whole, as replays.
  const size_t action_line = counted.output.find("HBF_ACTION ");
  ASSERT_NE(action_line, std::string::npos) << counted.output;
  const long logged_actions =
      std::stol(counted.output.substr(action_line + 11));
  ASSERT_GT(logged_actions, 300);
  const std::string url = "udpm://239.255.76.67:7869?ttl=0";
  RunKey key{};
  {
    std::ifstream in(dir + "/run.key", std::ios::binary);
    in.read(reinterpret_cast<char*>(key.data()), key.size());
  }
  LcmBus listener(url);
  listener.SetRunKey(key);
  std::atomic<long> heard{0};
  listener.Subscribe<final_action_t>(
      "HBF_ACTION", [&](const final_action_t&, const std::string&) { ++heard; },
      /*filter_run=*/false);
  std::atomic<bool> stop{false};
  std::thread receiver([&] {
    while (!stop) listener.HandleTimeout(20);
  });
  const std::string replay = "launch_scripts/replay.sh " + log +
                             " --speed 20 --channels HBF_ACTION --lcm-url '" +
                             url + "' --key-file " + dir + "/run.key";
  const auto first = RunCommand(replay);
  EXPECT_EQ(first.exit_code, 0) << first.output;
  EXPECT_TRUE(Contains(first.output, "every event of " + log + " verifies"))
      << first.output;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(heard.load(), logged_actions);
  EXPECT_EQ(listener.counters().unauthenticated.load(), 0);
  const auto second = RunCommand(replay);
  EXPECT_EQ(second.exit_code, 0) << second.output;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  stop = true;
  receiver.join();
  EXPECT_EQ(heard.load(), logged_actions);
  EXPECT_EQ(listener.counters().unauthenticated.load(), logged_actions);
  EXPECT_TRUE(Contains(listener.last_auth_error(), "a replayed message"))
      << listener.last_auth_error();
  // Another key: replay.sh refuses before it publishes anything.
  const auto other =
      RunCommand("launch_scripts/replay.sh " + log + " --lcm-url '" + url +
                 "' --key-file " + dir + "/other.key");
  EXPECT_EQ(other.exit_code, 2) << other.output;
  EXPECT_TRUE(Contains(other.output, "refusing to replay")) << other.output;
}

}  // namespace
}  // namespace hbf
