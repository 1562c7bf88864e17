// hbf-train-single's whole-run sets (docs/resume.md, "A single learner"): a
// run cut off (a crash after a set) or stopped, then resumed, is the same
// run as the uninterrupted one, bit for bit; resumes that cannot be done
// are refused and change nothing.
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/files.h"
#include "learner/single_trainer.h"

namespace hbf {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  size_t at = 0;
  while (at < text.size()) {
    const size_t end = text.find('\n', at);
    lines.push_back(text.substr(at, end == std::string::npos ? end : end - at));
    if (end == std::string::npos) break;
    at = end + 1;
  }
  return lines;
}

std::string FreshDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() /
      ("hbf_single_resume_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir.string();
}

// A small pendulum learner: 24 learning episodes, a test every 10, a set
// every 2 learning episodes.
SingleTrainerOptions Options(const std::string& out) {
  SingleTrainerOptions o;
  o.env = "pendulum";
  o.steps = 2400;
  o.seed = 5;
  o.out_dir = out;
  o.ddpg.layer1 = 32;
  o.ddpg.layer2 = 24;
  o.ddpg.observation_steps = 300;
  o.checkpoint_every_episodes = 2;
  return o;
}

// A file without its last column (wall_s, the one thing a resume changes).
std::string WithoutWallTime(const std::string& path) {
  std::string out;
  for (const std::string& line : SplitLines(ReadFile(path))) {
    out += line.substr(0, line.rfind(',')) + "\n";
  }
  return out;
}

// Stops the run at the boundary before episode `at` (counting the calls:
// one per episode boundary of this part).
std::function<bool()> StopAfter(int boundaries) {
  auto calls = std::make_shared<int>(0);
  return [calls, boundaries] { return ++*calls > boundaries; };
}

TEST(SingleTrainerResumeTest, ACutOffThenStoppedRunResumesBitIdentical) {
  const std::string reference = FreshDir("reference");
  const SingleTrainerResult whole = RunSingleTrainer(Options(reference));
  EXPECT_FALSE(whole.stopped);
  EXPECT_GT(whole.sets_written, 5);
  // A completed run keeps no sets: its checkpoint.bin holds its end.
  EXPECT_FALSE(fs::exists(reference + "/resume"));

  // 1. Cut off in episode 7 as by a kill: the last set is older, and rows
  //    after it were written.
  const std::string run = FreshDir("run");
  SingleTrainerOptions cut = Options(run);
  auto calls = std::make_shared<int>(0);
  cut.stop_requested = [calls]() -> bool {
    if (++*calls > 7) throw std::runtime_error("killed");
    return false;
  };
  EXPECT_THROW(RunSingleTrainer(cut), std::runtime_error);
  ASSERT_TRUE(fs::exists(run + "/resume"));
  EXPECT_EQ(SplitLines(ReadFile(run + "/episodes.csv")).size(), 1u + 7u);

  // 2. Resumed, then stopped 6 episodes later: a set at that boundary.
  SingleTrainerOptions resumed = Options(run);
  resumed.resume = true;
  resumed.stop_requested = StopAfter(6);
  const SingleTrainerResult part2 = RunSingleTrainer(resumed);
  EXPECT_TRUE(part2.stopped);
  EXPECT_GE(part2.resumed_from_set, 1);
  EXPECT_LE(part2.resumed_from_set, 7);
  EXPECT_FALSE(fs::exists(run + "/checkpoint.bin"));
  EXPECT_EQ(SplitLines(ReadFile(run + "/episodes.csv")).size(),
            1u + static_cast<size_t>(part2.resumed_from_set) + 6u);

  // 3. Resumed from the stop's set to the end.
  SingleTrainerOptions last = Options(run);
  last.resume = true;
  const SingleTrainerResult part3 = RunSingleTrainer(last);
  EXPECT_FALSE(part3.stopped);
  EXPECT_EQ(part3.resumed_from_set, part2.resumed_from_set + 6);
  EXPECT_EQ(part3.learning_steps, whole.learning_steps);
  EXPECT_EQ(part3.updates, whole.updates);
  EXPECT_EQ(part3.tests.size(), whole.tests.size());
  EXPECT_EQ(part3.MeanLastTestReturns(10), whole.MeanLastTestReturns(10));
  for (const char* file : {"/episodes.csv", "/results.csv"}) {
    EXPECT_EQ(WithoutWallTime(run + file), WithoutWallTime(reference + file))
        << file;
  }
  // The agent at the end: the same bytes.
  EXPECT_TRUE(ReadFile(run + "/checkpoint.bin") ==
              ReadFile(reference + "/checkpoint.bin"));
  EXPECT_FALSE(fs::exists(run + "/resume"));
}

TEST(SingleTrainerResumeTest, ResumesThatCannotBeDoneAreRefused) {
  const auto refused = [](const SingleTrainerOptions& o,
                          const std::string& words) {
    try {
      RunSingleTrainer(o);
      ADD_FAILURE() << "not refused: " << words;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos)
          << e.what();
    }
  };
  // Not a run folder.
  SingleTrainerOptions none = Options(FreshDir("none"));
  none.resume = true;
  refused(none, "not a run folder (no config.ini)");
  // A run without a set yet.
  const std::string early = FreshDir("early");
  SingleTrainerOptions first = Options(early);
  first.stop_requested = StopAfter(1);  // stopped after one episode
  first.checkpoint_every_episodes = 0;
  EXPECT_TRUE(RunSingleTrainer(first).stopped);
  SingleTrainerOptions again = Options(early);
  again.resume = true;
  refused(again, "no complete checkpoint set in " + early + "/resume");
  // Other options.
  const std::string run = FreshDir("other");
  SingleTrainerOptions stopped = Options(run);
  stopped.stop_requested = StopAfter(4);
  EXPECT_TRUE(RunSingleTrainer(stopped).stopped);
  const std::string episodes = ReadFile(run + "/episodes.csv");
  SingleTrainerOptions other = Options(run);
  other.resume = true;
  other.seed = 6;
  refused(other, "the run was started with other options");
  EXPECT_EQ(ReadFile(run + "/episodes.csv"), episodes);  // unchanged
  // A completed run.
  SingleTrainerOptions finish = Options(run);
  finish.resume = true;
  EXPECT_FALSE(RunSingleTrainer(finish).stopped);
  refused(finish, "the run is complete");
}

}  // namespace
}  // namespace hbf
