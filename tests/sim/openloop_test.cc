#include "sim/openloop.h"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "common/random.h"

namespace hbf {
namespace {

const char kModel[] = HBF_SOURCE_DIR "/sim/models/half_cheetah.xml";

std::string Dir() { return ::testing::TempDir(); }

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in),
                     std::istreambuf_iterator<char>());
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Runs hbf-openloop with `args`; returns its exit status.
int RunDriver(const std::string& args, const std::string& stderr_path) {
  const std::string command =
      std::string(HBF_OPENLOOP_EXE) + " " + args + " 2>" + stderr_path;
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string ParseError(const std::string& text, int width) {
  std::istringstream in(text);
  try {
    ParseActionCsv(in, "acts.csv", width);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(OpenLoopTest, ParsesRowsAndComments) {
  std::istringstream in("# header comment\n1, -2.5\n\n  0.25,3e-1\r\n#x\n");
  const auto actions = ParseActionCsv(in, "acts.csv", 2);
  ASSERT_EQ(actions.size(), 2u);
  EXPECT_EQ(actions[0], Eigen::Vector2d(1, -2.5));
  EXPECT_EQ(actions[1], Eigen::Vector2d(0.25, 0.3));
}

TEST(OpenLoopTest, RejectsBadActionFilesNamingFileAndLine) {
  EXPECT_EQ(ParseError("1,2\n1\n", 2),
            "acts.csv:2: expected 2 numbers per row (the action width), "
            "got 1");
  EXPECT_EQ(ParseError("1,abc\n", 2),
            "acts.csv:1: field 2 'abc' is not a number");
  EXPECT_EQ(ParseError("# c\nnan\n", 1),
            "acts.csv:2: field 1 'nan' is not finite");
  EXPECT_EQ(ParseError("-inf\n", 1),
            "acts.csv:1: field 1 '-inf' is not finite");
  EXPECT_EQ(ParseError("1e999\n", 1),
            "acts.csv:1: field 1 '1e999' is not finite");
  EXPECT_EQ(ParseError("1,\n", 2), "acts.csv:1: field 2 is empty");
  EXPECT_EQ(ParseError(",1\n", 2), "acts.csv:1: field 1 is empty");
  EXPECT_EQ(ParseError("1 2\n", 1),
            "acts.csv:1: field 1 '1 2' is not a number");
  EXPECT_EQ(ParseError("", 1), "acts.csv: no action rows");
  EXPECT_EQ(ParseError("# only a comment\n\n", 1), "acts.csv: no action rows");
  EXPECT_THROW(ReadActionFile("/nonexistent/acts.csv", 1),
               std::invalid_argument);
}

TEST(OpenLoopTest, ParsesArguments) {
  const char* argv[] = {"hbf-openloop", "--env",     "cart_pole", "--seed",
                        "42",           "--actions", "a.csv",     "--test",
                        "--grl-compat", "--output",  "o.csv"};
  std::ostringstream help;
  const auto args = ParseOpenLoopArgs(11, argv, help);
  ASSERT_TRUE(args.has_value());
  EXPECT_EQ(args->env, "cart_pole");
  EXPECT_EQ(args->seed, 42u);
  EXPECT_EQ(args->actions_path, "a.csv");
  EXPECT_TRUE(args->test);
  EXPECT_TRUE(args->env_options.grl_compat);
  EXPECT_EQ(args->output_path, "o.csv");
  const char* missing[] = {"hbf-openloop", "--env", "pendulum"};
  EXPECT_THROW(ParseOpenLoopArgs(3, missing, help), std::invalid_argument);
  const char* unknown[] = {"hbf-openloop", "--bogus"};
  EXPECT_THROW(ParseOpenLoopArgs(2, unknown, help), std::invalid_argument);
}

// The real executable, run twice with the same seed and actions, writes
// byte-identical trajectories, equal to the in-process run; the episode
// stops at its 1000-step timeout though the file has more rows.
TEST(OpenLoopTest, ExecutableReproducesATrajectoryBitForBit) {
  Rng rng(123);
  std::string rows = "# random actions\n";
  for (int i = 0; i < 1005; ++i) {
    for (int j = 0; j < 6; ++j) {
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%s%.17g", j ? "," : "",
                    rng.Uniform(-1.2, 1.2));
      rows += buf;
    }
    rows += "\n";
  }
  const std::string actions = Dir() + "/hc_actions.csv";
  WriteFile(actions, rows);
  const std::string common = "--env half_cheetah --seed 17 --actions " +
                             actions + " --model " + kModel + " --output ";
  const std::string out1 = Dir() + "/hc_out1.csv";
  const std::string out2 = Dir() + "/hc_out2.csv";
  const std::string err = Dir() + "/hc_err.txt";
  ASSERT_EQ(RunDriver(common + out1, err), 0) << ReadAll(err);
  EXPECT_NE(ReadAll(err).find("5 action rows were not used"), std::string::npos)
      << ReadAll(err);
  ASSERT_EQ(RunDriver(common + out2, err), 0) << ReadAll(err);
  const std::string first = ReadAll(out1);
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first, ReadAll(out2));

  // Same as the library in this process.
  EnvOptions options;
  options.half_cheetah_model = kModel;
  const auto env = MakeEnvironment("half_cheetah", options);
  std::ostringstream in_process;
  const OpenLoopSummary summary =
      RunOpenLoop(*env, 17, false, ReadActionFile(actions, 6), in_process);
  EXPECT_EQ(first, in_process.str());
  EXPECT_EQ(summary.steps, 1000);
  EXPECT_EQ(summary.unused_actions, 5);
  EXPECT_TRUE(summary.episode_ended);

  // Header + start row + 1000 steps; the last ends with "0,1" (timeout).
  std::istringstream lines(first);
  std::string line, last;
  int count = 0;
  while (std::getline(lines, line)) {
    ++count;
    last = line;
  }
  EXPECT_EQ(count, 1002);
  EXPECT_EQ(last.substr(0, 5), "1000,");
  EXPECT_EQ(last.substr(last.size() - 4), ",0,1");

  // A different seed gives a different trajectory.
  const std::string out3 = Dir() + "/hc_out3.csv";
  ASSERT_EQ(RunDriver("--env half_cheetah --seed 18 --actions " + actions +
                          " --model " + kModel + " --output " + out3,
                      err),
            0);
  EXPECT_NE(first, ReadAll(out3));
}

TEST(OpenLoopTest, DoublePoleStopsAtTheFailureAndPrintsApplied) {
  const std::string actions = Dir() + "/dp_actions.csv";
  std::string rows;
  for (int i = 0; i < 100; ++i) rows += "20\n";
  WriteFile(actions, rows);
  const auto env = MakeEnvironment("cart_double_pole", EnvOptions{});
  std::ostringstream csv;
  const OpenLoopSummary s =
      RunOpenLoop(*env, 1, true, ReadActionFile(actions, 1), csv);
  EXPECT_TRUE(s.episode_ended);
  EXPECT_LT(s.steps, 100);
  EXPECT_EQ(s.steps + s.unused_actions, 100);
  const std::string text = csv.str();
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "step,state_0,state_1,state_2,state_3,state_4,state_5,obs_0,obs_1,"
            "obs_2,obs_3,obs_4,obs_5,enc_0,enc_1,enc_2,enc_3,enc_4,enc_5,"
            "action_0,reward,absorbing,timeout");
  EXPECT_EQ(text.substr(text.size() - 7), ",0,1,0\n");  // reward 0, absorbing
}

