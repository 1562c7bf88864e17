// Whole-run resume (docs/resume.md) through launch_scripts/run_local.sh:
// a lockstep run interrupted (SIGKILL of every process at a random moment,
// Ctrl-C) and resumed from its checkpoint sets gives the same actions.csv,
// results.csv and episodes.csv as the same run uninterrupted; bad resumes
// are refused with exit 2 and change nothing.
#include <dirent.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/integration/run_helpers.h"

namespace hbf {
namespace {

using testing::FreshDir;
using testing::ReadCsv;
using testing::ReadText;
using testing::RunCommand;

// A small lockstep ensemble that writes a set every 2 learning episodes.
std::string WriteConfig(const std::string& dir) {
  const std::string path = dir + "/resume.ini";
  std::ofstream(path) << "include = " << testing::SourceDir()
                      << "/configs/pendulum/pendulum.ini\n"
                         "[run]\nmembers = 4\nsteps = 10000\n"
                         "test_interval = 2\ncheckpoint_every_episodes = 2\n"
                         "record_actions = true\nprogress = false\n"
                         "[ddpg]\nlayer1 = 32\nlayer2 = 24\n"
                         "observation_steps = 200\n";
  return path;
}

std::string Launch() {
  return "cd '" + testing::SourceDir() + "' && HBF_BUILD_DIR='" +
         testing::BinaryDir() + "' exec launch_scripts/run_local.sh ";
}

// Starts `args` of run_local.sh in a process group of its own.
pid_t StartGroup(const std::string& args, const std::string& log) {
  const std::string command = Launch() + args + " > '" + log + "' 2>&1";
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid, pid);
  return pid;
}

int WaitExit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The set numbers committed in `run`/resume.
std::vector<int> Manifests(const std::string& run) {
  std::vector<int> sets;
  if (DIR* d = opendir((run + "/resume").c_str())) {
    while (const dirent* e = readdir(d)) {
      int set = 0;
      if (std::sscanf(e->d_name, "set_%d.manifest", &set) == 1) {
        sets.push_back(set);
      }
    }
    closedir(d);
  }
  return sets;
}

// The newest set committed in `run` (a run killed between committing a set
// and removing the one before holds both); -1 when none.
int NewestManifest(const std::string& run) {
  int newest = -1;
  for (int set : Manifests(run)) newest = std::max(newest, set);
  return newest;
}

// Waits until `run` committed a set with a number of at least `at_least`.
bool WaitForSet(const std::string& run, int at_least) {
  for (int i = 0; i < 600; ++i) {
    for (int set : Manifests(run)) {
      if (set >= at_least) return true;
    }
    usleep(50'000);
  }
  return false;
}

// A CSV without its wall_s column (the one thing a resume changes).
std::vector<std::vector<std::string>> WithoutWallTime(const std::string& path) {
  auto rows = ReadCsv(path);
  if (rows.empty()) return rows;
  size_t wall = rows[0].size();
  for (size_t i = 0; i < rows[0].size(); ++i) {
    if (rows[0][i] == "wall_s") wall = i;
  }
  for (auto& row : rows) {
    if (wall < row.size()) row.erase(row.begin() + static_cast<long>(wall));
  }
  return rows;
}

void ExpectSameRun(const std::string& reference, const std::string& resumed) {
  const std::string actions = ReadText(reference + "/actions.csv");
  EXPECT_GT(actions.size(), 1000u);
  EXPECT_TRUE(actions == ReadText(resumed + "/actions.csv"))
      << "actions.csv differs";
  // The arbiter's rows too: written at each episode's end step, in order.
  EXPECT_TRUE(ReadText(reference + "/arbiter.csv") ==
              ReadText(resumed + "/arbiter.csv"))
      << "arbiter.csv differs";
  for (const char* file : {"/results.csv", "/episodes.csv"}) {
    const auto a = WithoutWallTime(reference + file);
    EXPECT_GT(a.size(), 10u) << file;
    EXPECT_TRUE(a == WithoutWallTime(resumed + file)) << file << " differs";
  }
  EXPECT_EQ(ReadText(resumed + "/status"), "completed\n");
}

// The uninterrupted run everything is compared with.
std::string ReferenceRun(const std::string& dir, const std::string& config) {
  const std::string run = dir + "/reference";
  const auto result =
      RunCommand("launch_scripts/run_local.sh " + config + " --run.out " + run);
  EXPECT_EQ(result.exit_code, 0) << result.output;
  return run;
}

TEST(ResumeTest, KilledAtARandomMomentThenStoppedResumesBitIdentical) {
  const std::string dir = FreshDir("resume_killed");
  const std::string config = WriteConfig(dir);
  const std::string reference = ReferenceRun(dir, config);
  const std::string run = dir + "/run";

  // 1. SIGKILL of every process at a random moment after the first set.
  const unsigned seed = static_cast<unsigned>(
      std::chrono::steady_clock::now().time_since_epoch().count());
  std::mt19937 rng(seed);
  const int delay_ms = std::uniform_int_distribution<int>(0, 1500)(rng);
  SCOPED_TRACE("kill " + std::to_string(delay_ms) +
               " ms after the first set (seed " + std::to_string(seed) + ")");
  pid_t pid = StartGroup(config + " --run.out " + run, dir + "/part1.txt");
  ASSERT_TRUE(WaitForSet(run, 1)) << ReadText(dir + "/part1.txt");
  usleep(static_cast<useconds_t>(delay_ms) * 1000);
  ASSERT_EQ(kill(-pid, SIGKILL), 0);
  WaitExit(pid);
  ASSERT_NE(ReadText(run + "/status"), "completed\n")
      << "the run ended before it was killed; nothing was tested";

  // 2. Resumed, then stopped with Ctrl-C (SIGINT to the whole group) once
  //    it wrote a set of its own: the episode in progress ends, the group
  //    writes a set at its boundary and the run stops there.
  const int before = NewestManifest(run);
  ASSERT_GE(before, 1);
  pid = StartGroup("--resume " + run, dir + "/part2.txt");
  ASSERT_TRUE(WaitForSet(run, before + 1)) << ReadText(dir + "/part2.txt");
  ASSERT_EQ(kill(-pid, SIGINT), 0);
  EXPECT_EQ(WaitExit(pid), 3) << ReadText(dir + "/part2.txt");
  const std::string status = ReadText(run + "/status");
  EXPECT_EQ(
      status.rfind("stopped: stopped by signal 2, at the end of episode ", 0),
      0u)
      << status;
  int episode = -1, set = -1;
  ASSERT_EQ(std::sscanf(status.c_str(),
                        "stopped: stopped by signal 2, at the end of episode "
                        "%d, set %d written",
                        &episode, &set),
            2)
      << status;
  EXPECT_EQ(set, episode + 1);
  EXPECT_EQ(NewestManifest(run), set);
  // Nothing of the run after the set: its files end at the boundary.
  EXPECT_EQ(ReadCsv(run + "/episodes.csv").size(), static_cast<size_t>(set) + 1)
      << "episodes.csv rows";
  const std::string sim_log = ReadText(run + "/logs/sim.log");
  EXPECT_NE(sim_log.find("the run stops at the end of episode"),
            std::string::npos)
      << sim_log;
  for (int m = 0; m < 4; ++m) {
    char name[64];
    std::snprintf(name, sizeof(name), "/logs/learner_%02d.log", m);
    const std::string log = ReadText(run + name);
    EXPECT_NE(log.find("stopped by signal 2, with the run"), std::string::npos)
        << log;
  }

  // 3. Resumed to its end.
  const auto last = RunCommand("launch_scripts/run_local.sh --resume " + run);
  EXPECT_EQ(last.exit_code, 0) << last.output;
  EXPECT_NE(last.output.find("resuming run"), std::string::npos) << last.output;
  EXPECT_NE(ReadText(run + "/summary.txt").find("resumed 2 times"),
            std::string::npos)
      << ReadText(run + "/summary.txt");
  ExpectSameRun(reference, run);
  // Every part's logs are kept.
  EXPECT_FALSE(ReadText(run + "/logs/part_1/sim.log").empty());
  EXPECT_FALSE(ReadText(run + "/logs/part_2/sim.log").empty());
}

// Killed while it wrote a set: the newest set is incomplete (no manifest)
// or damaged; the resume takes the one before it.
TEST(ResumeTest, AnIncompleteOrDamagedNewestSetResumesFromThePreviousOne) {
  const std::string dir = FreshDir("resume_damaged");
  const std::string config = WriteConfig(dir);
  const std::string reference = ReferenceRun(dir, config);
  const std::string run = dir + "/run";
  const pid_t pid =
      StartGroup(config + " --run.out " + run, dir + "/part1.txt");
  ASSERT_TRUE(WaitForSet(run, 20)) << ReadText(dir + "/part1.txt");
  ASSERT_EQ(kill(-pid, SIGKILL), 0);
  WaitExit(pid);
  // The newest set is the one to damage copies of.
  const std::vector<int> sets = {NewestManifest(run)};
  ASSERT_GE(sets[0], 20);
  const std::string resume = run + "/resume/";
  char old_name[64], new_name[64];
  // A later set whose files were written but not its manifest, and one
  // whose manifest lists a file that was cut off.
  for (int later : {sets[0] + 3, sets[0] + 6}) {
    for (const char* kind : {"sim", "arbiter", "member_00", "member_01",
                             "member_02", "member_03"}) {
      const bool member = kind[0] == 'm';
      std::snprintf(old_name, sizeof(old_name), "%s.set_%06d.%s", kind, sets[0],
                    member ? "ckpt" : "state");
      std::snprintf(new_name, sizeof(new_name), "%s.set_%06d.%s", kind, later,
                    member ? "ckpt" : "state");
      ASSERT_EQ(RunCommand("cp '" + resume + old_name + "' '" + resume +
                           new_name + "'")
                    .exit_code,
                0);
    }
  }
  std::snprintf(old_name, sizeof(old_name), "set_%06d.manifest", sets[0]);
  std::snprintf(new_name, sizeof(new_name), "set_%06d.manifest", sets[0] + 6);
  std::string manifest = ReadText(resume + old_name);
  std::snprintf(old_name, sizeof(old_name), "set_%06d", sets[0]);
  std::snprintf(new_name, sizeof(new_name), "set_%06d", sets[0] + 6);
  for (size_t at; (at = manifest.find(old_name)) != std::string::npos;) {
    manifest.replace(at, std::strlen(old_name), new_name);
  }
  std::snprintf(old_name, sizeof(old_name), "set %d\n", sets[0]);
  manifest.replace(manifest.find(old_name), std::strlen(old_name),
                   "set " + std::to_string(sets[0] + 6) + "\n");
  std::ofstream(resume + new_name + ".manifest") << manifest;
  std::snprintf(new_name, sizeof(new_name), "member_02.set_%06d.ckpt",
                sets[0] + 6);
  ASSERT_EQ(truncate((resume + new_name).c_str(), 100), 0);

  const auto resumed =
      RunCommand("launch_scripts/run_local.sh --resume " + run);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(ReadText(run + "/logs/sim.log").find("passed over a newer set"),
            std::string::npos);
  ExpectSameRun(reference, run);
}

// A listing of every file of `dir` with its size and content hash.
std::string Listing(const std::string& dir) {
  return RunCommand("cd '" + dir + "' && find . -type f | sort | xargs md5sum")
      .output;
}

void ExpectRefused(const std::string& run, const std::string& extra,
                   const std::string& reason) {
  const std::string before = Listing(run);
  const auto result =
      RunCommand("launch_scripts/run_local.sh --resume " + run + extra);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find(reason), std::string::npos)
      << "expected '" << reason << "' in:\n"
      << result.output;
  EXPECT_EQ(Listing(run), before) << "a refused resume changed the folder";
}

TEST(ResumeTest, BadResumesAreRefusedAndChangeNothing) {
  const std::string dir = FreshDir("resume_refused");
  const std::string config = WriteConfig(dir);
  // Not a run.
  RunCommand("mkdir -p '" + dir + "/empty' && touch '" + dir + "/empty/x'");
  ExpectRefused(dir + "/empty", "", "not a run folder");
  // A completed run.
  const std::string done = ReferenceRun(dir, config);
  ExpectRefused(done, "", "the run is complete");

  // A stopped run, then each way of getting it wrong.
  const std::string run = dir + "/run";
  const pid_t pid =
      StartGroup(config + " --run.out " + run, dir + "/part1.txt");
  ASSERT_TRUE(WaitForSet(run, 1)) << ReadText(dir + "/part1.txt");
  ASSERT_EQ(kill(-pid, SIGKILL), 0);
  WaitExit(pid);
  ExpectRefused(run, " --run.steps 999",
                "a resumed run keeps its configuration");
  ExpectRefused(run, " configs/pendulum/good.ini", "give no config file");
  // Another version (here: of MuJoCo).
  const std::string versions = ReadText(run + "/versions.txt");
  std::string other = versions;
  other.replace(other.find("mujoco "), 7, "mujoco 9.");
  std::ofstream(run + "/versions.txt") << other;
  ExpectRefused(run, "", "the run was started with other versions");
  std::ofstream(run + "/versions.txt") << versions;
  // Its only set damaged.
  // Its only set (the one before removed once it was committed).
  const std::vector<int> sets = Manifests(run);
  ASSERT_GE(sets.size(), 1u);
  for (int set : sets) {
    if (set != NewestManifest(run)) {
      char old[64];
      std::snprintf(old, sizeof(old), "/resume/set_%06d.manifest", set);
      std::remove((run + old).c_str());
    }
  }
  char name[64];
  std::snprintf(name, sizeof(name), "/resume/sim.set_%06d.state", sets[0]);
  const std::string state = ReadText(run + name);
  std::string damaged = state;
  damaged[damaged.size() / 2] ^= 0x10;
  std::ofstream(run + name, std::ios::binary) << damaged;
  ExpectRefused(run, "", "no complete checkpoint set");
  std::ofstream(run + name, std::ios::binary) << state;
  // Mended, it resumes.
  const auto resumed =
      RunCommand("launch_scripts/run_local.sh --resume " + run);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
}

}  // namespace
}  // namespace hbf
