// How hbf-sim treats plant processes (run.env = external, docs/plants.md):
// the built-in pendulum as a plant process runs exactly as inside hbf-sim;
// a plant that sends garbage has it counted and refused while the run
// goes on unchanged; a plant that dies, never answers usably, or never
// joins ends the run as failed, saying why, with every file written.
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/integration/run_helpers.h"

namespace hbf {
namespace {

using testing::BinaryDir;
using testing::FreshDir;
using testing::ReadCsv;
using testing::ReadText;
using testing::RunCommand;

constexpr const char* kConfig =
    "configs/pendulum/reduced.ini --run.seed 5 --run.steps 300 "
    "--run.record_actions true --run.progress false";

struct PlantRun {
  int exit_code = -1;
  std::string output;
  std::string dir;
  std::string status() const { return ReadText(dir + "/status"); }
  std::string summary() const { return ReadText(dir + "/summary.txt"); }
};

PlantRun RunWith(const std::string& name, const std::string& plant_options) {
  PlantRun run;
  run.dir = FreshDir("plant_" + name) + "/run";
  const auto result =
      RunCommand("launch_scripts/run_local.sh " + std::string(kConfig) + " " +
                 plant_options + " --run.out " + run.dir);
  run.exit_code = result.exit_code;
  run.output = result.output;
  return run;
}

std::string MisbehavingPlant(const std::string& fault, int every) {
  return "--plant-cmd '" + BinaryDir() +
         "/tests/plant/misbehaving_plant --lcm-url \"$LCM_DEFAULT_URL\" "
         "--fault " +
         fault + " --every " + std::to_string(every) + "'";
}

// Every row of `path` has the header's width: no cut rows.
void ExpectWholeRows(const std::string& path) {
  const auto rows = ReadCsv(path);
  ASSERT_FALSE(rows.empty()) << path;
  for (size_t r = 1; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r].size(), rows[0].size()) << path << " row " << r;
  }
}

// Tests that compare with the run whose pendulum is inside hbf-sim. Each
// test makes that run in a folder of its own, in the test itself: ctest runs
// the tests of this file in parallel processes, and a failure in
// SetUpTestSuite would only mark them skipped.
class PlantRunTest : public ::testing::Test {
 protected:
  // The run's decisions and results equal the inside run's (made at the
  // first call of the test).
  void ExpectSameAsInside(const PlantRun& run) {
    if (!inside_) {
      const std::string test =
          ::testing::UnitTest::GetInstance()->current_test_info()->name();
      inside_ = RunWith("inside_" + test, "");
    }
    const PlantRun& inside = *inside_;
    ASSERT_EQ(inside.exit_code, 0) << inside.output;
    EXPECT_EQ(ReadText(run.dir + "/actions.csv"),
              ReadText(inside.dir + "/actions.csv"));
    for (const char* file : {"results.csv", "episodes.csv"}) {
      auto a = ReadCsv(run.dir + "/" + file);
      auto b = ReadCsv(inside.dir + "/" + file);
      ASSERT_EQ(a.size(), b.size()) << file;
      for (size_t r = 0; r < a.size(); ++r) {
        a[r].pop_back();  // wall_s
        b[r].pop_back();
        EXPECT_EQ(a[r], b[r]) << file << " row " << r;
      }
    }
  }

  std::optional<PlantRun> inside_;
};

TEST_F(PlantRunTest, BuiltInPendulumAsAPlantProcessRunsExactlyAsInside) {
  const PlantRun run = RunWith("hbf_plant", "--plant pendulum");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(run.status(), "completed\n");
  ExpectSameAsInside(run);
  EXPECT_NE(run.summary().find("states accepted, 0 refused"), std::string::npos)
      << run.summary();
}

// The other built-in environments as plant processes run exactly as inside
// too (small members, short runs: the dynamics and episode ends matter
// here, not the learning).
TEST(PlantRunOtherEnvsTest, EveryBuiltInEnvironmentRunsExactlyAsInside) {
  for (const std::string env :
       {"cart_pole", "cart_double_pole", "half_cheetah"}) {
    SCOPED_TRACE(env);
    const std::string dir = FreshDir("plant_env_" + env);
    const std::string common =
        "launch_scripts/run_local.sh configs/" + env + "/" + env +
        ".ini --run.members 3 --run.steps 400 --run.seed 3 "
        "--run.record_actions true --run.progress false --ddpg.layer1 32 "
        "--ddpg.layer2 32 --ddpg.observation_steps 100 --run.out " +
        dir;
    const auto inside = RunCommand(common + "/inside");
    ASSERT_EQ(inside.exit_code, 0) << inside.output;
    const auto outside = RunCommand(common + "/outside --plant " + env);
    ASSERT_EQ(outside.exit_code, 0) << outside.output;
    const std::string actions = ReadText(dir + "/inside/actions.csv");
    EXPECT_GT(actions.size(), 1000u);
    EXPECT_EQ(ReadText(dir + "/outside/actions.csv"), actions);
    EXPECT_EQ(ReadCsv(dir + "/outside/episodes.csv").size(),
              ReadCsv(dir + "/inside/episodes.csv").size());
    EXPECT_NE(
        ReadText(dir + "/outside/summary.txt").find("plant " + env + ": "),
        std::string::npos);
  }
}

