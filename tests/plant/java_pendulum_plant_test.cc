// The Java pendulum plant (plant/java/) against the C++ one (hbf-plant) and
// the built-in pendulum, over real LCM in a private network namespace:
//
// * the plant protocol, driven by this test with hand-made commands: the
//   spec, binding, resets, lockstep acts, repeats answered without a second
//   step, malformed and stale commands refused or ignored, the stop, a lost
//   sim; real-time ticks with held and applied actions. The same script
//   runs against both plants;
// * hbf-openloop --env external: the same action file through the built-in
//   pendulum and through each plant gives the same trajectory (the Java
//   plant within 1e-9 per value, the C++ plant bit for bit), from a
//   learning and from a test start; and no plant is an error, not a hang.
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/channels.h"
#include "common/clock.h"
#include "common/lcm_bus.h"
#include "hbf/plant_command_t.hpp"
#include "hbf/plant_spec_t.hpp"
#include "hbf/plant_state_t.hpp"
#include "sim/pendulum.h"
#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

using Rows = std::vector<std::vector<std::string>>;

// Every test runs in a network namespace of its own: the port is this
// file's by convention only (no run_local.sh lock is taken).
const char* const kUrl = "udpm://239.255.76.67:7961?ttl=0";
constexpr double kJavaTolerance = 1e-9;

bool HaveJavaPlant() { return HBF_HAVE_JAVA_PLANT != 0; }

#define REQUIRE_JAVA_PLANT()                                                \
  if (!HaveJavaPlant()) {                                                   \
    GTEST_SKIP() << "the Java plant is not built: the build found no Java " \
                    "(see the configure output)";                           \
  }

std::string JavaPlantCommand(const std::string& extra = "") {
  return "plant/java/pendulum_plant.sh --lcm-url '" + std::string(kUrl) + "' " +
         extra;
}

std::string CppPlantCommand(const std::string& extra = "") {
  return Bin("plant/hbf-plant") + " --env pendulum --lcm-url '" +
         std::string(kUrl) + "' --no-realtime-priority " + extra;
}

// 100 rows of voltages: a swinging sine of amplitude 4.5 V (beyond the
// +-3 V the plant accepts, so clipping is exercised), kicks every 7th step,
// and exact bounds and zeros.
std::string WriteActions(const std::string& dir) {
  const std::string path = dir + "/actions.csv";
  std::ofstream out(path);
  out << "# voltages, one per step\n";
  for (int k = 0; k < 100; ++k) {
    double u = 4.5 * std::sin(0.37 * k) + (k % 7 == 0 ? 1.0 : 0.0);
    if (k == 10) u = 3.0;
    if (k == 11) u = -3.0;
    if (k == 12) u = 0.0;
    if (k == 50) u = 1e6;
    char line[64];
    std::snprintf(line, sizeof(line), "%.17g\n", u);
    out << line;
  }
  return path;
}

CommandResult OpenLoop(const std::string& args) {
  return RunCommand(Bin("sim/hbf-openloop") + " " + args);
}

// The largest difference between column a_col of `a` and column b_col of
// `b`, over all pairs, and the first cell (if any) that differs by more
// than `tolerance`, or differs in being empty.
struct Comparison {
  double max_diff = 0;
  size_t cells = 0;
  std::string first_problem;
};

size_t ColumnIndex(const Rows& rows, const std::string& name) {
  for (size_t i = 0; i < rows[0].size(); ++i) {
    if (rows[0][i] == name) return i;
  }
  return rows[0].size();
}

Comparison Compare(
    const Rows& a, const Rows& b,
    const std::vector<std::pair<std::string, std::string>>& columns,
    double tolerance) {
  Comparison c;
  auto problem = [&c](const std::string& what) {
    if (c.first_problem.empty()) c.first_problem = what;
  };
  if (a.empty() || b.empty()) {
    problem("an empty trajectory");
    return c;
  }
  if (a.size() != b.size()) {
    problem(std::to_string(a.size()) + " rows against " +
            std::to_string(b.size()));
  }
  for (const auto& [name_a, name_b] : columns) {
    const size_t ia = ColumnIndex(a, name_a);
    const size_t ib = ColumnIndex(b, name_b);
    if (ia == a[0].size() || ib == b[0].size()) {
      problem("no column " + name_a + " / " + name_b);
      continue;
    }
    for (size_t r = 1; r < std::min(a.size(), b.size()); ++r) {
      const std::string& x = ia < a[r].size() ? a[r][ia] : "";
      const std::string& y = ib < b[r].size() ? b[r][ib] : "";
      const std::string where = "row " + std::to_string(r) + " " + name_a +
                                ": " + x + " against " + y;
      if (x.empty() || y.empty()) {
        if (x.empty() != y.empty()) problem(where);
        continue;
      }
      const double d = std::fabs(std::stod(x) - std::stod(y));
      c.cells++;
      if (!(d <= tolerance)) problem(where);
      if (d > c.max_diff || std::isnan(d)) c.max_diff = d;
    }
  }
  return c;
}

