// A run whose disk fills up: the run folder, or only its checkpoints, on a
// small tmpfs mounted in a mount namespace of the run's own (the test runs
// as root). Every write error ends its process with exit code 1 and a
// message naming the file and the errno; nothing aborts; every CSV is made
// of whole rows; the status and the launch script say why; a checkpoint
// that cannot be written is a failure of its member.
#include <dirent.h>

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/reliability/reliability_helpers.h"

namespace hbf {
namespace {

using namespace hbf::testing;  // NOLINT(build/namespaces)

// Runs run_local.sh with `flags` inside `unshare -m`, after mounting a tmpfs
// of `size` on `mount_point`; then copies `run` (which may lie on that
// tmpfs, gone with the namespace) to `copy`. Returns the script's exit code.
int RunWithSmallDisk(const std::string& dir, const std::string& mount_point,
                     const std::string& size, const std::string& flags,
                     const std::string& run, const std::string& copy,
                     std::string* output) {
  RunCommand("mkdir -p '" + mount_point + "'");
  Background script("unshare -m sh -c 'mount -t tmpfs -o size=" + size +
                        " tmpfs " + mount_point + " || exit 99; " +
                        LaunchLocal() + flags + " --run.out " + run +
                        "; rc=$?; echo script exit code $rc; cp -a " + run +
                        " " + copy + "; exit $rc'",
                    dir + "/script.txt");
  const int code = script.Wait(100);
  *output = script.Output();
  return code;
}

std::vector<std::string> FilesIn(const std::string& dir,
                                 const std::string& suffix) {
  std::vector<std::string> names;
  if (DIR* d = opendir(dir.c_str())) {
    while (const dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      if (name.size() >= suffix.size() &&
          name.compare(name.size() - suffix.size(), suffix.size(), suffix) ==
              0) {
        names.push_back(dir + "/" + name);
      }
    }
    closedir(d);
  }
  return names;
}

// A CSV a reader can trust: empty (its header could not be written), or a
// header and rows of as many cells, ending with a newline.
void ExpectWholeRows(const std::string& path) {
  if (ReadText(path).empty()) return;
  ExpectWellFormedCsv(path);
}

// No process aborted (LCM's "lcm_ringbuf_dealloc: Assertion ... failed",
// exit code 134) or crashed.
void ExpectNoAbort(const std::string& output, const std::string& logs) {
  EXPECT_FALSE(Contains(output, "Assertion")) << output;
  EXPECT_FALSE(Contains(output, "code 134")) << output;
  EXPECT_FALSE(Contains(output, "terminate called")) << output;
  for (const std::string& log : FilesIn(logs, ".log")) {
    const std::string text = ReadText(log);
    EXPECT_FALSE(Contains(text, "Assertion")) << log << ":\n" << text;
    EXPECT_FALSE(Contains(text, "terminate called")) << log << ":\n" << text;
  }
}

TEST(FullDiskTest, FullRunFolderFailsTheRunWithWholeRowsAndSaysWhy) {
  const std::string dir = FreshDir("full_disk");
  const std::string small = dir + "/small";
  const std::string copy = dir + "/copy";
  std::string output;
  const int code = RunWithSmallDisk(
      dir, small, "150k",
      SmallRun(4, 100000, 7871, 7871) + " --run.peer_timeout_s 2",
      small + "/run", copy, &output);
  ASSERT_NE(code, Background::kRunning) << output;
  EXPECT_EQ(code, 1) << output;
  ExpectNoAbort(output, copy + "/logs");
  // The failing file and the errno are named where the user looks.
  EXPECT_TRUE(Contains(output, "cannot write '" + small + "/run/")) << output;
  EXPECT_TRUE(Contains(output, "No space left on device")) << output;
  // The status says why, and no temporary file is left beside it.
  const std::string status = ReadText(copy + "/status");
  EXPECT_EQ(status.rfind("failed: ", 0), 0u) << status;
  EXPECT_TRUE(Contains(status, "No space left on device") ||
              Contains(status, "arbiter lost"))
      << status;
  EXPECT_TRUE(FilesIn(copy, ".tmp").empty());
  for (const std::string& name : FilesIn(copy, "")) {
    EXPECT_FALSE(Contains(name, "status.tmp")) << name;
  }
  // Whole rows only, in every CSV.
  const std::vector<std::string> csvs = FilesIn(copy, ".csv");
  EXPECT_GE(csvs.size(), 8u) << output;
  for (const std::string& csv : csvs) ExpectWholeRows(csv);
}

TEST(FullDiskTest, CheckpointsThatCannotBeWrittenFailTheirMembers) {
  // The CSVs fit, the checkpoints do not: a 32-32 member's checkpoint is
  // about 40 KB (40085 bytes), its folder a tmpfs of 16 KB.
  const std::string dir = FreshDir("full_checkpoints");
  const std::string run = dir + "/run";
  std::string output;
  const int code = RunWithSmallDisk(dir, run + "/checkpoints", "16k",
                                    SmallRun(4, 400, 7872, 7872), run,
                                    dir + "/copy", &output);
  ASSERT_NE(code, Background::kRunning) << output;
  // The run itself completed, but no member's agent was saved: not 0.
  EXPECT_EQ(code, 4) << output;
  ExpectNoAbort(output, run + "/logs");
  // Which member, which file, why: on stderr, in the summary and in the
  // status, as what it was: every member took part to the end, and its
  // final checkpoint could not be written (never "the run completed
  // without member(s) ...", whichever ended first, the learner or hbf-sim).
  const std::string summary = ReadText(run + "/summary.txt");
  const std::string status = ReadText(run + "/status");
  EXPECT_EQ(status.rfind("completed, but member ", 0), 0u) << status;
  EXPECT_FALSE(Contains(output, "completed without member")) << output;
  for (int m = 0; m < 4; ++m) {
    char ckpt[64];
    std::snprintf(ckpt, sizeof(ckpt), "/checkpoints/member_%02d.ckpt", m);
    const std::string cause =
        "cannot write '" + run + ckpt + "': No space left on device";
    const std::string why =
        "[learner " + std::to_string(m) +
        "] failed: final checkpoint could not be written: " + cause;
    EXPECT_TRUE(Contains(output, why)) << why << "\n" << output;
    const std::string incident =
        "member " + std::to_string(m) +
        "'s final checkpoint could not be written: " + cause;
    EXPECT_TRUE(
        Contains(summary, "[run_local.sh] the run completed, but " + incident))
        << incident << "\n"
        << summary;
    EXPECT_TRUE(Contains(status, incident)) << incident << "\n" << status;
  }
  EXPECT_EQ(std::count(status.begin(), status.end(), '\n'), 1) << status;
  for (const std::string& csv : FilesIn(run, ".csv")) ExpectWholeRows(csv);
}

}  // namespace
}  // namespace hbf
