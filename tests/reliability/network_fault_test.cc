// Hostile and unlucky networks (issue "Hostile and unlucky", items 3-5): a
// learner host whose link goes down and comes back without its multicast
// route, a learner host cut off for a while or for good, and a second
// process started for a member that already runs. Each run that did not
// complete as asked ends non-zero and says why; files hold whole rows.
#include <signal.h>
#include <unistd.h>

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

constexpr const char* kGroup = "udpm://239.255.76.67:";
// A wide member 0 on the sim's host paces the run (every step waits for its
// updates), so that it lasts long enough for the faults and the recovery.
constexpr const char* kPaced = " --member.0.layer1 300 --member.0.layer2 300";

int EpisodesDone(const std::string& run) {
  return static_cast<int>(ReadCsv(run + "/episodes.csv").size()) - 1;
}

std::string LearnerLog(const std::string& dir, int member) {
  char name[64];
  std::snprintf(name, sizeof(name), "/logs/learner_%02d.log", member);
  return ReadText(dir + name);
}

std::string LearnerCsv(const std::string& dir, int member) {
  char name[64];
  std::snprintf(name, sizeof(name), "/learner_%02d.csv", member);
  return dir + name;
}

// The missing count of `member` in the last `episodes` episodes of
// arbiter.csv.
double MissingAtTheEnd(const std::string& run, int member, int episodes) {
  const auto rows = ReadCsv(run + "/arbiter.csv");
  std::vector<double> missing;
  for (size_t r = 1; r < rows.size(); ++r) {
    if (rows[r].size() == rows[0].size() &&
        rows[r][2] == std::to_string(member)) {
      missing.push_back(std::stod(rows[r][7]));
    }
  }
  double sum = 0;
  for (size_t i = missing.size() > static_cast<size_t>(episodes)
                      ? missing.size() - static_cast<size_t>(episodes)
                      : 0;
       i < missing.size(); ++i) {
    sum += missing[i];
  }
  return sum;
}

// Item 3: a learner host's link goes down for 3 s, which flushes its
// multicast route; the learners still hear the run but every publish
// fails. They say so, loudly and again while it lasts; once the route is
// back they publish again by themselves, and the run says the members
// were lost for a while.
TEST(NetworkFaultTest, AMemberThatCannotPublishSaysSoAndRecovers) {
  const std::string dir = FreshDir("cannot_publish");
  const std::string run = dir + "/run";
  const std::string h2 = dir + "/h2";
  TestHosts hosts(2, 21);
  ASSERT_TRUE(hosts.ok());
  const std::string url = std::string(kGroup) + "7891?ttl=1";
  Background members(hosts.In(2,
                              "launch_scripts/run_members.sh --members 2-3 "
                              "--insecure --lcm-url '" +
                                  url + "' --run-id 7891 --out " + h2),
                     dir + "/h2.txt");
  Background script(
      hosts.In(1, LaunchLocal() + SmallRun(4, 14000, 7891, 7891) + kPaced +
                      " --ttl 1 --insecure --members 0-1"
                      " --run.out " +
                      run),
      dir + "/script.txt");
  ASSERT_TRUE(WaitFor([&] { return EpisodesDone(run) >= 3; }, 60))
      << script.Output() << members.Output();

  const std::string in_h2 = TestHosts::Exec(hosts.Name(2));
  ASSERT_EQ(RunCommand(in_h2 + "ip link set v2 down").exit_code, 0);
  sleep(3);
  ASSERT_EQ(RunCommand(in_h2 + "ip link set v2 up").exit_code, 0);
  // The route went with the link (nobody adds it back here).
  EXPECT_NE(RunCommand(in_h2 + "ip route get 239.255.76.67").exit_code, 0);
  const bool said_so = WaitFor(
      [&] { return Contains(LearnerLog(h2, 2), "cannot publish: "); }, 10);
  const int episodes_failing = EpisodesDone(run);
  // Said again while it lasts (every 5 s).
  sleep(6);
  const std::string failing_log = LearnerLog(h2, 2);
  ASSERT_EQ(RunCommand(in_h2 + "ip route add 224.0.0.0/4 dev v2").exit_code, 0);
  const bool recovered = WaitFor(
      [&] { return Contains(LearnerLog(h2, 3), "publishing again after "); },
      10);
  const int code = script.Wait(120);
  const std::string output = script.Output();
  EXPECT_EQ(members.Wait(30), 0) << members.Output();
  ASSERT_TRUE(said_so) << LearnerLog(h2, 2);
  EXPECT_TRUE(Contains(failing_log, "Network is unreachable")) << failing_log;
  size_t reports = 0;
  for (size_t p = failing_log.find("cannot publish: "); p != std::string::npos;
       p = failing_log.find("cannot publish: ", p + 1)) {
    reports++;
  }
  EXPECT_GE(reports, 2u) << failing_log;
  EXPECT_TRUE(recovered) << LearnerLog(h2, 3);
  // The run went on meanwhile, and completed, but not as asked.
  EXPECT_GT(EpisodesDone(run), episodes_failing);
  EXPECT_EQ(code, 4) << output;
  const std::string status = ReadText(run + "/status");
  EXPECT_EQ(status.rfind("completed, but members 2, 3 were lost for ", 0), 0u)
      << status;
  EXPECT_TRUE(Contains(status, "2: ")) << status;
  EXPECT_TRUE(Contains(status, " steps, back")) << status;
  EXPECT_TRUE(
      Contains(ReadText(run + "/summary.txt"), "members 2, 3 were lost for "));
  EXPECT_TRUE(Contains(output, "the run completed, but members 2, 3"))
      << output;
  // The learners' last words count the errors; after the route came back
  // they answered again.
  for (int m = 2; m <= 3; ++m) {
    const std::string log = LearnerLog(h2, m);
    EXPECT_GT(NumberAfter(log, "unauthenticated, "), 0) << log;
    EXPECT_TRUE(Contains(log, "(last: Network is unreachable)")) << log;
    EXPECT_EQ(MissingAtTheEnd(run, m, 3), 0) << m;
    ExpectWellFormedCsv(LearnerCsv(h2, m), 3);
  }
  ExpectWellFormedCsv(run + "/episodes.csv", 3);
  ExpectWellFormedCsv(run + "/arbiter.csv", 3);
}