// Every column of the pendulum's trajectory, by the same name.
std::vector<std::pair<std::string, std::string>> SameColumns() {
  std::vector<std::pair<std::string, std::string>> columns;
  for (const char* name :
       {"step", "state_0", "state_1", "obs_0", "obs_1", "enc_0", "enc_1",
        "enc_2", "action_0", "reward", "absorbing", "timeout"}) {
    columns.emplace_back(name, name);
  }
  return columns;
}

// The C++ plant (hbf-plant) sends its observation already encoded: its
// obs_0..2 are the built-in pendulum's enc_0..2.
std::vector<std::pair<std::string, std::string>> EncodedPlantColumns() {
  std::vector<std::pair<std::string, std::string>> columns;
  for (const char* name :
       {"step", "state_0", "state_1", "enc_0", "enc_1", "enc_2", "action_0",
        "reward", "absorbing", "timeout"}) {
    columns.emplace_back(name, name);
  }
  for (int i = 0; i < 3; ++i) {
    columns.emplace_back("enc_" + std::to_string(i),
                         "obs_" + std::to_string(i));
  }
  return columns;
}

// The built-in pendulum's trajectory for `seed` (a test start when `test`).
Rows BuiltIn(const std::string& dir, const std::string& actions, int seed,
             bool test) {
  const std::string out = dir + "/builtin.csv";
  const auto run = OpenLoop("--env pendulum --seed " + std::to_string(seed) +
                            (test ? " --test" : "") + " --actions '" + actions +
                            "' --output '" + out + "'");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  return ReadCsv(out);
}

// The trajectory of plant `plant_name` started by `plant_command`.
Rows ThroughPlant(const std::string& dir, const std::string& plant_command,
                  const std::string& plant_name, const std::string& actions,
                  int seed, bool test) {
  const std::string out = dir + "/" + plant_name + ".csv";
  Background plant(plant_command, dir + "/" + plant_name + ".log");
  const auto run =
      OpenLoop("--env external --plant " + plant_name + " --lcm-url '" + kUrl +
               "' --join-timeout-s 30 --seed " + std::to_string(seed) +
               (test ? " --test" : "") + " --actions '" + actions +
               "' --output '" + out + "'");
  EXPECT_EQ(run.exit_code, 0) << run.output << plant.Output();
  // The stop ended the plant.
  EXPECT_EQ(plant.Wait(10), 0) << plant.Output();
  EXPECT_TRUE(Contains(run.output, "101 states accepted, 0 refused"))
      << run.output;
  return ReadCsv(out);
}

// What a trajectory of the action file must look like, whatever drove it.
void ExpectPendulumTrajectory(const Rows& rows, bool test) {
  ASSERT_EQ(rows.size(), 102u) << "a header, the start and 100 steps";
  const std::vector<double> theta = Column(rows, "state_0");
  const std::vector<double> timeout = Column(rows, "timeout");
  if (test) {
    EXPECT_EQ(theta[0], M_PI);
  } else {
    EXPECT_NE(theta[0], M_PI);
    EXPECT_GE(theta[0], M_PI);
    EXPECT_LT(theta[0], 3 * M_PI);
  }
  EXPECT_EQ(timeout.back(), 1.0) << "the time limit ends the episode";
  EXPECT_EQ(std::count(timeout.begin(), timeout.end(), 1.0), 1);
  // The action column is the clipped action: the file's 4.5 V peaks and
  // its 1e6 V are applied as +-3 V.
  int at_bound = 0;
  const size_t action = ColumnIndex(rows, "action_0");
  for (size_t r = 2; r < rows.size(); ++r) {
    const double u = std::stod(rows[r][action]);
    EXPECT_LE(std::fabs(u), 3.0) << "row " << r;
    at_bound += std::fabs(u) == 3.0;
  }
  EXPECT_GE(at_bound, 10);
  EXPECT_EQ(std::stod(rows[52][action]), 3.0) << "1e6 V applied as 3 V";
}

