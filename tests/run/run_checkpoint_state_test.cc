// The sim's and the arbiter's parts of a whole-run checkpoint set
// (run/sim_checkpoint.h, run/arbiter_checkpoint.h).
#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "common/files.h"
#include "run/arbiter_checkpoint.h"
#include "run/sim_checkpoint.h"

namespace hbf {
namespace {

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/hbf_state_" + name;
}

void Write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

TEST(SimCheckpointTest, EveryFieldRoundTrips) {
  SimCheckpoint s;
  s.run_id = 77;
  s.set = 30;
  s.next_step = 3030;
  s.transitions = 2500;
  s.tally.learning_steps = 2500;
  s.tally.learning_episodes = 25;
  s.tally.episodes = 30;
  s.tally.test_returns = {-1500.25, -900.5, -200.125, -150, -151};
  Rng rng(9);
  rng.Normal();  // a spare normal pending
  s.env_rng = rng.GetState();
  s.wall_s = 12.5;
  s.decisions.safe_actions = 1;
  s.decisions.missing_member_steps = 2;
  s.decisions.learning_steps = 2500;
  s.decisions.active_count = {10, 20, 30, 40};
  s.resumes = 2;
  const std::string path = TempPath("sim");
  Write(path, EncodeSimCheckpoint(s));
  const SimCheckpoint b = ReadSimCheckpoint(path);
  EXPECT_EQ(b.run_id, 77);
  EXPECT_EQ(b.set, 30);
  EXPECT_EQ(b.next_step, 3030);
  EXPECT_EQ(b.transitions, 2500);
  EXPECT_EQ(b.tally.learning_steps, 2500);
  EXPECT_EQ(b.tally.learning_episodes, 25);
  EXPECT_EQ(b.tally.test_returns, s.tally.test_returns);
  Rng restored;
  restored.SetState(b.env_rng);
  EXPECT_EQ(restored.Normal(), rng.Normal());  // the spare, then a new pair
  EXPECT_EQ(restored.NextU64(), rng.NextU64());
  EXPECT_EQ(b.wall_s, 12.5);
  EXPECT_EQ(b.decisions.active_count, s.decisions.active_count);
  EXPECT_EQ(b.decisions.missing_member_steps, 2);
  EXPECT_EQ(b.resumes, 2);
}

TEST(SimCheckpointTest, InconsistentOrDamagedStateIsRefused) {
  SimCheckpoint s;
  s.set = 3;
  s.tally.episodes = 4;  // not the set's episode count
  const std::string path = TempPath("sim_bad");
  Write(path, EncodeSimCheckpoint(s));
  EXPECT_THROW(ReadSimCheckpoint(path), std::runtime_error);
  s.tally.episodes = 3;
  std::string bytes = EncodeSimCheckpoint(s);
  Write(path, bytes.substr(0, bytes.size() - 1));
  EXPECT_THROW(ReadSimCheckpoint(path), std::runtime_error);
  Write(path, bytes);
  EXPECT_EQ(ReadSimCheckpoint(path).set, 3);
}

TEST(ArbiterCheckpointTest, BothHistoriesAndTheCountersRoundTrip) {
  ArbiterCheckpoint s;
  s.run_id = 5;
  s.set = 8;
  s.next_step = 808;
  s.learning_average = Eigen::Vector3d(-0.25, 1.0 / 3, 7);
  s.test_average = Eigen::Vector3d(0, -1, 2);
  s.learning_took_part = {1, 1, 0};
  s.test_took_part = {1, 0, 0};
  s.totals.steps_decided = 800;
  s.totals.missing = 4;
  s.totals.invalid = 1;
  s.totals.safe_actions = 2;
  s.totals.learning_steps = 700;
  s.totals.active_steps = {100, 200, 300};
  s.totals.late = {0, 1, 2};
  const std::string path = TempPath("arbiter");
  Write(path, EncodeArbiterCheckpoint(s));
  const ArbiterCheckpoint b = ReadArbiterCheckpoint(path, 3);
  EXPECT_EQ(b.next_step, 808);
  EXPECT_EQ(b.learning_average, s.learning_average);
  EXPECT_EQ(b.test_average, s.test_average);
  EXPECT_EQ(b.learning_took_part, s.learning_took_part);
  EXPECT_EQ(b.test_took_part, s.test_took_part);
  EXPECT_EQ(b.totals.active_steps, s.totals.active_steps);
  EXPECT_EQ(b.totals.late, s.totals.late);
  EXPECT_EQ(b.totals.steps_decided, 800);
  EXPECT_EQ(b.totals.learning_steps, 700);
  // Another ensemble size is refused.
  EXPECT_THROW(ReadArbiterCheckpoint(path, 4), std::runtime_error);
}

}  // namespace
}  // namespace hbf
