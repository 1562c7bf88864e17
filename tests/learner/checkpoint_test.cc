#include "learner/checkpoint.h"

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "common/files.h"
#include "learner/ddpg_agent.h"

namespace hbf {
namespace {

namespace fs = std::filesystem;

DdpgConfig Small() {
  DdpgConfig c;
  c.layer1 = 24;
  c.layer2 = 12;
  c.observation_steps = 50;
  c.memory_size = 300;
  c.noise = NoiseKind::kOu;
  return c;
}

Eigen::VectorXd Bound(double x) { return Eigen::VectorXd::Constant(2, x); }

void Feed(DdpgAgent* agent, Rng* data, int steps) {
  Eigen::VectorXd obs(3), next(3);
  for (int i = 0; i < 3; ++i) obs[i] = data->Uniform(-1, 1);
  for (int t = 0; t < steps; ++t) {
    const Eigen::VectorXd action = agent->Act(obs, true);
    for (int i = 0; i < 3; ++i) next[i] = data->Uniform(-1, 1);
    agent->Observe(obs, action, -obs.squaredNorm(), next, false);
    agent->Train();
    obs = next;
  }
}

std::string TempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("hbf_checkpoint_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

void ExpectRefused(const std::string& path, DdpgAgent* agent,
                   const std::string& words) {
  try {
    LoadCheckpoint(path, agent);
    FAIL() << "loaded " << path;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(CheckpointTest, Crc32KnownValue) {
  EXPECT_EQ(Crc32("123456789", 9), 0xCBF43926u);
}

TEST(CheckpointTest, RoundTripIsBitIdentical) {
  for (const bool replay : {true, false}) {
    DdpgAgent a(Small(), 3, Bound(-2), Bound(2), 1, 2);
    Rng data(3);
    Feed(&a, &data, 200);
    const std::string path = TempPath(replay ? "with.bin" : "without.bin");
    SaveCheckpoint(a, path, replay);
    // No temporary file is left next to it.
    int files = 0;
    for (const auto& entry :
         fs::directory_iterator(fs::path(path).parent_path())) {
      files +=
          entry.path().filename().string().find(".tmp") == std::string::npos
              ? 0
              : 1;
    }
    EXPECT_EQ(files, 0);
    DdpgAgent b(Small(), 3, Bound(-2), Bound(2), /*member_seed=*/77, 88);
    LoadCheckpoint(path, &b);
    EXPECT_EQ(a.ddpg().actor().params(), b.ddpg().actor().params());
    EXPECT_EQ(a.ddpg().critic_target(), b.ddpg().critic_target());
    EXPECT_EQ(a.stats().updates, b.stats().updates);
    if (!replay) {
      EXPECT_EQ(b.memory().size(), 0);
      continue;
    }
    EXPECT_EQ(a.memory().size(), b.memory().size());
    // Identical continuation: proposals (with noise) and updates.
    Rng data_a = data, data_b = data;
    Feed(&a, &data_a, 100);
    Feed(&b, &data_b, 100);
    EXPECT_EQ(a.ddpg().actor().params(), b.ddpg().actor().params());
    EXPECT_EQ(a.ddpg().critic().params(), b.ddpg().critic().params());
    EXPECT_EQ(a.ddpg().actor_target(), b.ddpg().actor_target());
    Eigen::VectorXd obs = Eigen::VectorXd::Constant(3, 0.3);
    EXPECT_EQ(a.Act(obs, true), b.Act(obs, true));
    EXPECT_GT(a.stats().updates, 400);
  }
}

TEST(CheckpointTest, CorruptTruncatedAndMismatchedFilesAreRefused) {
  DdpgAgent a(Small(), 3, Bound(-2), Bound(2), 1, 2);
  Rng data(3);
  Feed(&a, &data, 80);
  const std::string path = TempPath("good.bin");
  SaveCheckpoint(a, path, true);
  const std::string bytes = ReadFile(path);
  DdpgAgent b(Small(), 3, Bound(-2), Bound(2), 5, 6);
  const Eigen::VectorXf before = b.ddpg().actor().params();

  for (const size_t where :
       {size_t(3), size_t(40), bytes.size() / 2, bytes.size() - 2}) {
    std::string flipped = bytes;
    flipped[where] = static_cast<char>(flipped[where] ^ 0x10);
    const std::string p = TempPath("flipped.bin");
    WriteFileAtomically(p, flipped);
    ExpectRefused(p, &b, "refused");
  }
  const std::string t = TempPath("truncated.bin");
  WriteFileAtomically(t, bytes.substr(0, bytes.size() - 100));
  ExpectRefused(t, &b, "checksum");
  WriteFileAtomically(t, bytes.substr(0, 10));
  ExpectRefused(t, &b, "refused");
  ExpectRefused(TempPath("missing.bin"), &b, "cannot read");
  // The failed loads left the agent alone.
  EXPECT_EQ(b.ddpg().actor().params(), before);

  DdpgConfig other = Small();
  other.layer2 = 13;
  DdpgAgent c(other, 3, Bound(-2), Bound(2), 1, 2);
  ExpectRefused(path, &c, "layer2: checkpoint 12, this learner 13");
  DdpgConfig lr = Small();
  lr.actor_lr = 1e-3;
  DdpgAgent d(lr, 3, Bound(-2), Bound(2), 1, 2);
  ExpectRefused(path, &d, "actor_lr");
  DdpgAgent e(Small(), 3, Bound(-1), Bound(2), 1, 2);
  ExpectRefused(path, &e, "action_min[0]");
  DdpgAgent f(Small(), 4, Bound(-2), Bound(2), 1, 2);
  ExpectRefused(path, &f, "obs_dim");
}

TEST(CheckpointTest, LoadKeepsTheLearningFlag) {
  DdpgAgent a(Small(), 3, Bound(-2), Bound(2), 1, 2);
  const std::string path = TempPath("flag.bin");
  SaveCheckpoint(a, path, false);
  DdpgAgent b(Small(), 3, Bound(-2), Bound(2), 1, 2);
  b.set_learning(false);
  LoadCheckpoint(path, &b);
  EXPECT_FALSE(b.learning());
  Rng data(1);
  Feed(&b, &data, 100);
  EXPECT_EQ(b.stats().updates, 0);
  EXPECT_EQ(b.ddpg().actor().params(), a.ddpg().actor().params());
}

}  // namespace
}  // namespace hbf