void CompareJavaWithBuiltIn(const std::string& name, int seed, bool test) {
  const std::string dir = FreshDir(name);
  const std::string actions = WriteActions(dir);
  const Rows builtin = BuiltIn(dir, actions, seed, test);
  const Rows java = ThroughPlant(dir, JavaPlantCommand(), "pendulum_java",
                                 actions, seed, test);
  ExpectPendulumTrajectory(builtin, test);
  ExpectPendulumTrajectory(java, test);
  EXPECT_EQ(java[0], builtin[0]) << "the same columns";
  const Comparison c = Compare(builtin, java, SameColumns(), kJavaTolerance);
  EXPECT_EQ(c.first_problem, "");
  EXPECT_EQ(c.cells, 101u * 12 - 2) << "row 0 has no action and no reward";
  std::printf(
      "%s: Java plant against the built-in pendulum, %zu values: "
      "max abs difference %.3g\n",
      name.c_str(), c.cells, c.max_diff);
  // The comparison can fail: a reward off by 1e-7 is found...
  Rows off = java;
  const size_t reward = ColumnIndex(off, "reward");
  off[40][reward] = std::to_string(std::stod(off[40][reward]) + 1e-7);
  EXPECT_NE(Compare(builtin, off, SameColumns(), kJavaTolerance).first_problem,
            "");
  // ...and the other start distribution is far off.
  const Rows other = BuiltIn(dir, actions, seed, !test);
  EXPECT_GT(Compare(builtin, other, SameColumns(), kJavaTolerance).max_diff,
            0.1);
}

TEST(JavaPendulumPlantTest,
     OpenLoopMatchesTheBuiltInPendulumFromALearningStart) {
  REQUIRE_JAVA_PLANT();
  CompareJavaWithBuiltIn("java_openloop_learning", 5, false);
}

TEST(JavaPendulumPlantTest, OpenLoopMatchesTheBuiltInPendulumFromATestStart) {
  REQUIRE_JAVA_PLANT();
  CompareJavaWithBuiltIn("java_openloop_test", 6, true);
}

TEST(JavaPendulumPlantTest, TheCppPlantMatchesTheBuiltInPendulumBitForBit) {
  const std::string dir = FreshDir("cpp_openloop");
  const std::string actions = WriteActions(dir);
  for (const bool test : {false, true}) {
    const int seed = test ? 6 : 5;
    const Rows builtin = BuiltIn(dir, actions, seed, test);
    const Rows cpp =
        ThroughPlant(dir, CppPlantCommand(), "pendulum", actions, seed, test);
    ExpectPendulumTrajectory(builtin, test);
    ExpectPendulumTrajectory(cpp, test);
    const Comparison c = Compare(builtin, cpp, EncodedPlantColumns(), 0.0);
    EXPECT_EQ(c.first_problem, "") << (test ? "test start" : "learning start");
    EXPECT_EQ(c.max_diff, 0.0);
    EXPECT_EQ(c.cells, 101u * 13 - 2);
  }
}

TEST(JavaPendulumPlantTest, OpenLoopWithoutAPlantFailsAfterTheJoinTimeout) {
  const std::string dir = FreshDir("openloop_no_plant");
  const std::string actions = WriteActions(dir);
  const double start = NowSeconds();
  const auto run = OpenLoop(
      std::string("--env external --plant nobody ") + "--lcm-url '" + kUrl +
      "' --join-timeout-s 1 --seed 1 --actions '" + actions + "'");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_TRUE(Contains(run.output, "no plant nobody joined")) << run.output;
  EXPECT_TRUE(Contains(run.output, "--join-timeout-s = 1 s")) << run.output;
  EXPECT_LT(NowSeconds() - start, 10);
  // The options of a plant are refused for a built-in environment.
  const auto misplaced = OpenLoop(
      "--env pendulum --plant pendulum --seed 1 --actions '" + actions + "'");
  EXPECT_EQ(misplaced.exit_code, 2) << misplaced.output;
  EXPECT_TRUE(Contains(misplaced.output, "--plant is for --env external"))
      << misplaced.output;
}

