#include "learner/single_trainer.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/files.h"

namespace hbf {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

TEST(SingleTrainerTest, ProtocolAndFiles) {
  const std::string out = (fs::temp_directory_path() /
                           ("hbf_single_trainer_" + std::to_string(::getpid())))
                              .string();
  SingleTrainerOptions o;
  o.env = "pendulum";
  o.steps = 2050;  // 21 learning episodes of 100 steps, checked at start
  o.seed = 3;
  o.out_dir = out;
  o.ddpg.layer1 = 32;
  o.ddpg.layer2 = 16;
  const SingleTrainerResult r = RunSingleTrainer(o);
  EXPECT_EQ(r.learning_steps, 2100);
  EXPECT_EQ(r.learning_episodes, 21);
  ASSERT_EQ(r.tests.size(), 2u);  // episodes 10 and 21
  EXPECT_EQ(r.tests[0].learning_episodes, 10);
  EXPECT_EQ(r.tests[0].learning_steps, 1000);
  EXPECT_EQ(r.tests[1].learning_steps, 2000);
  // Updates start at the 1000th stored transition, 4 per step.
  EXPECT_EQ(r.updates, 4 * (2100 - 999));
  const auto results = Lines(out + "/results.csv");
  ASSERT_EQ(results.size(), 3u);
  EXPECT_EQ(results[0], "learning_episodes,learning_steps,test_return,wall_s");
  EXPECT_EQ(results[1].rfind("10,1000,", 0), 0u);
  const auto episodes = Lines(out + "/episodes.csv");
  ASSERT_EQ(episodes.size(), 24u);
  EXPECT_EQ(episodes[0],
            "episode,test,steps,return,absorbed,learning_episodes,"
            "learning_steps,wall_s");
  EXPECT_EQ(episodes[11].rfind("10,1,100,", 0), 0u);
  EXPECT_TRUE(fs::exists(out + "/checkpoint.bin"));
  EXPECT_TRUE(fs::exists(out + "/config.ini"));

  // The same seed reproduces the test returns exactly; the checkpoint
  // resumes with learning off (no updates).
  SingleTrainerOptions again = o;
  again.out_dir.clear();
  const SingleTrainerResult r2 = RunSingleTrainer(again);
  EXPECT_EQ(r2.tests[1].test_return, r.tests[1].test_return);
  SingleTrainerOptions frozen = again;
  frozen.checkpoint_in = out + "/checkpoint.bin";
  frozen.learning = false;
  frozen.steps = 1000;
  const SingleTrainerResult r3 = RunSingleTrainer(frozen);
  EXPECT_EQ(r3.updates, r.updates);  // the counter came from the file
  // 10 learning episodes, then the test episode closing the block (the
  // schedule runs it even though the budget is spent).
  ASSERT_EQ(r3.tests.size(), 1u);
  EXPECT_EQ(r3.tests[0].learning_steps, 1000);
  fs::remove_all(out);
}

TEST(SingleTrainerTest, BadOptionsAreRefused) {
  SingleTrainerOptions o;
  o.env = "moon_lander";
  EXPECT_THROW(RunSingleTrainer(o), std::invalid_argument);
  o.env = "pendulum";
  o.ddpg.batch_size = 0;
  EXPECT_THROW(RunSingleTrainer(o), std::invalid_argument);
}

// The bounded learning check: one good pendulum learner.
TEST(SingleTrainerLearningTest, PendulumLearnsToSwingUp) {
  SingleTrainerOptions o;
  o.env = "pendulum";
  o.steps = HBF_PENDULUM_STEPS;
  o.seed = 2;
  o.ddpg.actor_lr = 1e-3;
  o.ddpg.critic_lr = 1e-3;
  o.ddpg.layer1 = HBF_PENDULUM_L1;
  o.ddpg.layer2 = HBF_PENDULUM_L2;
  o.progress = &std::cout;
  o.progress_interval_s = 10;
  const SingleTrainerResult r = RunSingleTrainer(o);
  const double mean = r.MeanLastTestReturns(10);
  std::cout << "pendulum: " << r.learning_steps << " learning steps, "
            << r.wall_s << " s, mean of the last 10 test returns " << mean
            << "\n";
  EXPECT_FALSE(r.diverged);
  EXPECT_GT(mean, -1000.0);
}

}  // namespace
}  // namespace hbf
