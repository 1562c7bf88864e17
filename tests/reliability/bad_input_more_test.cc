// Bad input beyond tests/integration/bad_input_test.cc: unknown sections
// and keys in files, out-of-range values, checkpoints that do not fit the
// run or are unreadable, truncated logs, bad action files. Each: a message
// naming the problem, exit code 2, and no run folder that looks complete.
#include <string>

#include <gtest/gtest.h>

#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

void ExpectBadInput(const std::string& command, const std::string& message) {
  const auto result = RunCommand(command);
  EXPECT_EQ(result.exit_code, 2) << command << "\n" << result.output;
  EXPECT_TRUE(Contains(result.output, message)) << command << "\n"
                                                << result.output;
}

TEST(BadInputMoreTest, ConfigurationKeysAndRanges) {
  const std::string sim = Bin("sim/hbf-sim") + " --check";
  const std::string dir = FreshDir("badcfg");
  RunCommand("printf '[run]\\nsteps = 10\\n[colour]\\nred = 1\\n' > " + dir +
             "/section.ini");
  ExpectBadInput(sim + " --config " + dir + "/section.ini", "colour.red");
  ExpectBadInput(sim + " --member.2.colour red", "member.2.colour");
  ExpectBadInput(sim + " --ddpg.tau 0", "ddpg.tau = 0");
  ExpectBadInput(sim + " --ddpg.actor_lr 1000", "ddpg.actor_lr = 1000");
  ExpectBadInput(sim + " --ddpg.critic_lr 0", "ddpg.critic_lr = 0");
  ExpectBadInput(sim + " --ddpg.batch_size 0", "batch_size = 0");
  ExpectBadInput(sim + " --run.members 65", "run.members");
  ExpectBadInput(sim + " --run.peer_timeout_s 0.1", "run.peer_timeout_s");
  ExpectBadInput(sim + " --run.resend_ms 1", "run.resend_ms");
  ExpectBadInput(sim + " --arbiter.heartbeat_timeout_ms 10",
                 "arbiter.heartbeat_timeout_ms");
  ExpectBadInput(sim + " --ddpg.reward_scale nan", "reward_scale = nan");
  ExpectBadInput(sim + " --ddpg.memory_size 100 --ddpg.observation_steps 200",
                 "observation_steps");
  ExpectBadInput(sim + " --lcm.url 'udpm://239.255.76.67:7667?ttl=x'", "ttl");
  // The launch script stops before anything starts; no folder is left.
  ExpectBadInput(LaunchLocal() +
                     "configs/pendulum/pendulum.ini --ddpg.tau 2 --run.out " +
                     dir + "/run",
                 "tau = 2");
  EXPECT_EQ(RunCommand("test -e " + dir + "/run").exit_code, 1);
}

