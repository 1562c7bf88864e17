// Configuration inputs a hostile or unlucky user gives (issue "Hostile and
// unlucky", item 9): each is refused with a clear message and exit code 2,
// or accepted as docs/config.md says, and config.ini always reads back to
// the same run.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

CommandResult Check(const std::string& args) {
  return RunCommand(Bin("sim/hbf-sim") + " --check " + args);
}

void ExpectRefused(const std::string& args, const std::string& says) {
  const double start = NowSeconds();
  const CommandResult r = Check(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
  EXPECT_TRUE(Contains(r.output, says)) << args << "\n" << r.output;
  EXPECT_LT(NowSeconds() - start, 5) << args;  // refused, not read for long
}

TEST(BadConfigTest, AFolderOrADeviceIsNoConfigFile) {
  const std::string dir = FreshDir("bad_config_files");
  ExpectRefused("--config " + dir, "is a folder");
  ExpectRefused("--config /dev/zero", "'/dev/zero' is not a regular file");
  RunCommand("head -c 2000000 /dev/zero | tr '\\0' '#' > " + dir + "/big.ini");
  ExpectRefused("--config " + dir + "/big.ini", "more than a configuration");
}

TEST(BadConfigTest, NumbersAreReadAsDocumented) {
  // Integral float notation is an integer (docs/config.md).
  const CommandResult memory = Check("--ddpg.memory_size 1e5");
  EXPECT_EQ(memory.exit_code, 0) << memory.output;
  EXPECT_TRUE(Contains(memory.output, "memory_size = 1e5")) << memory.output;
  ExpectRefused("--run.steps 1e18", "run.steps = 1e18: out of range");
}

TEST(BadConfigTest, AValueThatWouldNotReadBackIsRefused) {
  ExpectRefused("--run.out 'runs/a#b'",
                "a value may not contain '#' or a line break");
  // A value that does read back, reads back to the same run.
  const std::string dir = FreshDir("bad_config_readback");
  const CommandResult first =
      Check("--run.out '" + dir + "/odd name;1' --run.run_id 5");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  std::ofstream(dir + "/effective.ini") << first.output;
  const CommandResult again =
      Check("--config " + dir + "/effective.ini --run.run_id 5");
  EXPECT_EQ(again.output, first.output);
}

TEST(BadConfigTest, RealTimeTimingThatCannotWorkIsRefused) {
  const std::string rt = "--run.mode realtime ";
  ExpectRefused(rt + "--run.action_deadline_ms 30",
                "run.action_deadline_ms = 30 must be below the control "
                "period (30 ms)");
  ExpectRefused(rt + "--run.action_deadline_ms 0.5 --run.time_scale 10",
                "leaves less than 0.1 ms of wall clock");
  ExpectRefused(rt + "--arbiter.decide_margin_ms 10",
                "arbiter.decide_margin_ms = 10 must be below the wall-clock "
                "action deadline (10 ms");
  ExpectRefused(rt + "--run.time_scale 0", "run.time_scale");
  ExpectRefused("--run.mode fast", "run.mode");
  // The defaults: the pendulum's 30 ms and a third of it, announced.
  const CommandResult ok = Check(rt);
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_TRUE(Contains(ok.output, "control_period_ms = 30\n")) << ok.output;
  EXPECT_TRUE(Contains(ok.output, "action_deadline_ms = 10\n")) << ok.output;
}

}  // namespace
}  // namespace hbf
