// Forged lengths (issue 17): every length field of every message type,
// forged to 2^28, 2^31 - 1, -1, -2^31 and one above its limit, plus a cut
// copy of each type, sent over real udpm to every process of a small run
// (the sim, four learners, the arbiter, the logger) on the channels each
// type travels on, once with the run's own id and once with another run's.
// Each process counts exactly the forged messages it hears: its own run's
// as undecodable, the other run's as foreign (dropped before decoding;
// run_announce_t is not run-filtered, so those are undecodable too). No
// process's peak resident memory grows by 1 MB, and the run's actions equal
// those of an undisturbed twin run. The plant protocol's types (run.env =
// external, the only runs whose processes subscribe to them) the same way,
// to hbf-sim and hbf-plant of a run with the pendulum as a plant process.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "common/lcm_bus.h"
#include "tests/common/wire_samples.h"
#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

constexpr int kPort = 7856;
constexpr int64_t kRunId = 856;
constexpr int64_t kOtherRunId = 857;
constexpr int kMembers = 4;
constexpr int kPlantPort = 7858;
constexpr int64_t kPlantRunId = 858;

// The forged copies of type `Msg` of run `run_id`: every forged length of
// every length field, and the message cut one byte short.
template <class Msg>
std::vector<std::vector<uint8_t>> Forgeries(int64_t run_id, Rng* rng) {
  const WireLayout& layout = WireRules<Msg>::Layout();
  std::vector<std::vector<uint8_t>> out;
  const std::vector<uint8_t> minimal =
      SampleEncoding(layout, rng, run_id, true);
  for (const int field : LengthFields(layout)) {
    for (const int64_t length : ForgedLengths(layout, field)) {
      out.push_back(WithLength(layout, minimal, field, length));
    }
  }
  std::vector<uint8_t> cut = SampleEncoding(layout, rng, run_id);
  cut.pop_back();
  out.push_back(cut);
  return out;
}

// What one process is expected to count.
struct Expected {
  long undecodable = 0;
  long foreign = 0;
};

// Sends the forgeries of `Msg` on `channel` and adds them to the counts of
// the processes in `filtered` (run-filtered subscriptions) and
// `unfiltered`.
template <class Msg>
void Send(lcm::LCM* raw, const std::string& channel, Rng* rng,
          const std::vector<std::string>& filtered,
          const std::vector<std::string>& unfiltered,
          std::map<std::string, Expected>* expected) {
  for (const int64_t run : {kRunId, kOtherRunId}) {
    const auto forged = Forgeries<Msg>(run, rng);
    for (const auto& bytes : forged) {
      ASSERT_FALSE(bytes.empty());
      ASSERT_EQ(raw->publish(channel, bytes.data(),
                             static_cast<unsigned>(bytes.size())),
                0);
      usleep(2000);  // paced: nothing is lost to a full socket buffer
    }
    const long n = static_cast<long>(forged.size());
    for (const std::string& p : filtered) {
      (run == kRunId ? (*expected)[p].undecodable : (*expected)[p].foreign) +=
          n;
    }
    for (const std::string& p : unfiltered) (*expected)[p].undecodable += n;
  }
}

// Peak resident memory (VmHWM) of process `pid`, kB; -1 when unreadable.
long PeakResidentKb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

// Half a second after the forgeries, no process's peak resident memory
// grew by a megabyte.
template <class Pids>
void ExpectHarmless(const Pids& pids,
                    std::map<std::string, long>& peak_before) {
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  for (const auto& [role, pid] : pids) {
    const long growth = PeakResidentKb(pid) - peak_before[role];
    std::printf("%s: peak resident %ld kB, +%ld kB after the forgeries\n",
                role.c_str(), peak_before[role], growth);
    EXPECT_GE(peak_before[role], 0) << role;
    EXPECT_LT(growth, 1024) << role;
  }
}

// The run in `run` completed, and hbf-sim's summary counted what it heard.
void ExpectSimCounted(const std::string& run, const Expected& sim) {
  EXPECT_EQ(ReadText(run + "/status"), "completed\n");
  const std::string summary = ReadText(run + "/summary.txt");
  EXPECT_EQ(NumberAfter(summary, "bus: "), sim.undecodable) << summary;
  EXPECT_EQ(NumberAfter(summary, "undecodable, "), sim.foreign) << summary;
}

