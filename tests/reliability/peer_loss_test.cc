// The arbiter or the sim killed in the middle of a run: the others notice
// within run.peer_timeout_s, write what they have and exit non-zero saying
// why; the files already written stay intact; the launch script reports it.
#include <signal.h>

#include <string>

#include <gtest/gtest.h>

#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

constexpr double kPeerTimeoutS = 2;

// Starts a long run, waits for its second episode, kills `victim` (a
// command-line fragment) with SIGKILL; returns the seconds from the kill
// to the script's end and its exit code.
void KillDuringRun(const std::string& dir, int port, const std::string& victim,
                   int* code, double* seconds, std::string* output) {
  const std::string run = dir + "/run";
  Background script(LaunchLocal() + SmallRun(4, 100000, port, port) +
                        " --run.peer_timeout_s 2 --run.out " + run,
                    dir + "/script.txt");
  ASSERT_TRUE(
      WaitFor([&] { return ReadCsv(run + "/episodes.csv").size() >= 3; }, 90))
      << script.Output();
  const auto pids = FindProcesses({victim, std::to_string(port)});
  ASSERT_EQ(pids.size(), 1u) << victim;
  const double start = NowSeconds();
  ASSERT_EQ(kill(pids[0], SIGKILL), 0);
  *code = script.Wait(60);
  *seconds = NowSeconds() - start;
  *output = script.Output();
  // What was written is intact: whole rows, nothing cut off.
  ExpectWellFormedCsv(run + "/episodes.csv", 3);
  ExpectWellFormedCsv(run + "/results.csv");
  ExpectWellFormedCsv(run + "/arbiter.csv", 2);
  for (int m = 0; m < 4; ++m) {
    char name[64];
    std::snprintf(name, sizeof(name), "/learner_%02d.csv", m);
    ExpectWellFormedCsv(run + name, 2);
  }
  EXPECT_EQ(ReadText(run + "/status").rfind("failed: ", 0), 0u)
      << ReadText(run + "/status");
}

TEST(PeerLossTest, KilledArbiterEndsTheRunAsFailed) {
  const std::string dir = FreshDir("arbiterlost");
  int code = 0;
  double seconds = 0;
  std::string output;
  KillDuringRun(dir, 7831, "hbf-arbiter", &code, &seconds, &output);
  EXPECT_EQ(code, 1) << output;
  EXPECT_LT(seconds, kPeerTimeoutS + 15) << output;
  EXPECT_TRUE(Contains(output, "arbiter exited with code 137")) << output;
  EXPECT_TRUE(Contains(output, "the run failed")) << output;
  const std::string run = dir + "/run";
  EXPECT_EQ(ReadText(run + "/status").rfind("failed: arbiter lost", 0), 0u)
      << ReadText(run + "/status");
  EXPECT_TRUE(Contains(ReadText(run + "/logs/sim.log"), "arbiter lost"));
  EXPECT_TRUE(Contains(ReadText(run + "/summary.txt"), "learning steps"));
  // The learners ended on the sim's run end and checkpointed.
  for (int m = 0; m < 4; ++m) {
    char name[64];
    std::snprintf(name, sizeof(name), "/checkpoints/member_%02d.ckpt", m);
    EXPECT_FALSE(ReadText(run + name).empty()) << name;
  }
}

TEST(PeerLossTest, KilledSimIsNoticedByTheArbiterAndTheLearners) {
  const std::string dir = FreshDir("simlost");
  int code = 0;
  double seconds = 0;
  std::string output;
  KillDuringRun(dir, 7832, "hbf-sim", &code, &seconds, &output);
  EXPECT_EQ(code, 1) << output;
  EXPECT_LT(seconds, kPeerTimeoutS + 15) << output;
  EXPECT_TRUE(Contains(output, "hbf-sim was killed by signal 9")) << output;
  const std::string run = dir + "/run";
  EXPECT_EQ(ReadText(run + "/status"),
            "failed: hbf-sim was killed by signal 9\n");
  // The arbiter and every learner noticed, wrote what they had, exited 1.
  EXPECT_TRUE(Contains(ReadText(run + "/logs/arbiter.log"), "sim lost"));
  EXPECT_TRUE(
      Contains(ReadText(run + "/arbiter_summary.txt"), "outcome sim lost"));
  EXPECT_TRUE(Contains(output, "arbiter exited with code 1")) << output;
  for (int m = 0; m < 4; ++m) {
    char name[64];
    std::snprintf(name, sizeof(name), "/logs/learner_%02d.log", m);
    EXPECT_TRUE(Contains(ReadText(run + name), "sim lost")) << name;
    std::snprintf(name, sizeof(name), "/checkpoints/member_%02d.ckpt", m);
    EXPECT_FALSE(ReadText(run + name).empty()) << name;
  }
}

}  // namespace
}  // namespace hbf