TEST(BadInputMoreTest, CheckpointsThatDoNotFitOrCannotBeRead) {
  const std::string dir = FreshDir("badckpt");
  // A real pendulum checkpoint (a short single-learner run), a truncated
  // copy and a file of garbage.
  const auto train =
      RunCommand(Bin("learner/hbf-train-single") +
                 " --env pendulum --steps 300 --layer1 32 --layer2 32 "
                 "--observation_steps 100 --out " +
                 dir + "/single");
  ASSERT_EQ(train.exit_code, 0) << train.output;
  const auto found = RunCommand("ls " + dir + "/single/checkpoint.bin");
  const std::string good = found.output.substr(0, found.output.find('\n'));
  ASSERT_FALSE(good.empty()) << train.output;
  RunCommand("head -c 200 '" + good + "' > " + dir + "/truncated.ckpt");
  RunCommand("printf 'not a checkpoint at all' > " + dir + "/garbage.ckpt");

  // Members 1 and 2 cannot load theirs: each exits 2 naming its file; the
  // run goes on without them (exit 4) and says so.
  const std::string run = dir + "/run";
  const auto script =
      RunCommand(LaunchLocal() + SmallRun(3, 200, 7941, 941) +
                 " --run.start_timeout_s 3 --member.1.checkpoint " + dir +
                 "/truncated.ckpt --member.2.checkpoint " + dir +
                 "/garbage.ckpt --run.out " + run);
  EXPECT_EQ(script.exit_code, 4) << script.output;
  EXPECT_TRUE(Contains(script.output, "learner 1 exited with code 2"));
  EXPECT_TRUE(Contains(script.output, "learner 2 exited with code 2"));
  EXPECT_TRUE(Contains(ReadText(run + "/logs/learner_01.log"),
                       dir + "/truncated.ckpt"));
  EXPECT_TRUE(
      Contains(ReadText(run + "/logs/learner_02.log"), dir + "/garbage.ckpt"));
  EXPECT_TRUE(Contains(ReadText(run + "/logs/sim.log"), "absent: 1 2"));

  // A pendulum checkpoint for a half-cheetah member: the dimensions differ.
  // With --strict the run stops; its status never says completed.
  const std::string cheetah = dir + "/cheetah";
  const auto strict = RunCommand(
      LaunchLocal() +
      "configs/half_cheetah/half_cheetah.ini --strict --port 7942 "
      "--run.members 2 "
      "--run.max_episodes 1 --run.start_timeout_s 3 --member.0.layer1 32 "
      "--member.0.layer2 32 --member.1.layer1 32 --member.1.layer2 32 "
      "--member.1.checkpoint '" +
      good + "' --run.out " + cheetah);
  EXPECT_EQ(strict.exit_code, 1) << strict.output;
  EXPECT_TRUE(Contains(strict.output, "learner 1 exited with code 2"));
  const std::string log = ReadText(cheetah + "/logs/learner_01.log");
  EXPECT_TRUE(Contains(log, good)) << log;
  EXPECT_NE(ReadText(cheetah + "/status"), "completed\n");
  EXPECT_FALSE(ReadText(cheetah + "/status").empty());
}

TEST(BadInputMoreTest, TruncatedLogsAndBadActionFiles) {
  const std::string dir = FreshDir("badfiles");
  // A real log, cut in the middle of an event.
  const auto script = RunCommand(LaunchLocal() + SmallRun(2, 100, 7943, 943) +
                                 " --log --run.out " + dir + "/run");
  ASSERT_EQ(script.exit_code, 0) << script.output;
  const std::string log = dir + "/run/run.lcmlog";
  RunCommand("head -c $(( $(stat -c %s " + log + ") / 2 + 7 )) " + log + " > " +
             dir + "/cut.lcmlog");
  const std::string offline = Bin("arbiter/hbf-arbiter-offline");
  // A cut log (a logger killed mid-write) is read up to its last whole
  // event, with a warning that says where it was cut.
  const auto cut = RunCommand(offline + " --input " + dir +
                              "/cut.lcmlog --compare --output /dev/null");
  EXPECT_EQ(cut.exit_code, 0) << cut.output;
  EXPECT_TRUE(Contains(cut.output, "warning: " + dir + "/cut.lcmlog: only "))
      << cut.output;
  EXPECT_TRUE(Contains(cut.output, "the rest is ignored")) << cut.output;
  RunCommand("printf 'garbage' > " + dir + "/garbage.lcmlog");
  ExpectBadInput(offline + " --input " + dir + "/garbage.lcmlog",
                 "garbage.lcmlog");
  ExpectBadInput(offline + " --input " + dir + "/none.lcmlog", "none.lcmlog");

  const std::string openloop =
      Bin("sim/hbf-openloop") + " --env pendulum --seed 0 ";
  RunCommand("printf '0.5\\nfast\\n' > " + dir + "/word.csv");
  ExpectBadInput(openloop + "--actions " + dir + "/word.csv", "word.csv");
  RunCommand("printf '0.5\\nnan\\n' > " + dir + "/nan.csv");
  ExpectBadInput(openloop + "--actions " + dir + "/nan.csv", "nan.csv");
  RunCommand("printf '0.5,1\\n' > " + dir + "/wide.csv");
  ExpectBadInput(openloop + "--actions " + dir + "/wide.csv", "wide.csv");
  ExpectBadInput(openloop + "--actions " + dir + "/none.csv", "none.csv");
}

}  // namespace
}  // namespace hbf
