// Numerical trouble: a member whose networks hold NaN (as a diverged
// learner's do) proposes NaN; the ensemble keeps running, the arbiter
// excludes that member and counts it, the learner reports it, and every
// executed action is finite. Learning rates up to 100 are accepted, but
// Adam's bounded steps keep even those finite within a test's budget, so the
// divergence is injected through a checkpoint whose actor weights are NaN.
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "learner/checkpoint.h"
#include "learner/ddpg_agent.h"
#include "run/run_config.h"
#include "sim/env_factory.h"
#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

TEST(DivergenceTest, NanMemberIsExcludedAndEveryActionStaysFinite) {
  const std::string dir = FreshDir("divergence");
  const std::string run_flags = SmallRun(4, 1200, 7951, 951);

  // The member's configuration exactly as the run resolves it, so that the
  // checkpoint's fingerprint matches what hbf-learner builds.
  Settings settings = MakeRunSettings();
  settings.ParseIniFile(SourceDir() + "/configs/pendulum/pendulum.ini");
  settings.Set("run.members", "4");
  settings.Set("ddpg.layer1", "32");
  settings.Set("ddpg.layer2", "32");
  settings.Set("ddpg.observation_steps", "200");
  const RunConfig config = ResolveRunConfig(&settings);
  const auto env = MakeEnvironment(config.env, config.env_options);
  DdpgAgent agent(config.members[2].ddpg, env->Spec().encoded_dim,
                  env->Spec().action_min, env->Spec().action_max, 1, 2);
  agent.ddpg().actor().params().setConstant(
      std::numeric_limits<float>::quiet_NaN());
  const std::string checkpoint = dir + "/nan_member.ckpt";
  SaveCheckpoint(agent, checkpoint, false);

  const auto result =
      RunCommand(LaunchLocal() + run_flags + " --member.2.checkpoint " +
                 checkpoint + " --run.out " + dir + "/run");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::string run = dir + "/run";
  EXPECT_EQ(ReadText(run + "/status"), "completed\n");

  // Every executed action is finite.
  const auto actions = ReadCsv(run + "/actions.csv");
  ASSERT_GT(actions.size(), 1000u);
  for (double a : Column(actions, "a0")) ASSERT_TRUE(std::isfinite(a));

  // The arbiter excluded member 2 at every step and counted it.
  const auto arbiter = ReadCsv(run + "/arbiter.csv");
  const std::vector<double> members = Column(arbiter, "member");
  const std::vector<double> invalid = Column(arbiter, "invalid");
  const std::vector<double> steps = Column(arbiter, "steps");
  const std::vector<double> active = Column(arbiter, "active_steps");
  ASSERT_EQ(members.size(), invalid.size());
  for (size_t r = 0; r < members.size(); ++r) {
    if (members[r] == 2) {
      EXPECT_EQ(invalid[r], steps[r]) << "row " << r;
      EXPECT_EQ(active[r], 0) << "row " << r;
    } else {
      EXPECT_EQ(invalid[r], 0) << "row " << r;
    }
  }
  EXPECT_GE(SummaryValue(run + "/arbiter_summary.txt", "proposals_invalid"),
            1000);

  // The learner reports its non-finite actions and its divergence.
  const auto learner = ReadCsv(run + "/learner_02.csv");
  double nonfinite_actions = 0;
  for (double x : Column(learner, "nonfinite_actions")) nonfinite_actions += x;
  EXPECT_GE(nonfinite_actions, 1000);
  EXPECT_EQ(Column(learner, "diverged").back(), 1);
  // The others are untouched.
  for (double x :
       Column(ReadCsv(run + "/learner_01.csv"), "nonfinite_actions")) {
    EXPECT_EQ(x, 0);
  }
}

}  // namespace
}  // namespace hbf
