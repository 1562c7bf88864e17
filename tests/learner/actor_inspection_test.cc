#include "learner/actor_inspection.h"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "common/files.h"
#include "learner/checkpoint.h"
#include "learner/ddpg_agent.h"
#include "learner/single_trainer.h"
#include "run/run_config.h"
#include "sim/env_factory.h"

namespace hbf {
namespace {

std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/hbf_inspect_" + name;
  EXPECT_EQ(std::system(("rm -rf '" + dir + "'").c_str()), 0);
  MakeDirectories(dir);
  return dir;
}

// Pins the actor of checkpoint `path` (built as `config` for `env`): its
// output biases far beyond float32 tanh's range.
void PinActor(const std::string& path, const DdpgConfig& config,
              const std::string& env_name, float bias) {
  auto env = MakeEnvironment(env_name, EnvOptions{});
  const EnvSpec& spec = env->Spec();
  DdpgAgent agent(config, spec.encoded_dim, spec.action_min, spec.action_max, 1,
                  1);
  LoadCheckpoint(path, &agent);
  Network& actor = agent.ddpg().actor();
  actor.layer(actor.num_layers() - 1).Biases(&actor.params()).setConstant(bias);
  SaveCheckpoint(agent, path, /*include_replay=*/false);
}

TEST(ActorInspectionTest, ASingleResultsFolder) {
  SingleTrainerOptions single;
  single.env = "pendulum";
  single.steps = 300;
  single.seed = 2;
  single.ddpg.layer1 = 24;
  single.ddpg.layer2 = 16;
  single.ddpg.observation_steps = 100;
  single.out_dir = FreshDir("single");
  RunSingleTrainer(single);

  ActorInspectionOptions options;
  options.run_dir = single.out_dir;
  options.episodes = 5;
  std::vector<InspectedActor> actors = InspectActors(options);
  ASSERT_EQ(actors.size(), 1u);
  EXPECT_EQ(actors[0].ddpg.layer1, 24);
  // A test episode of the pendulum and 4 probe episodes: 100 steps each.
  EXPECT_EQ(actors[0].saturation.states, 500);
  EXPECT_FALSE(actors[0].saturation.Frozen());
  EXPECT_EQ(FormatInspection(actors).find("FROZEN"), std::string::npos);

  PinActor(single.out_dir + "/checkpoint.bin", actors[0].ddpg, "pendulum", -40);
  actors = InspectActors(options);
  EXPECT_TRUE(actors[0].saturation.Frozen());
  EXPECT_LT(actors[0].saturation.max_preactivation, -30);
  const std::string text = FormatInspection(actors);
  EXPECT_NE(text.find("member 0 (relu 24-16"), std::string::npos) << text;
  EXPECT_NE(text.find("exactly on a bound in 100.0 % of the outputs: FROZEN"),
            std::string::npos)
      << text;
}

// An ensemble run folder as hbf-sim leaves it: the effective config and a
// checkpoint per member (here fresh ones, one of them pinned).
TEST(ActorInspectionTest, AnEnsembleRunFolder) {
  const std::string dir = FreshDir("ensemble");
  Settings settings = MakeRunSettings();
  settings.ParseIniFile(std::string(HBF_SOURCE_DIR) +
                        "/configs/pendulum/reduced.ini");
  settings.Set("run.out", dir);
  WriteFileAtomically(dir + "/config.ini", settings.ToIni());
  const RunConfig config = ResolveRunConfig(&settings);
  ASSERT_GE(config.num_members(), 3);
  auto env = MakeEnvironment(config.env, config.env_options);
  const EnvSpec& spec = env->Spec();
  MakeDirectories(dir + "/checkpoints");
  for (int m = 0; m < config.num_members(); ++m) {
    DdpgAgent agent(config.members[m].ddpg, spec.encoded_dim, spec.action_min,
                    spec.action_max, MemberSeed(config, m), 1);
    char name[40];
    std::snprintf(name, sizeof(name), "/checkpoints/member_%02d.ckpt", m);
    SaveCheckpoint(agent, dir + name, false);
  }
  PinActor(dir + "/checkpoints/member_02.ckpt", config.members[2].ddpg,
           config.env, 40);

  ActorInspectionOptions options;
  options.run_dir = dir;
  options.episodes = 3;
  const std::vector<InspectedActor> actors = InspectActors(options);
  ASSERT_EQ(static_cast<int>(actors.size()), config.num_members());
  for (const InspectedActor& a : actors) {
    EXPECT_EQ(a.saturation.Frozen(), a.member == 2) << a.member;
    EXPECT_EQ(a.saturation.states, 300);
  }

  // A member without its checkpoint is named.
  std::remove((dir + "/checkpoints/member_01.ckpt").c_str());
  try {
    InspectActors(options);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("member_01.ckpt: no such checkpoint"),
              std::string::npos)
        << e.what();
  }
}

TEST(ActorInspectionTest, BadFoldersAreNamed) {
  const std::string dir = FreshDir("bad");
  ActorInspectionOptions options;
  options.run_dir = dir;
  auto message = [&options]() -> std::string {
    try {
      InspectActors(options);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(message().find(dir + ": not a run folder"), std::string::npos)
      << message();
  // A single's folder: a bad DDPG value, no checkpoint, a corrupt one.
  const std::string single_run = "[run]\nenv = pendulum\ncheckpoint_in = \n";
  WriteFileAtomically(dir + "/config.ini",
                      single_run + "[ddpg]\nlayer1 = -3\n");
  EXPECT_NE(message().find(dir + "/config.ini:5: "), std::string::npos)
      << message();
  EXPECT_NE(message().find("layer1"), std::string::npos) << message();
  WriteFileAtomically(dir + "/config.ini", single_run);
  EXPECT_NE(message().find(dir + "/checkpoint.bin: no such checkpoint"),
            std::string::npos)
      << message();
  WriteFileAtomically(dir + "/checkpoint.bin", "not a checkpoint");
  EXPECT_NE(message().find(dir + "/checkpoint.bin"), std::string::npos)
      << message();
  EXPECT_EQ(message().find("no such checkpoint"), std::string::npos)
      << message();
  WriteFileAtomically(dir + "/config.ini",
                      "[run]\ncheckpoint_in = \n[ddpg]\nlayer1 = 3\n");
  EXPECT_NE(message().find("no [run] env"), std::string::npos) << message();
  WriteFileAtomically(dir + "/config.ini",
                      "[run]\nenv = external\ncheckpoint_in = \n");
  EXPECT_NE(message().find("a run of a plant process"), std::string::npos)
      << message();
  // An ensemble's config that does not parse names the file.
  WriteFileAtomically(dir + "/config.ini", "[run]\nno_such_key = 1\n");
  EXPECT_NE(message().find(dir + "/config.ini: "), std::string::npos)
      << message();
  options.episodes = 0;
  EXPECT_NE(message().find("episodes must be >= 1"), std::string::npos);
}

}  // namespace
}  // namespace hbf