// Adds a table to host `prefix` that drops every packet in and out.
void CutOff(const std::string& prefix) {
  const std::string nft = prefix + "nft ";
  ASSERT_EQ(RunCommand(nft + "add table inet hbfcut").exit_code, 0);
  for (const char* hook : {"input", "output"}) {
    ASSERT_EQ(RunCommand(nft + "add chain inet hbfcut " + hook +
                         " '{ type filter hook " + hook + " priority 0; }'")
                  .exit_code,
              0);
    ASSERT_EQ(
        RunCommand(nft + "add rule inet hbfcut " + hook + " drop").exit_code,
        0);
  }
}

// Item 4: two learner hosts cut off from the run; host 2 for 5 s (longer
// than run.peer_timeout_s), host 3 for good. Host 2's members wait for the
// sim and rejoin; host 3's member waits (learner.rejoin_timeout_s, 60 s)
// and is stopped after the run. The run completes, but says which members
// it lost and exits 4. (Giving up after the window: SimContactTest, and
// PeerLossTest for a window of 0.)
TEST(NetworkFaultTest, APartitionedMemberRejoinsAndOneCutOffIsReported) {
  RequireNft();
  const std::string dir = FreshDir("partition");
  const std::string run = dir + "/run";
  TestHosts hosts(3, 22);
  ASSERT_TRUE(hosts.ok());
  const std::string url = std::string(kGroup) + "7893?ttl=1";
  Background h2(hosts.In(2,
                         "launch_scripts/run_members.sh --members 2-3 "
                         "--insecure --lcm-url '" +
                             url + "' --run-id 7893 --out " + dir + "/h2"),
                dir + "/h2.txt");
  Background h3(hosts.In(3,
                         "launch_scripts/run_members.sh --members 4 "
                         "--insecure --lcm-url '" +
                             url + "' --run-id 7893 --out " + dir + "/h3"),
                dir + "/h3.txt");
  Background script(
      hosts.In(1, LaunchLocal() + SmallRun(5, 14000, 7893, 7893) + kPaced +
                      " --ttl 1 --insecure --members 0-1 --run.peer_timeout_s 2"
                      " --run.out " +
                      run),
      dir + "/script.txt");
  ASSERT_TRUE(WaitFor([&] { return EpisodesDone(run) >= 3; }, 60))
      << script.Output() << h2.Output() << h3.Output();
  const std::string in_h2 = TestHosts::Exec(hosts.Name(2));
  CutOff(in_h2);
  CutOff(TestHosts::Exec(hosts.Name(3)));
  sleep(5);
  const int episodes_cut = EpisodesDone(run);
  ASSERT_EQ(RunCommand(in_h2 + "nft delete table inet hbfcut").exit_code, 0);
  const bool back = WaitFor(
      [&] { return Contains(LearnerLog(dir + "/h2", 2), "sim back after "); },
      10);
  const int code = script.Wait(120);
  const std::string output = script.Output();
  EXPECT_EQ(h2.Wait(30), 0) << h2.Output();
  // Host 3's member still waits for the sim; stopped, it writes its files.
  EXPECT_TRUE(h3.Running());
  const std::string h3_log = LearnerLog(dir + "/h3", 4);
  EXPECT_TRUE(Contains(h3_log, "waiting up to 60 s more")) << h3_log;
  kill(-h3.pid(), SIGTERM);
  EXPECT_EQ(h3.Wait(30), 3) << h3.Output();
  EXPECT_FALSE(ReadText(dir + "/h3/checkpoints/member_04.ckpt").empty());
  ExpectWellFormedCsv(LearnerCsv(dir + "/h3", 4), 2);
  EXPECT_TRUE(back) << LearnerLog(dir + "/h2", 2);
  for (int m = 2; m <= 3; ++m) {
    const std::string log = LearnerLog(dir + "/h2", m);
    EXPECT_TRUE(Contains(log, "sim lost: silent for ")) << log;
    EXPECT_TRUE(Contains(log, "waiting up to 60 s more")) << log;
    EXPECT_TRUE(Contains(log, "] completed: ")) << log;
    EXPECT_TRUE(Contains(log, ", 1 rejoins;")) << log;
    // It answered again until the end.
    EXPECT_EQ(MissingAtTheEnd(run, m, 3), 0) << m;
    ExpectWellFormedCsv(LearnerCsv(dir + "/h2", m), 3);
  }

  EXPECT_GT(EpisodesDone(run), episodes_cut);
  EXPECT_EQ(code, 4) << output;
  const std::string status = ReadText(run + "/status");
  EXPECT_EQ(status.rfind("completed, but members 2, 3, 4 were lost for ", 0),
            0u)
      << status;
  EXPECT_TRUE(Contains(status, " steps, back; 3: ")) << status;
  EXPECT_TRUE(Contains(status, " steps, until the end)")) << status;
  EXPECT_TRUE(Contains(ReadText(run + "/summary.txt"),
                       "members 2, 3, 4 were lost for "));
  ExpectWellFormedCsv(run + "/episodes.csv", 3);
  ExpectWellFormedCsv(run + "/arbiter.csv", 3);
}

