// Other traffic: two runs at once on one host do not hear each other;
// messages of another run, replayed old messages, undecodable datagrams and
// arrays of the wrong width are counted and ignored, and change nothing.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "common/lcm_bus.h"
#include "hbf/final_action_t.hpp"
#include "hbf/proposal_t.hpp"
#include "hbf/step_t.hpp"
#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

constexpr int kEach = 20;  // injected messages of each kind

void SendRawUdp(int port, const std::string& bytes) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<uint16_t>(port));
  inet_pton(AF_INET, "239.255.76.67", &to.sin_addr);
  sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&to),
         sizeof(to));
  close(fd);
}

TEST(ForeignTrafficTest, TwoRunsAtOnceAndInjectedTrafficChangeNothing) {
  const std::string dir = FreshDir("foreign");
  // Two identical runs (same seed) at once on two ports: the undisturbed
  // one is the reference for the one that gets the injected traffic.
  const std::string common = " --run.seed 9";
  Background reference(LaunchLocal() + SmallRun(4, 3000, 7851, 851) + common +
                           " --run.out " + dir + "/reference",
                       dir + "/reference.txt");
  Background target(LaunchLocal() + SmallRun(4, 3000, 7852, 852) + common +
                        " --run.out " + dir + "/target",
                    dir + "/target.txt");
  // The same port again is refused while a run holds it (once the target's
  // script has taken the port: it makes the run folder after that).
  ASSERT_TRUE(WaitFor(
      [&] { return access((dir + "/target/logs").c_str(), F_OK) == 0; }, 60));
  const auto same_port = RunCommand(LaunchLocal() + SmallRun(4, 400, 7852, 9) +
                                    " --run.out " + dir + "/third");
  EXPECT_EQ(same_port.exit_code, 2) << same_port.output;
  EXPECT_TRUE(Contains(same_port.output, "port 7852 is in use"));

  LcmBus bus("udpm://239.255.76.67:7852?ttl=0");
  std::atomic<int64_t> current{-1};
  step_t seen_step{};  // a real step, to replay later
  std::atomic<bool> have_step{false};
  bus.Subscribe<step_t>("HBF_STEP", [&](const step_t& msg, const std::string&) {
    // Only the sim's steps (not those this test publishes).
    if (msg.run_id != 852 || msg.observation_dim != 3 || msg.step <= current) {
      return;
    }
    current = msg.step;
    if (!have_step && msg.step > 250 && msg.needs_action) {
      seen_step = msg;
      have_step = true;
    }
  });
  // Until a real step to replay was seen too: when this test subscribes
  // late, the first steps it hears may be past 300 and an episode end.
  while ((current < 300 || !have_step) && target.Running()) {
    bus.HandleTimeout(50);
  }
  ASSERT_GE(current, 300) << target.Output();
  ASSERT_TRUE(have_step) << target.Output();
  lcm::LCM raw("udpm://239.255.76.67:7852?ttl=0");
  const std::string garbage = "\x01\x02garbage, not an LCM message body";
  for (int i = 0; i < kEach; ++i) {
    bus.HandlePending();
    const int64_t now = current;
    // Another run's messages, well formed and for the current step.
    step_t step = seen_step;
    step.run_id = 853;
    step.step = now + 1;
    bus.Publish("HBF_STEP", step);
    proposal_t proposal{};
    proposal.run_id = 853;
    proposal.step = now;
    proposal.member = 1;
    proposal.action_dim = 1;
    proposal.action = {2.0f};
    bus.Publish("HBF_PROPOSAL_01", proposal);
    final_action_t action{};
    action.run_id = 853;
    action.step = now;
    action.action_dim = 1;
    action.action = {2.0f};
    bus.Publish("HBF_ACTION", action);
    // Undecodable: LCM frames with garbage inside, and raw garbage.
    raw.publish("HBF_STEP", garbage.data(), garbage.size());
    raw.publish("HBF_PROPOSAL_02", garbage.data(), garbage.size());
    raw.publish("HBF_ACTION", garbage.data(), garbage.size());
    SendRawUdp(7852, garbage);
    // This run, but of the wrong width or impossible: a 50-wide proposal for
    // a decided step, a member that does not exist, a step with wide arrays
    // (within the protocol's limits: wider ones are undecodable, see
    // forged_lengths_test.cc).
    proposal.run_id = 852;
    proposal.step = now - 3;
    proposal.action_dim = 50;
    proposal.action.assign(50, 0.5f);
    bus.Publish("HBF_PROPOSAL_01", proposal);
    proposal.step = now;
    proposal.member = 70;
    proposal.action_dim = 1;
    proposal.action = {0.5f};
    bus.Publish("HBF_PROPOSAL_70", proposal);
    step = seen_step;
    step.step = now + 1;
    step.observation_dim = 200;
    step.state_dim = 200;
    step.prev_observation.assign(200, 1.f);
    step.observation.assign(200, 1.f);
    step.state.assign(200, 1.0);
    bus.Publish("HBF_STEP", step);
    action.run_id = 852;
    action.step = now - 3;
    action.action_dim = 50;
    action.action.assign(50, 2.0f);
    bus.Publish("HBF_ACTION", action);
    // A replayed old step of this run.
    bus.Publish("HBF_STEP", seen_step);
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  }
  ASSERT_EQ(target.Wait(180), 0) << target.Output();
  ASSERT_EQ(reference.Wait(60), 0) << reference.Output();

  const std::string t = dir + "/target", r = dir + "/reference";
  EXPECT_EQ(ReadText(t + "/status"), "completed\n");
  // Counted: the arbiter...
  const std::string arbiter = t + "/arbiter_summary.txt";
  EXPECT_GE(SummaryValue(arbiter, "bus_foreign_run"), 2 * kEach);
  EXPECT_GE(SummaryValue(arbiter, "bus_undecodable"), 2 * kEach);
  EXPECT_GE(SummaryValue(arbiter, "proposals_ignored"), 2 * kEach);
  EXPECT_EQ(SummaryValue(arbiter, "proposals_invalid"), 0);
  // ...the sim...
  const std::string summary = ReadText(t + "/summary.txt");
  EXPECT_GE(NumberAfter(summary, "stale actions "), kEach) << summary;
  EXPECT_GE(NumberAfter(summary, "bus: "), kEach) << summary;
  EXPECT_GE(NumberAfter(summary, "undecodable, "), kEach) << summary;
  // ...and each learner: the huge and the replayed steps.
  for (int m = 0; m < 4; ++m) {
    char name[64];
    std::snprintf(name, sizeof(name), "/logs/learner_%02d.log", m);
    const std::string log = ReadText(t + name);
    EXPECT_TRUE(Contains(log, "ignoring step")) << log;
    const size_t end = log.rfind(" ignored");
    ASSERT_NE(end, std::string::npos) << log;
    const size_t start = log.rfind(' ', end - 1);
    EXPECT_GE(std::stol(log.substr(start + 1, end - start - 1)), 2 * kEach)
        << log;
    // The bus's drops are reported too: undecodable, then foreign-run.
    EXPECT_GE(NumberAfter(log, "bus: "), kEach) << log;
    EXPECT_GE(NumberAfter(log, "undecodable, "), kEach) << log;
  }
  // The reference heard none of it, nor the other run.
  EXPECT_EQ(SummaryValue(r + "/arbiter_summary.txt", "bus_foreign_run"), 0);
  EXPECT_EQ(SummaryValue(r + "/arbiter_summary.txt", "bus_undecodable"), 0);
  // And none of it changed anything: the same actions as the reference.
  EXPECT_EQ(ReadText(t + "/actions.csv"), ReadText(r + "/actions.csv"));
}

}  // namespace
}  // namespace hbf
