// hbf-top on a terminal (tmux, send-keys and capture-pane) against a real
// 4-member run: it waits without a run, follows the run from its start,
// shows a killed member as not alive, ends with the shares and missing
// counts the run's files hold, and quits on q and on Ctrl-C with exit 0.
#include <signal.h>
#include <unistd.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

// A tmux server of this test process only.
class Tmux {
 public:
  // A tmux server exits with its last session: the session that holds it
  // keeps it up between the sessions that end (a new-session that races a
  // server on its way out fails with "server exited unexpectedly").
  explicit Tmux(const std::string& dir)
      : dir_(dir), server_("hbftop" + std::to_string(getpid())) {
    const auto r =
        RunCommand(Base() + " new-session -d -s keeper 'sleep 3600'");
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
  ~Tmux() { RunCommand(Base() + " kill-server 2>/dev/null"); }
  Tmux(const Tmux&) = delete;
  Tmux& operator=(const Tmux&) = delete;

  // Starts session `name` running hbf-top with `args`; its exit code goes
  // to ExitFile(name).
  void Start(const std::string& name, const std::string& args) {
    const std::string command =
        Bin("monitor/hbf-top") + " " + args + "; echo $? > " + ExitFile(name);
    const auto r = RunCommand(Base() + " new-session -d -s " + name +
                              " -x 150 -y 40 \"" + command + "\"");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  std::string Capture(const std::string& name) {
    return RunCommand(Base() + " capture-pane -p -t " + name + " 2>&1").output;
  }
  void Keys(const std::string& name, const std::string& keys) {
    RunCommand(Base() + " send-keys -t " + name + " " + keys);
  }
  std::string ExitFile(const std::string& name) const {
    return dir_ + "/" + name + ".exit";
  }

 private:
  std::string Base() const { return "tmux -L " + server_; }
  std::string dir_, server_;
};

// The member lines of a capture: member id -> its cells.
std::map<int, std::vector<std::string>> MemberLines(const std::string& screen) {
  std::map<int, std::vector<std::string>> rows;
  std::istringstream in(screen);
  std::string line;
  bool table = false;
  while (std::getline(in, line)) {
    if (line.rfind("member alive", 0) == 0) {
      table = true;
      continue;
    }
    if (!table) continue;
    std::istringstream cells(line);
    std::vector<std::string> row;
    std::string cell;
    while (cells >> cell) row.push_back(cell);
    if (row.empty()) break;
    rows[std::stoi(row[0])] = row;
  }
  return rows;
}

TEST(TopTmuxTest, WaitsFollowsARunSurvivesAKilledMemberAndQuits) {
  const std::string dir = FreshDir("top_tmux");
  const std::string run = dir + "/run";
  const std::string url = "udpm://239.255.76.67:7911?ttl=0";
  Tmux tmux(dir);

  // No run: it says it is waiting; Ctrl-C ends it with exit 0.
  tmux.Start("idle", "--lcm-url '" + url + "' --interval 0.1");
  ASSERT_TRUE(WaitFor(
      [&] {
        return Contains(tmux.Capture("idle"), "waiting for a run on " + url);
      },
      10))
      << tmux.Capture("idle");
  tmux.Keys("idle", "C-c");
  ASSERT_TRUE(
      WaitFor([&] { return !ReadText(tmux.ExitFile("idle")).empty(); }, 10));
  EXPECT_EQ(ReadText(tmux.ExitFile("idle")), "0\n");

  // A run of 4 members, watched from its start.
  tmux.Start("top", "--lcm-url '" + url + "' --interval 0.1");
  ASSERT_TRUE(WaitFor(
      [&] { return Contains(tmux.Capture("top"), "waiting for a run"); }, 10));
  Background script(LaunchLocal() + SmallRun(4, 12000, 7911, 911) +
                        " --no-restart --run.out " + run,
                    dir + "/script.txt");
  std::string screen;
  ASSERT_TRUE(WaitFor(
      [&] {
        screen = tmux.Capture("top");
        return Contains(screen, "run 911 | pendulum | DC-ED-DC | 4 members") &&
               Contains(screen, "running |") &&
               MemberLines(screen).size() == 4 &&
               MemberLines(screen)[1].size() > 2 &&
               MemberLines(screen)[1][1] == "yes";
      },
      60))
      << screen << script.Output();
  for (const auto& [member, row] : MemberLines(screen)) {
    EXPECT_EQ(row[1], "yes") << "member " << member << "\n" << screen;
  }

  // Member 1 killed mid-run: shown as not alive, the others go on.
  const auto pids = FindProcesses({"hbf-learner", "--member 1", "7911"});
  ASSERT_EQ(pids.size(), 1u);
  ASSERT_EQ(kill(pids[0], SIGKILL), 0);
  ASSERT_TRUE(WaitFor(
      [&] {
        screen = tmux.Capture("top");
        auto rows = MemberLines(screen);
        return rows.size() == 4 && rows[1].size() > 2 && rows[1][1] == "NO" &&
               rows[1][2] == "LOST" && rows[0][1] == "yes";
      },
      20))
      << screen;
  EXPECT_TRUE(script.Running()) << "the run ended too soon for the test:\n"
                                << script.Output();

  // The end: completed without member 1 (exit 4); the monitor says so and
  // shows what the run's files hold.
  ASSERT_EQ(script.Wait(120), 4) << script.Output();
  ASSERT_TRUE(WaitFor(
      [&] {
        screen = tmux.Capture("top");
        return Contains(screen, "RUN ENDED: completed");
      },
      10))
      << screen;
  const auto rows = MemberLines(screen);
  ASSERT_EQ(rows.size(), 4u) << screen;
  std::map<int, double> missing, late;
  const auto arbiter = ReadCsv(run + "/arbiter.csv");
  for (size_t r = 1; r < arbiter.size(); ++r) {
    missing[std::stoi(arbiter[r][2])] += std::stod(arbiter[r][7]);
    late[std::stoi(arbiter[r][2])] += std::stod(arbiter[r][9]);
  }
  EXPECT_GT(missing[1], 0);
  for (const auto& [member, row] : rows) {
    // member alive state lat_us score share [*] upd/step replay missing
    // invalid nonfin late restarts: the share is the cell with '%', missing
    // the fifth cell from the end (the active mark '*' may be absent).
    ASSERT_GE(row.size(), 12u) << screen;
    std::string share;
    for (const std::string& cell : row) {
      if (!cell.empty() && cell.back() == '%') share = cell;
    }
    ASSERT_FALSE(share.empty()) << screen;
    const double expected =
        100.0 * SummaryValue(run + "/arbiter_summary.txt",
                             "member " + std::to_string(member) +
                                 " active_share_learning");
    EXPECT_NEAR(std::stod(share), expected, 0.051)
        << "member " << member << "\n"
        << screen;
    EXPECT_EQ(std::stod(row[row.size() - 5]), missing[member])
        << "member " << member << "\n"
        << screen;
    EXPECT_EQ(std::stod(row[row.size() - 2]), late[member])
        << "member " << member << "\n"
        << screen;
    // --no-restart: the killed member stays dead, none is restarted.
    EXPECT_EQ(row.back(), "-") << "member " << member << "\n" << screen;
  }

  // q quits, exit 0.
  tmux.Keys("top", "q");
  ASSERT_TRUE(
      WaitFor([&] { return !ReadText(tmux.ExitFile("top")).empty(); }, 10));
  EXPECT_EQ(ReadText(tmux.ExitFile("top")), "0\n");
}

}  // namespace
}  // namespace hbf
