// Real-time runs (docs/real-time.md): real processes over real LCM, the plant
// ticking on the wall clock at a time scale that fits the suite. What is
// checked is what the run's files say: every executed action is its step's
// final action or the held one, the figures are written and agree, a
// stopped member is late while the plant keeps its rate, and a learner's
// proposals do not wait for its training.

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "common/files.h"
#include "common/memory_monitor.h"
#include "tests/integration/busy_machine_note.h"
#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

using Rows = std::vector<std::vector<std::string>>;

size_t Index(const Rows& rows, const std::string& name) {
  for (size_t i = 0; i < rows[0].size(); ++i) {
    if (rows[0][i] == name) return i;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

double Median(std::vector<double> x) {
  if (x.empty()) return NAN;
  std::sort(x.begin(), x.end());
  return x[x.size() / 2];
}

// 10 ms ticks (the pendulum's 30 ms at time scale 3), actions due 3.3 ms
// after the tick.
std::string Realtime() { return " --run.mode realtime --run.time_scale 3"; }

// The ticks hbf-sim skipped because it came to them more than a period late
// (run/tick_schedule.h), from the summary's real-time line (a failure when
// the line is missing).
long SkippedTicks(const std::string& summary) {
  return NumberAfter(summary, "late final actions, ");
}

// A sim that waited for a stopped peer would skip every tick of the stop
// (100 for a second of 10 ms ticks). A sim that does not wait skips none of
// its own accord, but a loaded 2-core CI runner can starve it for a period
// now and then: at most this many skipped ticks are the machine's.
constexpr long kStarvedTicks = 5;

// Every row of actions.csv against ticks.csv (same steps, same sources) and
// the arbiter's final_actions.csv: a final action is that step's, a held
// one the previous step's executed action, a safe one zero at an episode's
// first step. Returns the number of steps that were not decided in time.
int64_t CheckExecutedActions(const std::string& run) {
  const Rows actions = ReadCsv(run + "/actions.csv");
  const Rows ticks = ReadCsv(run + "/ticks.csv");
  const Rows finals = ReadCsv(run + "/final_actions.csv");
  EXPECT_GT(actions.size(), 100u);
  EXPECT_EQ(actions.size(), ticks.size());
  if (actions.size() != ticks.size() || actions.size() < 2) return -1;
  std::map<std::string, std::string> final_of;  // step -> a0
  for (size_t r = 1; r < finals.size(); ++r)
    final_of[finals[r][0]] = finals[r][3];
  const size_t source = Index(actions, "source");
  const size_t latency = Index(ticks, "latency_us");
  int64_t not_final = 0;
  std::string last_episode, last_a0;
  for (size_t r = 1; r < actions.size(); ++r) {
    const std::vector<std::string>& a = actions[r];
    const std::vector<std::string>& t = ticks[r];
    EXPECT_EQ(a[0], t[0]) << "row " << r;
    EXPECT_EQ(a[source], t[5]) << "step " << a[0];
    const bool first = t[1] != last_episode;
    if (a[source] == "final") {
      EXPECT_TRUE(final_of.count(a[0])) << "step " << a[0] << " was decided";
      EXPECT_EQ(a[3], final_of[a[0]]) << "step " << a[0];
      EXPECT_GE(std::stol(t[latency]), 0) << "step " << a[0];
    } else {
      not_final++;
      EXPECT_EQ(t[latency], "-1") << "step " << a[0];
      if (a[source] == "held") {
        EXPECT_FALSE(first) << "step " << a[0];
        EXPECT_EQ(a[3], last_a0) << "step " << a[0] << " holds the last action";
      } else {
        EXPECT_EQ(a[source], "safe") << "step " << a[0];
        EXPECT_TRUE(first) << "step " << a[0];
        EXPECT_EQ(std::stod(a[3]), 0.0) << "step " << a[0];
      }
    }
    last_episode = t[1];
    last_a0 = a[3];
  }
  return not_final;
}

// A real-time run's files agree with each other and with its clock; the
// run is made with `options` (e.g. a plant process); `*summary` is its
// summary.
void CheckConsistentRun(const std::string& name, int port,
                        const std::string& options, std::string* summary_out) {
  const std::string dir = FreshDir(name);
  const std::string run = dir + "/run";
  // Member 1 is wide (256-256, 4 updates per step): its training takes a
  // good part of each period, which its proposals must not wait for.
  Background script(LaunchLocal() + SmallRun(4, 2000, port, port) + Realtime() +
                        options +
                        " --member.1.layer1 256 --member.1.layer2 256"
                        " --run.out " +
                        run,
                    dir + "/script.txt");
  const int code = script.Wait(200);
  ASSERT_TRUE(code == 0 || code == 4) << script.Output();
  for (const char* file : {"ticks.csv", "realtime.csv", "actions.csv",
                           "final_actions.csv", "episodes.csv"}) {
    ExpectWellFormedCsv(run + "/" + file);
  }
  const int64_t not_final = CheckExecutedActions(run);
  const Rows episodes = ReadCsv(run + "/episodes.csv");
  const Rows realtime = ReadCsv(run + "/realtime.csv");
  ASSERT_EQ(realtime.size(), episodes.size());
  double missed = 0, ticks = 0;
  for (double m : Column(realtime, "missed")) missed += m;
  for (double t : Column(realtime, "ticks")) ticks += t;
  EXPECT_EQ(missed, not_final);
  const Rows tick_rows = ReadCsv(run + "/ticks.csv");
  EXPECT_EQ(ticks, tick_rows.size() - 1);
  const std::string summary = ReadText(run + "/summary.txt");
  *summary_out = summary;
  EXPECT_TRUE(Contains(
      summary, "real time: " + std::to_string(static_cast<int>(ticks)) +
                   " ticks, " + std::to_string(static_cast<int>(missed)) +
                   " missed deadlines"))
      << summary;
  EXPECT_TRUE(Contains(summary, "tick lateness: p50 ")) << summary;
  EXPECT_TRUE(Contains(summary, "observation-to-action latency: p50 "));
  EXPECT_TRUE(Contains(summary, "late proposals per member:"));
  // The machine's memory monitor, where one runs, is named, and the ticks
  // right after it ran are marked and summarized apart (docs/real-time.md,
  // "The machine's memory monitor"); where none runs, none is marked.
  double marked = 0;
  for (double m : Column(tick_rows, "monitor_ran")) {
    EXPECT_TRUE(m == 0 || m == 1) << m;
    marked += m;
  }
  const MemoryMonitors monitors = FindMemoryMonitors();
  if (monitors.running > 0) {
    EXPECT_TRUE(Contains(summary, "this machine runs a DAMON memory monitor"))
        << summary;
    // Ticks 10 ms apart see about one sample per sampling interval.
    if (monitors.shortest_sample_us > 0) {
      EXPECT_GE(marked, 0.5 * ticks * 10000 / monitors.shortest_sample_us);
    }
    EXPECT_LT(marked, 0.5 * ticks);
    EXPECT_TRUE(Contains(summary,
                         "ticks right after the machine's memory "
                         "monitor ran: p50 "))
        << summary;
    // ... and hbf-sim woke the run after its samples (run.monitor_wakeup).
    EXPECT_TRUE(Contains(summary, "hbf-sim woke the run's processes after "))
        << summary;
  } else {
    EXPECT_EQ(marked, 0);
    EXPECT_FALSE(Contains(summary, "memory monitor")) << summary;
  }
  // run_local.sh drew the real-time figure with the others.
  const std::string png = ReadText(run + "/realtime.png");
  EXPECT_EQ(png.substr(0, 8), "\x89PNG\r\n\x1a\n") << "realtime.png";
  // Its caption (also its PNG Title, a tEXt chunk) says which run and which
  // clock it shows: the pendulum's 30 ms at time scale 3.
  EXPECT_TRUE(Contains(png, "Title")) << "realtime.png has no Title";
  EXPECT_TRUE(Contains(png,
                       "real time: period 30 ms, deadline 10 ms, time "
                       "scale 3"))
      << "realtime.png's caption";
  EXPECT_TRUE(Contains(png, "run " + std::to_string(port)))
      << "realtime.png's caption names run " << port;
  EXPECT_TRUE(Contains(summary, "realtime.png")) << summary;
  // The plant kept its clock: the ticks went out 10 ms apart (the
  // monotonic time of each, ticks.csv published_us), and the run took about
  // ticks × 10 ms.
  std::vector<double> published = Column(tick_rows, "published_us");
  ASSERT_EQ(published.size(), static_cast<size_t>(ticks));
  std::vector<double> gaps;
  for (size_t i = 1; i < published.size(); ++i) {
    gaps.push_back(published[i] - published[i - 1]);
  }
  EXPECT_GT(*std::min_element(gaps.begin(), gaps.end()), 0);
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  EXPECT_NEAR(gaps[gaps.size() / 2], 10000, 1000) << "median tick gap, us";
  const double wall_s = Column(episodes, "wall_s").back();
  EXPECT_GT(wall_s, 0.95 * ticks * 0.010) << summary;
  EXPECT_LT(wall_s, 1.15 * ticks * 0.010) << summary;
  std::printf("real-time run: %.0f ticks in %.1f s, %.0f missed\n%s", ticks,
              wall_s, missed, summary.c_str());

  // The wide member's proposals came at once, while it trained: a typical
  // proposal took less than a millisecond and less than the training one
  // step owes it (updates per step × one update).
  const Rows learner = ReadCsv(run + "/learner_01.csv");
  std::vector<double> propose, training;
  const std::vector<double> mean_us = Column(learner, "propose_us_mean");
  const std::vector<double> per_step = Column(learner, "updates_per_step");
  const std::vector<double> update_us = Column(learner, "update_us");
  const std::vector<double> test = Column(learner, "test");
  for (size_t i = 0; i < mean_us.size(); ++i) {
    if (test[i] == 0 && per_step[i] > 0) {
      propose.push_back(mean_us[i]);
      training.push_back(per_step[i] * update_us[i]);
    }
  }
  ASSERT_GE(propose.size(), 5u) << ReadText(run + "/learner_01.csv");
  // It said where its training memory went (run.huge_pages, on by default):
  // the heap in huge pages, or why not.
  const std::string log = ReadText(run + "/logs/learner_01.log");
  EXPECT_TRUE(Contains(log, "; huge pages: ")) << log;
  std::printf("member 1: proposal %.0f us, training %.0f us per step\n",
              Median(propose), Median(training));
  EXPECT_LT(Median(propose), 1000.0) << ReadText(run + "/learner_01.csv");
  EXPECT_LT(Median(propose), Median(training))
      << ReadText(run + "/learner_01.csv");
}

// A failed timing test prints how busy the machine was
// (busy_machine_note.h): the load against the CPUs and the CPU pressure.
TEST(BusyMachineNoteTest, SaysTheLoadAgainstTheCpus) {
  const std::string load = MachineLoad();
  EXPECT_TRUE(Contains(load, "load average ")) << load;
  EXPECT_TRUE(Contains(load, " CPUs")) << load;
  if (ReadText("/proc/pressure/cpu").empty()) return;  // no PSI here
  EXPECT_TRUE(Contains(load, "CPU pressure ")) << load;
}

TEST(RealtimeRunTest, EveryActionIsItsStepsFinalOrTheHeldOneAndIsMeasured) {
  std::string summary;
  CheckConsistentRun("realtime_consistent", 7901, "", &summary);
}

// The same with the pendulum as a plant process (docs/plants.md): it keeps
// the clock, hbf-sim turns each of its ticks into a step.
TEST(RealtimeRunTest, APlantProcessKeepsTheClockAndTheSameHolds) {
  std::string summary;
  CheckConsistentRun("realtime_plant", 7905, " --plant pendulum", &summary);
  EXPECT_TRUE(Contains(summary, "states accepted, 0 refused")) << summary;
}

TEST(RealtimeRunTest, AStoppedMemberIsMissingWhileThePlantKeepsItsRate) {
  const std::string dir = FreshDir("realtime_sigstop");
  const std::string run = dir + "/run";
  Background script(LaunchLocal() + SmallRun(4, 3000, 7902, 7902) + Realtime() +
                        " --run.out " + run,
                    dir + "/script.txt");
  ASSERT_TRUE(
      WaitFor([&] { return ReadCsv(run + "/episodes.csv").size() >= 6; }, 90))
      << script.Output();
  const auto pids = FindProcesses({"hbf-learner", "--member 2", "7902"});
  ASSERT_EQ(pids.size(), 1u);
  const size_t ticks_before = ReadCsv(run + "/ticks.csv").size();
  ASSERT_EQ(kill(pids[0], SIGSTOP), 0);
  usleep(1'000'000);
  ASSERT_EQ(kill(pids[0], SIGCONT), 0);
  const int code = script.Wait(200);
  // Stopped for about as long as the heartbeat timeout: it may count as
  // absent (exit 4, "back"), never as lost for good.
  ASSERT_TRUE(code == 0 || code == 4) << script.Output();
  const std::string summary = ReadText(run + "/summary.txt");
  EXPECT_FALSE(Contains(summary, "until the end")) << summary;
  // Its steps were decided without it...
  const Rows arbiter = ReadCsv(run + "/arbiter.csv");
  const size_t member = Index(arbiter, "member");
  const size_t missing = Index(arbiter, "missing");
  const size_t episode = Index(arbiter, "episode");
  double missed_2 = 0, missed_others = 0, missed_2_at_end = 0;
  const int last_episode = std::stoi(arbiter.back()[episode]);
  for (size_t r = 1; r < arbiter.size(); ++r) {
    const double m = std::stod(arbiter[r][missing]);
    if (arbiter[r][member] == "2") {
      missed_2 += m;
      if (std::stoi(arbiter[r][episode]) >= last_episode - 2) {
        missed_2_at_end += m;
      }
    } else {
      missed_others += m;
    }
  }
  EXPECT_GE(missed_2, 50) << "1 s of 10 ms ticks without member 2";
  // ...and it came back: the last episodes had its proposals.
  EXPECT_LE(missed_2_at_end, 3) << ReadText(run + "/arbiter.csv");
  // The plant kept its rate meanwhile: no more ticks skipped than a
  // starved machine skips, and the ticks of the second after the stop were
  // on time (well within a period).
  const Rows ticks = ReadCsv(run + "/ticks.csv");
  std::vector<double> lateness;
  for (size_t r = ticks_before; r < std::min(ticks.size(), ticks_before + 100);
       ++r) {
    lateness.push_back(std::stod(ticks[r][3]));
  }
  ASSERT_FALSE(lateness.empty());
  EXPECT_LT(Median(lateness), 2000) << summary;
  EXPECT_LE(SkippedTicks(summary), kStarvedTicks) << summary;
  std::printf("member 2 missing %.0f member-steps, others %.0f\n%s", missed_2,
              missed_others, summary.c_str());
}

// hbf-sim itself stopped (SIGSTOP) for a second: the ticks of that second
// are skipped, and that is an incident the status names with how long the
// sim did not run; by default (run.max_skipped_ticks = 0) the run then did
// not do what was asked: exit 4, never a plain "completed".
TEST(RealtimeRunTest, AStalledSimIsNamedInTheStatusAndExitsFour) {
  const std::string dir = FreshDir("realtime_sim_stall");
  const std::string run = dir + "/run";
  Background script(LaunchLocal() + SmallRun(2, 1500, 7907, 7907) + Realtime() +
                        " --run.out " + run,
                    dir + "/script.txt");
  ASSERT_TRUE(
      WaitFor([&] { return ReadCsv(run + "/episodes.csv").size() >= 3; }, 90))
      << script.Output();
  const auto pids = FindProcesses({"hbf-sim", "7907"});
  ASSERT_EQ(pids.size(), 1u);
  ASSERT_EQ(kill(pids[0], SIGSTOP), 0);
  usleep(1'000'000);
  ASSERT_EQ(kill(pids[0], SIGCONT), 0);
  const int code = script.Wait(200);
  EXPECT_EQ(code, 4) << script.Output();
  const std::string status = ReadText(run + "/status");
  const std::string summary = ReadText(run + "/summary.txt");
  // About 100 ticks of 10 ms.
  const long skipped = SkippedTicks(summary);
  EXPECT_GE(skipped, 80) << summary;
  const std::string words =
      std::to_string(skipped) + " ticks were skipped (the sim did not run for ";
  EXPECT_EQ(status.rfind("completed, but ", 0), 0u) << status;
  ASSERT_TRUE(Contains(status, words)) << status;
  const double stalled_s =
      std::stod(status.substr(status.find(words) + words.size()));
  EXPECT_GE(stalled_s, 0.9) << status;
  EXPECT_LT(stalled_s, 2.0) << status;
  EXPECT_TRUE(Contains(summary, "[sim] " + status)) << summary;
  EXPECT_TRUE(Contains(script.Output(), "run_local.sh: the run " + status))
      << script.Output();
}

TEST(RealtimeRunTest, AStoppedArbiterMeansHeldActionsAndNoLateOneApplied) {
  const std::string dir = FreshDir("realtime_arbiter_stop");
  const std::string run = dir + "/run";
  Background script(LaunchLocal() + SmallRun(4, 2000, 7903, 7903) + Realtime() +
                        " --run.out " + run,
                    dir + "/script.txt");
  ASSERT_TRUE(
      WaitFor([&] { return ReadCsv(run + "/episodes.csv").size() >= 4; }, 90))
      << script.Output();
  const auto pids = FindProcesses({"hbf-arbiter", "7903"});
  ASSERT_EQ(pids.size(), 1u);
  // Twice 0.3 s without decisions (well below run.peer_timeout_s): the
  // plant goes on with held actions, and the decisions the arbiter makes
  // when it resumes come too late to be applied.
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(kill(pids[0], SIGSTOP), 0);
    usleep(300'000);
    ASSERT_EQ(kill(pids[0], SIGCONT), 0);
    usleep(1'500'000);
  }
  const int code = script.Wait(200);
  ASSERT_TRUE(code == 0 || code == 4) << script.Output();
  const int64_t not_final = CheckExecutedActions(run);
  EXPECT_GE(not_final, 40) << "2 × 0.3 s of 10 ms ticks";
  const std::string summary = ReadText(run + "/summary.txt");
  // The decisions of the stopped steps came, late, and were counted.
  EXPECT_GE(NumberAfter(summary, "%), "), 1) << summary;
  // 2 × 0.3 s would be 60 skipped ticks had the sim waited for the arbiter.
  EXPECT_LE(SkippedTicks(summary), kStarvedTicks) << summary;
  EXPECT_EQ(NumberAfter(summary, " ticks, "), not_final) << summary;
  std::printf("%lld steps held or safe\n%s", static_cast<long long>(not_final),
              summary.c_str());
}

// After each sample of the machine's memory monitor, hbf-sim wakes the
// run's processes between two ticks (docs/real-time.md, "The machine's
// memory monitor"). The monitor is the test's own, so that this holds on
// every machine: a DAMON sysfs folder (HBF_DAMON_ADMIN) whose kdamond is a
// shell that wakes every 200 ms, each of its runs a "sample".
TEST(RealtimeRunTest, AMemoryMonitorsSamplesWakeTheRunBetweenTicks) {
  const std::string dir = FreshDir("realtime_monitor");
  const std::string run = dir + "/run";
  Background kdamond("sh -c 'while :; do sleep 0.2; done'",
                     dir + "/kdamond.txt");
  ASSERT_GT(kdamond.pid(), 0);
  const std::string damon = dir + "/damon/kdamonds";
  const std::string context = damon + "/0/contexts/0/monitoring_attrs";
  MakeDirectories(context + "/intervals");
  WriteFileAtomically(damon + "/nr_kdamonds", "1\n");
  WriteFileAtomically(damon + "/0/state", "on\n");
  WriteFileAtomically(damon + "/0/pid", std::to_string(kdamond.pid()) + "\n");
  WriteFileAtomically(damon + "/0/contexts/nr_contexts", "1\n");
  WriteFileAtomically(context + "/intervals/sample_us", "200000\n");
  Background script("env HBF_DAMON_ADMIN='" + dir + "/damon' " + LaunchLocal() +
                        SmallRun(2, 1000, 7906, 7906) + Realtime() +
                        " --log --run.out " + run,
                    dir + "/script.txt");
  const int code = script.Wait(120);
  ASSERT_TRUE(code == 0 || code == 4) << script.Output();
  const std::string summary = ReadText(run + "/summary.txt");
  EXPECT_TRUE(Contains(summary,
                       "this machine runs a DAMON memory monitor (1 kdamond, "
                       "sampling every 200 ms)"))
      << summary;
  // Its samples were seen between the ticks, and nearly all of them left
  // time to wake the run before the next tick (1 ms of each 10 ms period
  // is too near).
  const long woken = NumberAfter(summary, "woke the run's processes after ");
  const long too_near = NumberAfter(summary, " of the monitor's samples; ");
  const double wall_s = Column(ReadCsv(run + "/episodes.csv"), "wall_s").back();
  std::printf("%.1f s: woken after %ld samples, %ld too near a tick\n", wall_s,
              woken, too_near);
  EXPECT_GE(woken + too_near, 0.5 * wall_s / 0.2) << summary;
  EXPECT_GT(woken, 2 * too_near) << summary;
  // The ticks right after a sample are marked, as for the machine's own.
  double marked = 0;
  for (double m : Column(ReadCsv(run + "/ticks.csv"), "monitor_ran")) {
    marked += m;
  }
  EXPECT_GE(marked, 0.5 * wall_s / 0.2);
  // Each wake-up is a run announcement on the bus, which every process of
  // the run receives: the run's log holds one for each (and no more than
  // those and the 1 Hz ones of the whole run).
  lcm::LogFile log(run + "/run.lcmlog", "r");
  ASSERT_TRUE(log.good());
  long announcements = 0;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    if (e->channel == "HBF_RUN") announcements++;
  }
  EXPECT_GE(announcements, woken);
  EXPECT_LE(announcements, woken + wall_s + 10);
}

// A real-time run writes whole-run checkpoint sets as a lockstep one does
// (docs/resume.md): stopped with Ctrl-C after one, it resumes from it with
// every member's learned state and both histories, and its files go on
// whole (not bit-identical: real time is not).
TEST(RealtimeRunTest, AStoppedRunResumesFromItsNewestSet) {
  const std::string dir = FreshDir("realtime_resume");
  const std::string run = dir + "/run";
  Background part1(LaunchLocal() + SmallRun(4, 3000, 7908, 7908) + Realtime() +
                       " --run.checkpoint_every_episodes 2 --run.out " + run,
                   dir + "/part1.txt");
  ASSERT_TRUE(WaitFor(
      [&] {
        return Contains(ReadText(run + "/logs/sim.log"),
                        "checkpoint set 5 written");
      },
      90))
      << part1.Output();
  ASSERT_EQ(kill(-part1.pid(), SIGINT), 0);
  ASSERT_EQ(part1.Wait(60), 3) << part1.Output();
  const int stopped_at =
      static_cast<int>(ReadCsv(run + "/episodes.csv").size());
  Background part2(LaunchLocal() + "--resume " + run + " --port 7908",
                   dir + "/part2.txt");
  const int code = part2.Wait(200);
  const std::string summary = ReadText(run + "/summary.txt");
  ASSERT_TRUE(code == 0 || code == 4) << part2.Output();
  EXPECT_TRUE(
      Contains(summary, "resumed 1 time; this part from checkpoint set"))
      << summary;
  // Every member and the arbiter went on from their parts.
  for (int m = 0; m < 4; ++m) {
    char name[64];
    std::snprintf(name, sizeof(name), "/logs/learner_%02d.log", m);
    EXPECT_TRUE(Contains(ReadText(run + name), "from checkpoint set"))
        << ReadText(run + name);
  }
  EXPECT_TRUE(Contains(ReadText(run + "/logs/arbiter.log"),
                       "resumed from checkpoint set"));
  // Each episode once, in order, in every per-episode file; a row per tick.
  const Rows episodes = ReadCsv(run + "/episodes.csv");
  ASSERT_EQ(episodes.size(), 46u) << "stopped at " << stopped_at;
  for (size_t r = 1; r < episodes.size(); ++r) {
    EXPECT_EQ(episodes[r][0], std::to_string(r - 1));
  }
  for (const char* file : {"/realtime.csv", "/learner_00.csv"}) {
    const Rows rows = ReadCsv(run + file);
    ASSERT_EQ(rows.size(), episodes.size()) << file;
    EXPECT_EQ(rows.back()[0], "44") << file;
  }
  EXPECT_EQ(ReadCsv(run + "/arbiter.csv").size(), 1u + 45 * 4);
  EXPECT_EQ(ReadCsv(run + "/ticks.csv").size(),
            ReadCsv(run + "/actions.csv").size());
  EXPECT_EQ(ReadCsv(run + "/results.csv").size(), 16u);
  // The pause for each set is no skipped tick.
  EXPECT_EQ(SkippedTicks(summary), 0) << summary;
}

}  // namespace
}  // namespace hbf