TEST(ForgedLengthsTest, EveryForgedLengthToEveryProcessIsCountedAndHarmless) {
  const std::string dir = FreshDir("forged");
  const std::string common = " --run.seed 11 --log";
  Background reference(LaunchLocal() + SmallRun(kMembers, 1500, 7855, 855) +
                           common + " --run.out " + dir + "/reference",
                       dir + "/reference.txt");
  Background target(LaunchLocal() + SmallRun(kMembers, 1500, kPort, kRunId) +
                        common + " --run.out " + dir + "/target",
                    dir + "/target.txt");
  const std::string url =
      "udpm://239.255.76.67:" + std::to_string(kPort) + "?ttl=0";
  LcmBus bus(url);
  std::atomic<int64_t> current{-1};
  bus.Subscribe<step_t>(kStepChannel,
                        [&](const step_t& msg, const std::string&) {
                          if (msg.step > current) current = msg.step;
                        });
  // Past the warm-up (200 observation steps): the learners train and their
  // memory is in its steady state.
  while (current < 400 && target.Running()) bus.HandleTimeout(50);
  ASSERT_GE(current, 400) << target.Output();

  // Every process of the target run, by role.
  const std::string port = std::to_string(kPort);
  std::map<std::string, pid_t> pids;
  auto find = [&](const std::string& role, std::vector<std::string> parts) {
    parts.push_back(port);
    const auto found = FindProcesses(parts);
    ASSERT_EQ(found.size(), 1u) << role;
    pids[role] = found[0];
  };
  find("sim", {"hbf-sim"});
  find("arbiter", {"hbf-arbiter"});
  find("logger", {"hbf-logger"});
  for (int m = 0; m < kMembers; ++m) {
    find("learner" + std::to_string(m),
         {"hbf-learner", "--member " + std::to_string(m)});
  }
  ASSERT_EQ(pids.size(), 3u + kMembers);
  std::map<std::string, long> peak_before;
  for (const auto& [role, pid] : pids) peak_before[role] = PeakResidentKb(pid);

  lcm::LCM raw(url);
  Rng rng(17);
  std::map<std::string, Expected> expected;
  std::vector<std::string> learners;
  for (int m = 0; m < kMembers; ++m) {
    learners.push_back("learner" + std::to_string(m));
  }
  std::vector<std::string> learners_arbiter = learners;
  learners_arbiter.push_back("arbiter");
  std::vector<std::string> everyone = learners_arbiter;
  everyone.push_back("sim");
  Send<step_t>(&raw, kStepChannel, &rng, learners_arbiter, {}, &expected);
  Send<proposal_t>(&raw, ProposalChannel(1), &rng, {"arbiter"}, {}, &expected);
  Send<final_action_t>(&raw, kActionChannel, &rng, {"sim"}, {}, &expected);
  Send<arbiter_status_t>(&raw, kArbiterStatusChannel, &rng, {"sim"}, {},
                         &expected);
  Send<learner_status_t>(&raw, LearnerStatusChannel(0), &rng,
                         {"arbiter", "learner0"}, {}, &expected);
  Send<ready_t>(&raw, kReadyChannel, &rng, everyone, {}, &expected);
  Send<episode_result_t>(&raw, kEpisodeChannel, &rng, {"arbiter"}, {},
                         &expected);
  // The learners and the arbiter (started with --run-id) hear HBF_RUN_END
  // twice: their run's subscription (run-filtered) and RunWatcher's (not
  // run-filtered: a run may end before it was announced), and each
  // subscription counts what it cannot decode.
  Send<run_end_t>(&raw, kRunEndChannel, &rng, learners_arbiter,
                  learners_arbiter, &expected);
  Send<checkpoint_request_t>(&raw, kCheckpointChannel, &rng, learners, {},
                             &expected);
  // HBF_RUN is not run-filtered: another run's forged announcements are
  // decoded, so they are undecodable too.
  Send<run_announce_t>(&raw, kRunChannel, &rng, {}, learners_arbiter,
                       &expected);
  ExpectHarmless(pids, peak_before);
  ASSERT_EQ(target.Wait(180), 0) << target.Output();
  ASSERT_EQ(reference.Wait(60), 0) << reference.Output();
  const std::string t = dir + "/target", r = dir + "/reference";
  ExpectSimCounted(t, expected["sim"]);
  const std::string arbiter = t + "/arbiter_summary.txt";
  EXPECT_EQ(SummaryValue(arbiter, "bus_undecodable"),
            expected["arbiter"].undecodable);
  EXPECT_EQ(SummaryValue(arbiter, "bus_foreign_run"),
            expected["arbiter"].foreign);
  for (int m = 0; m < kMembers; ++m) {
    char name[64];
    std::snprintf(name, sizeof(name), "/logs/learner_%02d.log", m);
    const std::string log = ReadText(t + name);
    const Expected& e = expected["learner" + std::to_string(m)];
    EXPECT_EQ(NumberAfter(log, "bus: "), e.undecodable) << log;
    EXPECT_EQ(NumberAfter(log, "undecodable, "), e.foreign) << log;
  }
  std::printf(
      "expected undecodable/foreign: sim %ld/%ld, arbiter %ld/%ld, "
      "learner 0 %ld/%ld, learner 1 %ld/%ld\n",
      expected["sim"].undecodable, expected["sim"].foreign,
      expected["arbiter"].undecodable, expected["arbiter"].foreign,
      expected["learner0"].undecodable, expected["learner0"].foreign,
      expected["learner1"].undecodable, expected["learner1"].foreign);
  EXPECT_EQ(ReadText(t + "/actions.csv"), ReadText(r + "/actions.csv"));
  EXPECT_FALSE(ReadText(t + "/actions.csv").empty());
}