TEST(OpenLoopTest, ExecutableRejectsBadInputWithExitCode2) {
  const std::string bad = Dir() + "/bad_actions.csv";
  WriteFile(bad, "0.5\n0.1,0.2\n");
  const std::string err = Dir() + "/bad_err.txt";
  EXPECT_EQ(RunDriver("--env pendulum --seed 1 --actions " + bad, err), 2);
  EXPECT_NE(ReadAll(err).find(bad + ":2:"), std::string::npos) << ReadAll(err);
  WriteFile(bad, "0.5\nNaN\n");
  EXPECT_EQ(RunDriver("--env pendulum --seed 1 --actions " + bad, err), 2);
  EXPECT_NE(ReadAll(err).find("not finite"), std::string::npos);
  EXPECT_EQ(
      RunDriver("--env pendulum --seed 1 --actions " + bad + " --frob", err),
      2);
  EXPECT_NE(ReadAll(err).find("frob"), std::string::npos);
  EXPECT_EQ(RunDriver("--env acrobot --seed 1 --actions " + bad, err), 2);
  EXPECT_NE(ReadAll(err).find("cart_double_pole"), std::string::npos);
  EXPECT_EQ(RunDriver("--env pendulum --seed x --actions " + bad, err), 2);
}

}  // namespace
}  // namespace hbf