TEST_F(PlantRunTest, GarbageIsCountedAndRefusedAndTheRunGoesOnUnchanged) {
  struct Case {
    const char* fault;
    const char* counted;  // in the summary's plant line
  };
  for (const Case& c :
       {Case{"nan", "NaN/inf"}, Case{"wide", "wrong widths"},
        Case{"old", "stale"}, Case{"out_of_order", "out of order"}}) {
    SCOPED_TRACE(c.fault);
    const PlantRun run = RunWith(c.fault, MisbehavingPlant(c.fault, 7));
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_EQ(run.status(), "completed\n");
    ExpectSameAsInside(run);
    // About 400 answers (3 learning episodes and a test episode of 101
    // states), every 7th preceded by a bad one: each refused, of its kind.
    const std::string summary = run.summary();
    const size_t line = summary.find("[sim] plant pendulum:");
    ASSERT_NE(line, std::string::npos) << summary;
    const std::string plant_line =
        summary.substr(line, summary.find('\n', line) - line);
    const size_t refused = plant_line.find(" refused (");
    ASSERT_NE(refused, std::string::npos) << plant_line;
    const size_t start = plant_line.rfind(", ", refused) + 2;
    const int count = std::stoi(plant_line.substr(start, refused - start));
    EXPECT_GT(count, 40) << plant_line;
    EXPECT_NE(plant_line.find(std::to_string(count) + " " + c.counted),
              std::string::npos)
        << plant_line;
    EXPECT_NE(ReadText(run.dir + "/logs/sim.log").find("plant: refused"),
              std::string::npos);
  }
}

void ExpectFailedWithFiles(const PlantRun& run, const std::string& why) {
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_EQ(run.status().rfind("failed: ", 0), 0u) << run.status();
  EXPECT_NE(run.status().find(why), std::string::npos) << run.status();
  EXPECT_NE(run.summary().find(why), std::string::npos) << run.summary();
  EXPECT_NE(ReadText(run.dir + "/config.ini").find("env = external"),
            std::string::npos);
}

TEST_F(PlantRunTest, APlantThatDiesFailsTheRunWithEveryFileWritten) {
  const PlantRun run = RunWith("die", MisbehavingPlant("die", 150));
  ExpectFailedWithFiles(run, "plant pendulum lost: nothing heard from it");
  ExpectWholeRows(run.dir + "/results.csv");
  ExpectWholeRows(run.dir + "/episodes.csv");
  ExpectWholeRows(run.dir + "/actions.csv");
  ExpectWholeRows(run.dir + "/arbiter.csv");
  EXPECT_GE(ReadCsv(run.dir + "/actions.csv").size(), 100u);
  // The learners heard the end: each wrote its file and exited.
  ExpectWholeRows(run.dir + "/learner_00.csv");
}

TEST_F(PlantRunTest, APlantThatNeverAnswersUsablyFailsTheRun) {
  const PlantRun run = RunWith("nan_always", MisbehavingPlant("nan_always", 0));
  ExpectFailedWithFiles(run, "alive, but no usable answer to command 0");
  EXPECT_NE(run.summary().find("NaN or infinity"), std::string::npos);
}

TEST_F(PlantRunTest, NoPlantOrAnUnusableOneFailsTheRunBeforeItStarts) {
  const PlantRun none =
      RunWith("never", "--run.env external --run.start_timeout_s 3");
  ExpectFailedWithFiles(none, "no plant joined within run.start_timeout_s");

  const PlantRun bad = RunWith(
      "bad_spec", MisbehavingPlant("bad_spec", 0) + " --run.start_timeout_s 3");
  ExpectFailedWithFiles(bad, "no plant joined within run.start_timeout_s");
  EXPECT_NE(bad.status().find("action bounds of dimension 0"),
            std::string::npos)
      << bad.status();
}

}  // namespace
}  // namespace hbf