// The plant protocol: plant_spec_t (not run-filtered: a plant's spec
// carries run id 0 until it is commanded, so another run's forgeries are
// undecodable too) and plant_state_t reach hbf-sim, plant_command_t (not
// run-filtered either) hbf-plant. The run's actions equal those of an
// undisturbed twin with its plant.
TEST(ForgedLengthsTest, EveryForgedPlantMessageIsCountedAndHarmless) {
  const std::string dir = FreshDir("forged_plant");
  const std::string common = " --run.seed 12 --plant pendulum";
  Background reference(LaunchLocal() + SmallRun(2, 1200, 7857, 857) + common +
                           " --run.out " + dir + "/reference",
                       dir + "/reference.txt");
  // The port and run id are kPlantPort and kPlantRunId.
  Background target(LaunchLocal() + SmallRun(2, 1200, 7858, 858) + common +
                        " --run.out " + dir + "/target",
                    dir + "/target.txt");
  const std::string url =
      "udpm://239.255.76.67:" + std::to_string(kPlantPort) + "?ttl=0";
  LcmBus bus(url);
  std::atomic<int64_t> current{-1};
  bus.Subscribe<step_t>(kStepChannel,
                        [&](const step_t& msg, const std::string&) {
                          if (msg.step > current) current = msg.step;
                        });
  while (current < 400 && target.Running()) bus.HandleTimeout(50);
  ASSERT_GE(current, 400) << target.Output();

  const std::string port = std::to_string(kPlantPort);
  std::map<std::string, pid_t> pids;
  for (const auto& [role, binary] :
       {std::pair<std::string, std::string>{"sim", "hbf-sim"},
        {"plant", "hbf-plant"}}) {
    const auto found = FindProcesses({binary, port});
    ASSERT_EQ(found.size(), 1u) << role;
    pids[role] = found[0];
  }
  std::map<std::string, long> peak_before;
  for (const auto& [role, pid] : pids) peak_before[role] = PeakResidentKb(pid);

  lcm::LCM raw(url);
  Rng rng(18);
  std::map<std::string, Expected> expected;
  // Send() counts the run's own forgeries as undecodable and another run's
  // as foreign for the run-filtered subscribers: the ids of this run.
  auto send_plant = [&](auto* type, const std::string& channel,
                        const std::vector<std::string>& filtered,
                        const std::vector<std::string>& unfiltered) {
    using Msg = std::remove_pointer_t<decltype(type)>;
    for (const int64_t run : {kPlantRunId, kOtherRunId}) {
      const auto forged = Forgeries<Msg>(run, &rng);
      for (const auto& bytes : forged) {
        ASSERT_FALSE(bytes.empty());
        ASSERT_EQ(raw.publish(channel, bytes.data(),
                              static_cast<unsigned>(bytes.size())),
                  0);
        usleep(2000);
      }
      const long n = static_cast<long>(forged.size());
      for (const std::string& p : filtered) {
        (run == kPlantRunId ? expected[p].undecodable : expected[p].foreign) +=
            n;
      }
      for (const std::string& p : unfiltered) expected[p].undecodable += n;
    }
  };
  send_plant(static_cast<plant_spec_t*>(nullptr), kPlantSpecChannel, {},
             {"sim"});
  send_plant(static_cast<plant_state_t*>(nullptr), kPlantStateChannel, {"sim"},
             {});
  send_plant(static_cast<plant_command_t*>(nullptr), kPlantCommandChannel, {},
             {"plant"});
  ExpectHarmless(pids, peak_before);
  ASSERT_EQ(target.Wait(180), 0) << target.Output();
  ASSERT_EQ(reference.Wait(60), 0) << reference.Output();
  const std::string t = dir + "/target", r = dir + "/reference";
  ExpectSimCounted(t, expected["sim"]);
  const std::string plant = ReadText(t + "/logs/plant.log");
  EXPECT_EQ(NumberAfter(plant, "bus: "), expected["plant"].undecodable)
      << plant;
  EXPECT_EQ(NumberAfter(plant, "undecodable, "), 0) << plant;
  std::printf("expected undecodable/foreign: sim %ld/%ld, plant %ld/0\n",
              expected["sim"].undecodable, expected["sim"].foreign,
              expected["plant"].undecodable);
  EXPECT_EQ(ReadText(t + "/actions.csv"), ReadText(r + "/actions.csv"));
  EXPECT_FALSE(ReadText(t + "/actions.csv").empty());
}

}  // namespace
}  // namespace hbf