// Item 5: a second `hbf-learner --member 1` joins a running run, writing
// into the same folder. It is refused before it opens a file, naming the
// process that holds the member; the holder and the arbiter say so too;
// learner_01.csv and the checkpoint are the holder's alone.
TEST(NetworkFaultTest, ASecondLearnerOfOneMemberIsRefused) {
  const std::string dir = FreshDir("duplicate_member");
  const std::string run = dir + "/run";
  Background script(
      LaunchLocal() + SmallRun(2, 20000, 7895, 7895) + " --run.out " + run,
      dir + "/script.txt");
  ASSERT_TRUE(WaitFor([&] { return EpisodesDone(run) >= 2; }, 60))
      << script.Output();
  const auto holder = FindProcesses({"hbf-learner", "--member 1", "7895"});
  ASSERT_EQ(holder.size(), 1u);
  Background second(Bin("learner/hbf-learner") + " --member 1 --lcm-url '" +
                        kGroup + "7895?ttl=0' --run-id 7895 --out " + run,
                    dir + "/second.txt");
  const int second_code = second.Wait(15);
  const std::string words = second.Output();
  const int code = script.Wait(120);
  EXPECT_EQ(second_code, 2) << words;
  EXPECT_TRUE(Contains(words, "member 1 of run 7895 is already taken by pid " +
                                  std::to_string(holder[0]) + " on host "))
      << words;
  EXPECT_TRUE(
      Contains(words, "(this process: pid " + std::to_string(second.pid())))
      << words;
  EXPECT_FALSE(Contains(words, "joined run")) << words;  // built nothing
  EXPECT_EQ(code, 0) << script.Output();
  EXPECT_EQ(ReadText(run + "/status"), "completed\n");
  EXPECT_TRUE(Contains(LearnerLog(run, 1), "claims member 1 too"))
      << LearnerLog(run, 1);
  EXPECT_TRUE(Contains(
      ReadText(run + "/logs/arbiter.log"),
      "member 1 is claimed by two processes: pid " + std::to_string(holder[0])))
      << ReadText(run + "/logs/arbiter.log");
  EXPECT_EQ(SummaryValue(run + "/arbiter_summary.txt", "duplicate_members"), 1);
  // One writer: every episode once, in order, whole rows.
  ExpectWellFormedCsv(LearnerCsv(run, 1), 3);
  const auto episodes = Column(ReadCsv(LearnerCsv(run, 1)), "episode");
  std::vector<double> expected;
  for (int e = 0; e < EpisodesDone(run); ++e) expected.push_back(e);
  EXPECT_EQ(episodes, expected);
}

}  // namespace
}  // namespace hbf