TEST(JavaPendulumPlantTest, TheLauncherExplainsItselfAndRefusesBadArguments) {
  REQUIRE_JAVA_PLANT();
  const auto help = RunCommand("plant/java/pendulum_plant.sh --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_TRUE(Contains(help.output, "plant/java/pendulum_plant.sh"));
  EXPECT_TRUE(Contains(help.output, "--sim-timeout-s"));
  for (const char* bad :
       {"--bogus", "--lcm-url", "--sim-timeout-s -1", "--sim-timeout-s x",
        "--name 'two words'", "--lcm-url 'nonsense://x'", "--lcm-url ''"}) {
    // A plant that started instead would wait for a run: 20 s at most.
    const auto run =
        RunCommand(std::string("timeout 20 plant/java/pendulum_plant.sh ") +
                   bad + " </dev/null");
    EXPECT_EQ(run.exit_code, 2) << bad << ": " << run.output;
    EXPECT_FALSE(Contains(run.output, "Exception in thread"))
        << bad << ": " << run.output;
  }
  // The default URL, from the environment as run_local.sh --plant-cmd
  // sets it, is checked too.
  const auto env = RunCommand(
      "LCM_DEFAULT_URL=bogus://x timeout 20 plant/java/pendulum_plant.sh");
  EXPECT_EQ(env.exit_code, 2) << env.output;
  EXPECT_TRUE(Contains(env.output, "LCM_DEFAULT_URL")) << env.output;
}

// The protocol, command by command, against either plant.
struct PlantKind {
  const char* name;     // plant name announced
  bool java;            // plant/java/pendulum_plant.sh, else hbf-plant
  bool raw;             // encoding ENCODE_RAW (2 raw values), else encoded
  int observation_dim;  // as sent
};

std::string KindName(const PlantKind& kind) {
  return kind.java ? "Java" : "Cpp";
}

// How ctest names the parameter.
void PrintTo(const PlantKind& kind, std::ostream* out) {
  *out << KindName(kind);
}

std::string PrintKind(const ::testing::TestParamInfo<PlantKind>& info) {
  return KindName(info.param);
}

class PlantProtocolTest : public ::testing::TestWithParam<PlantKind> {
 protected:
  void SetUp() override {
    if (GetParam().java && !HaveJavaPlant()) {
      GTEST_SKIP() << "the Java plant is not built: the build found no Java";
    }
    bus_ = std::make_unique<LcmBus>(kUrl);
    bus_->Subscribe<plant_state_t>(
        kPlantStateChannel,
        [this](const plant_state_t& s, const std::string&) {
          states_.push_back(s);
          heard_us_.push_back(MonotonicMicros());
        },
        /*filter_run=*/false);
    bus_->Subscribe<plant_spec_t>(
        kPlantSpecChannel,
        [this](const plant_spec_t& s, const std::string&) {
          specs_.push_back(s);
        },
        /*filter_run=*/false);
  }

  std::unique_ptr<Background> StartPlant(const std::string& dir,
                                         const std::string& extra = "") {
    const std::string command =
        GetParam().java ? JavaPlantCommand(extra) : CppPlantCommand(extra);
    auto plant = std::make_unique<Background>(command, dir + "/plant.log");
    // The JVM takes a moment: its first spec is the sign it is up.
    EXPECT_TRUE(Serve([this] { return !specs_.empty(); }, 30))
        << plant->Output();
    return plant;
  }

  // Serves the bus until `done` holds or `seconds` passed; true if it held.
  bool Serve(const std::function<bool()>& done, double seconds) {
    const double until = NowSeconds() + seconds;
    while (!done()) {
      if (NowSeconds() >= until) return false;
      bus_->HandleTimeoutUs(10'000);
    }
    return true;
  }

  void Send(int64_t run_id, int64_t seq, int8_t kind,
            std::vector<double> action = {}, int64_t state_seq = -1,
            bool realtime = false) {
    plant_command_t c{};
    c.utime = WallMicros();
    c.run_id = run_id;
    c.seq = seq;
    c.plant = GetParam().name;
    c.kind = kind;
    c.realtime = realtime;
    c.tick_period_us = realtime ? kTickUs : 0;
    c.test = false;
    c.seed = kSeed;
    c.episode = 0;
    c.state_seq = state_seq;
    c.action_dim = static_cast<int32_t>(action.size());
    c.action = std::move(action);
    bus_->Publish(kPlantCommandChannel, c);
  }

  // The first state heard from index `from` on that answers command `seq`.
  const plant_state_t* Answer(size_t from, int64_t seq) const {
    for (size_t i = from; i < states_.size(); ++i) {
      if (states_[i].command_seq == seq) return &states_[i];
    }
    return nullptr;
  }

  static constexpr int64_t kRun = 424242;
  static constexpr int64_t kSeed = 3;
  static constexpr int64_t kTickUs = 20'000;
  std::unique_ptr<LcmBus> bus_;
  std::vector<plant_state_t> states_;
  std::vector<int64_t> heard_us_;
  std::vector<plant_spec_t> specs_;
};

TEST_P(PlantProtocolTest, LockstepAnswersEachCommandOnceAndRefusesBadOnes) {
  const PlantKind kind = GetParam();
  const std::string dir =
      FreshDir(std::string("plant_protocol_lockstep_") + KindName(kind));
  auto plant = StartPlant(dir);
  ASSERT_FALSE(specs_.empty());
  const plant_spec_t spec = specs_.front();
  EXPECT_EQ(spec.run_id, 0) << "not bound yet";
  EXPECT_EQ(spec.protocol_version, 1);
  EXPECT_EQ(spec.name, kind.name);
  EXPECT_EQ(spec.control_step_s, 0.03);
  EXPECT_EQ(spec.max_episode_steps, 100);
  ASSERT_EQ(spec.action_dim, 1);
  EXPECT_EQ(spec.action_min[0], -3.0);
  EXPECT_EQ(spec.action_max[0], 3.0);
  EXPECT_EQ(spec.state_dim, 2);
  EXPECT_EQ(spec.encoding, kind.raw ? plant_spec_t::ENCODE_RAW
                                    : plant_spec_t::ALREADY_ENCODED);
  ASSERT_EQ(spec.observation_dim, kind.observation_dim);
  if (kind.raw) {
    EXPECT_EQ(spec.observation_min, (std::vector<double>{0, -12 * M_PI}));
    EXPECT_EQ(spec.observation_max, (std::vector<double>{2 * M_PI, 12 * M_PI}));
    EXPECT_EQ(spec.sin_cos, (std::vector<int8_t>{1, 0}));
  }

  // The reset: the start state of the built-in pendulum for the seed.
  Pendulum reference;
  reference.Seed(kSeed);
  reference.Reset(false);
  Send(kRun, 0, plant_command_t::RESET);
  ASSERT_TRUE(Serve([&] { return Answer(0, 0) != nullptr; }, 5));
  const plant_state_t s0 = *Answer(0, 0);
  EXPECT_EQ(s0.run_id, kRun);
  EXPECT_EQ(s0.episode_step, 0);
  EXPECT_FALSE(s0.has_transition);
  EXPECT_EQ(s0.tick_late_us, 0);
  EXPECT_EQ(s0.state, (std::vector<double>{reference.State()[0], 0.0}));
  // Bound: the spec says whose plant it is now.
  EXPECT_TRUE(Serve([&] { return specs_.back().run_id == kRun; }, 3));

  // An act: one step, answered.
  Send(kRun, 1, plant_command_t::ACT, {1.0}, s0.seq);
  ASSERT_TRUE(Serve([&] { return Answer(0, 1) != nullptr; }, 5));
  const plant_state_t s1 = *Answer(0, 1);
  EXPECT_EQ(s1.seq, s0.seq + 1);
  EXPECT_EQ(s1.episode_step, 1);
  EXPECT_TRUE(s1.has_transition);
  EXPECT_FALSE(s1.action_held);
  EXPECT_EQ(s1.applied_action, std::vector<double>{1.0});
  const StepResult r1 = reference.Step(Eigen::VectorXd::Constant(1, 1.0));
  const double tolerance = kind.java ? kJavaTolerance : 0.0;
  EXPECT_NEAR(s1.reward, r1.reward, tolerance);
  EXPECT_NEAR(s1.state[0], reference.State()[0], tolerance);
  EXPECT_NEAR(s1.state[1], reference.State()[1], tolerance);

  // The same act again (its answer was lost): the same state, no step.
  const size_t before_repeat = states_.size();
  Send(kRun, 1, plant_command_t::ACT, {1.0}, s0.seq);
  ASSERT_TRUE(Serve([&] { return states_.size() > before_repeat; }, 5));
  EXPECT_EQ(states_.back().seq, s1.seq);
  EXPECT_EQ(states_.back().episode_step, 1);
  EXPECT_EQ(states_.back().state, s1.state);

  // Refused: out of bounds, NaN, the wrong width, an unknown kind. Ignored:
  // an act for an older state, and a reset of another run.
  const size_t before_bad = states_.size();
  Send(kRun, 2, plant_command_t::ACT, {3.5}, s1.seq);
  Send(kRun, 3, plant_command_t::ACT, {std::nan("")}, s1.seq);
  Send(kRun, 4, plant_command_t::ACT, {1.0, 1.0}, s1.seq);
  Send(kRun, 5, 9, {}, s1.seq);
  Send(kRun, 6, plant_command_t::ACT, {0.5}, s0.seq);
  Send(kRun + 1, 7, plant_command_t::RESET);
  Serve([] { return false; }, 0.5);
  EXPECT_EQ(states_.size(), before_bad) << "nothing of these was executed";

  // The next good act is answered, by step 2.
  Send(kRun, 8, plant_command_t::ACT, {-2.0}, s1.seq);
  ASSERT_TRUE(Serve([&] { return Answer(before_bad, 8) != nullptr; }, 5));
  const plant_state_t s2 = *Answer(before_bad, 8);
  EXPECT_EQ(s2.seq, s1.seq + 1);
  EXPECT_EQ(s2.episode_step, 2);
  EXPECT_EQ(s2.applied_action, std::vector<double>{-2.0});

  // The stop ends the plant: exit code 0, its counts in its log.
  Send(kRun, 9, plant_command_t::STOP);
  EXPECT_EQ(plant->Wait(10), 0) << plant->Output();
  EXPECT_TRUE(Contains(plant->Output(), "3 states sent, 4 commands refused"))
      << plant->Output();
}

TEST_P(PlantProtocolTest, ABoundRunWhoseSimFallsSilentIsLost) {
  const std::string dir =
      FreshDir(std::string("plant_protocol_lost_") + KindName(GetParam()));
  auto plant = StartPlant(dir, "--sim-timeout-s 1");
  // Unbound, the plant waits for a run however long it takes.
  Serve([] { return false; }, 1.5);
  EXPECT_TRUE(plant->Running()) << plant->Output();
  Send(kRun, 0, plant_command_t::RESET);
  ASSERT_TRUE(Serve([&] { return Answer(0, 0) != nullptr; }, 5));
  const double bound = NowSeconds();
  EXPECT_EQ(plant->Wait(10), 1) << plant->Output();
  EXPECT_GT(NowSeconds() - bound, 0.9);
  EXPECT_TRUE(Contains(plant->Output(), "lost")) << plant->Output();
}

TEST_P(PlantProtocolTest, AStopSignalEndsThePlantWithExitCode3) {
  const std::string dir =
      FreshDir(std::string("plant_protocol_signal_") + KindName(GetParam()));
  auto plant = StartPlant(dir);
  Send(kRun, 0, plant_command_t::RESET);
  ASSERT_TRUE(Serve([&] { return Answer(0, 0) != nullptr; }, 5));
  // The launcher and the shell exec the plant: the pid is the plant's.
  ASSERT_EQ(kill(plant->pid(), SIGTERM), 0);
  EXPECT_EQ(plant->Wait(10), 3) << plant->Output();
}

TEST_P(PlantProtocolTest, RealTimeTicksHoldOrApplyTheActForTheNewestState) {
  const std::string dir =
      FreshDir(std::string("plant_protocol_realtime_") + KindName(GetParam()));
  auto plant = StartPlant(dir);
  Send(kRun, 0, plant_command_t::RESET, {}, -1, /*realtime=*/true);
  ASSERT_TRUE(Serve([&] { return Answer(0, 0) != nullptr; }, 5));
  // Acts for the newest state, until one is applied at the next tick (on a
  // loaded machine an act may come after that tick: it is then ignored).
  int64_t seq = 1;
  int64_t applied_seq = -1;
  while (applied_seq < 0 && seq < 30) {
    const size_t newest = states_.size() - 1;
    ASSERT_FALSE(states_[newest].timeout) << "the episode ended first";
    Send(kRun, seq, plant_command_t::ACT, {1.5}, states_[newest].seq, true);
    ASSERT_TRUE(Serve([&] { return states_.size() > newest + 1; }, 5));
    const plant_state_t& next = states_[newest + 1];
    if (next.command_seq == seq) {
      EXPECT_FALSE(next.action_held);
      EXPECT_EQ(next.applied_action, std::vector<double>{1.5});
      applied_seq = seq;
    }
    ++seq;
  }
  EXPECT_GE(applied_seq, 1) << "no act was applied in " << seq - 1 << " tries";
  // The plant ticks on by itself to its time limit, holding the action.
  ASSERT_TRUE(Serve([&] { return states_.back().timeout; }, 20))
      << plant->Output();
  Serve([] { return false; }, 0.2);
  ASSERT_TRUE(states_.back().timeout) << "no tick after the episode's end";
  const plant_state_t& start = *Answer(0, 0);
  int held = 0;
  for (size_t i = 1; i < states_.size(); ++i) {
    const plant_state_t& s = states_[i];
    const plant_state_t& previous = states_[i - 1];
    EXPECT_EQ(s.seq, previous.seq + 1);
    EXPECT_EQ(s.episode_step, previous.episode_step + 1);
    EXPECT_GE(s.tick_late_us, 0);
    // Ticks at absolute times from the start state: never early.
    EXPECT_GE(s.plant_time_us - start.plant_time_us, s.episode_step * kTickUs)
        << "tick " << s.episode_step;
    if (s.action_held) {
      held++;
      EXPECT_EQ(s.applied_action, previous.applied_action)
          << "a held tick applies the previous action, tick " << s.episode_step;
    }
  }
  EXPECT_EQ(states_.back().episode_step, 100);
  EXPECT_GE(held, 90);
  Send(kRun, seq, plant_command_t::STOP, {}, -1, true);
  EXPECT_EQ(plant->Wait(10), 0) << plant->Output();
}

// A real-time reset whose start state was lost is repeated by hbf-sim:
// answered with the start state again before the first tick, and after it
// (the plant ticked on, the sim still awaits a start) a new start.
TEST_P(PlantProtocolTest, RealTimeRepeatedResetGivesAStartStateAgain) {
  const std::string dir =
      FreshDir(std::string("plant_protocol_reset_") + KindName(GetParam()));
  auto plant = StartPlant(dir);
  Send(kRun, 0, plant_command_t::RESET, {}, -1, /*realtime=*/true);
  ASSERT_TRUE(Serve([&] { return Answer(0, 0) != nullptr; }, 5));
  // Ticks come (episode_step 1, 2, ...) while nothing acts.
  ASSERT_TRUE(Serve([&] { return states_.back().episode_step >= 3; }, 5));
  const size_t before = states_.size();
  Send(kRun, 0, plant_command_t::RESET, {}, -1, /*realtime=*/true);
  ASSERT_TRUE(Serve(
      [&] {
        for (size_t i = before; i < states_.size(); ++i) {
          if (states_[i].episode_step == 0) return true;
        }
        return false;
      },
      5))
      << plant->Output();
  for (size_t i = before; i < states_.size(); ++i) {
    if (states_[i].episode_step != 0) continue;
    EXPECT_EQ(states_[i].command_seq, 0);
    EXPECT_FALSE(states_[i].has_transition);
    EXPECT_GT(states_[i].seq, states_[before - 1].seq);
    break;
  }
  Send(kRun, 1, plant_command_t::STOP, {}, -1, true);
  EXPECT_EQ(plant->Wait(10), 0) << plant->Output();
}

INSTANTIATE_TEST_SUITE_P(
    Plants, PlantProtocolTest,
    ::testing::Values(PlantKind{"pendulum_java", true, true, 2},
                      PlantKind{"pendulum", false, false, 3}),
    PrintKind);

}  // namespace
}  // namespace hbf
