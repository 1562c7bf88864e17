#pragma once

// Helpers for the reliability tests: processes in the background, waiting
// for files, test "hosts" (network namespaces joined by a bridge), nftables
// loss rules, small run configurations. Every test runs inside its own
// private network namespace (hbf_test NETNS), as root.

#include <dirent.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/integration/run_helpers.h"

namespace hbf::testing {

/// Seconds on a monotonic clock.
inline double NowSeconds() {
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Polls `condition` every 50 ms for at most `timeout_s`; true when it held.
inline bool WaitFor(const std::function<bool()>& condition, double timeout_s) {
  const double until = NowSeconds() + timeout_s;
  while (NowSeconds() < until) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return condition();
}

inline bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// A shell command run in the background in a process group of its own,
/// from the source folder with HBF_BUILD_DIR set; stdout and stderr go to
/// `log`. The destructor kills the group if it is still running.
class Background {
 public:
  Background(const std::string& command, const std::string& log) : log_(log) {
    const std::string full = "cd '" + SourceDir() + "' && HBF_BUILD_DIR='" +
                             BinaryDir() + "' exec " + command + " > '" + log +
                             "' 2>&1";
    pid_ = fork();
    if (pid_ == 0) {
      setpgid(0, 0);
      execl("/bin/sh", "sh", "-c", full.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    if (pid_ > 0) setpgid(pid_, pid_);
  }
  ~Background() {
    if (pid_ > 0 && code_ == kRunning) {
      kill(-pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;

  /// Waits at most `timeout_s`; returns the exit code (128 + signal when
  /// killed), or kRunning on a timeout (the group is then killed).
  int Wait(double timeout_s) {
    if (code_ != kRunning) return code_;
    const double until = NowSeconds() + timeout_s;
    while (true) {
      int status = 0;
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        code_ =
            WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return code_;
      }
      if (NowSeconds() >= until) {
        kill(-pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
        code_ = kTimedOut;
        return kRunning;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

  /// True while the command runs (never waits, never kills).
  bool Running() {
    if (code_ != kRunning) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) != pid_) return true;
    code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return false;
  }

  std::string Output() const { return ReadText(log_); }
  pid_t pid() const { return pid_; }
  static constexpr int kRunning = -1;
  static constexpr int kTimedOut = -2;

 private:
  std::string log_;
  pid_t pid_ = -1;
  int code_ = kRunning;
};

/// The network namespace of process `pid` ("self" for this one), as
/// readlink shows it ("net:[4026532288]"); "" when unreadable.
inline std::string NetworkNamespace(const std::string& pid) {
  char target[64] = {};
  const ssize_t n = readlink(("/proc/" + pid + "/ns/net").c_str(), target,
                             sizeof(target) - 1);
  return n > 0 ? std::string(target, static_cast<size_t>(n)) : "";
}

/// The pids of the processes whose command line contains every one of
/// `parts` (e.g. one learner of one run), in this test's own network
/// namespace only (or that of process `namespace_of`, e.g. a test host's
/// script): /proc shows every process of the machine, and a signal must
/// never reach another test's run (or anyone else's) whose run id happens
/// to contain the same digits.
inline std::vector<pid_t> FindProcesses(
    const std::vector<std::string>& parts,
    const std::string& namespace_of = "self") {
  std::vector<pid_t> found;
  const std::string own_namespace = NetworkNamespace(namespace_of);
  DIR* proc = opendir("/proc");
  if (proc == nullptr) return found;
  while (dirent* entry = readdir(proc)) {
    const std::string name = entry->d_name;
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    if (own_namespace.empty() || NetworkNamespace(name) != own_namespace) {
      continue;
    }
    std::string cmdline = ReadText("/proc/" + name + "/cmdline");
    for (char& c : cmdline) {
      if (c == '\0') c = ' ';
    }
    bool all = !cmdline.empty();
    for (const std::string& p : parts) all = all && Contains(cmdline, p);
    if (all) found.push_back(static_cast<pid_t>(std::stol(name)));
  }
  closedir(proc);
  return found;
}

/// A small pendulum run of `members` identical 32-32 members on `port`
/// with run id `run_id`: flags for run_local.sh after the config file.
inline std::string SmallRun(int members, int steps, int port, long run_id) {
  return "configs/pendulum/pendulum.ini --port " + std::to_string(port) +
         " --run.run_id " + std::to_string(run_id) + " --run.members " +
         std::to_string(members) + " --run.steps " + std::to_string(steps) +
         " --run.test_interval 2 --ddpg.layer1 32 --ddpg.layer2 32 "
         "--ddpg.observation_steps 200 --run.record_actions true";
}

inline std::string LaunchLocal() { return "launch_scripts/run_local.sh "; }
inline std::string Bin(const std::string& path) {
  return "'" + BinaryDir() + "/" + path + "'";
}

/// The value of `key` in a "key value" lines file (arbiter_summary.txt).
inline double SummaryValue(const std::string& path, const std::string& key) {
  const std::string text = ReadText(path);
  const std::regex line("(^|\n)" + key + " ([-0-9.e+]+)");
  std::smatch m;
  if (!std::regex_search(text, m, line)) {
    ADD_FAILURE() << "no " << key << " in " << path << ":\n" << text;
    return NAN;
  }
  return std::stod(m[2].str());
}

/// The integer after `label` in `text` (e.g. "member-steps missing 12").
inline long NumberAfter(const std::string& text, const std::string& label) {
  const size_t pos = text.find(label);
  if (pos == std::string::npos) {
    ADD_FAILURE() << "no '" << label << "' in:\n" << text;
    return -1;
  }
  return std::stol(text.substr(pos + label.size()));
}

/// Every row of a CSV file has as many cells as its header and the file
/// ends with a newline: nothing written was cut off.
inline void ExpectWellFormedCsv(const std::string& path, size_t min_rows = 1) {
  const std::string text = ReadText(path);
  ASSERT_FALSE(text.empty()) << path;
  EXPECT_EQ(text.back(), '\n') << path;
  const auto rows = ReadCsv(path);
  ASSERT_GE(rows.size(), min_rows) << path;
  for (size_t r = 1; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r].size(), rows[0].size()) << path << " row " << r;
  }
}

/// Test "hosts": network namespaces h1..hN, each with a veth pair to a
/// bridge in one more namespace, addresses 10.231.<subnet>.(10+i)/24 and a
/// multicast route on the veth. Names hold the test process's pid, so
/// parallel tests never collide; the destructor deletes them, and the
/// constructor deletes those left by test processes that no longer run.
class TestHosts {
 public:
  TestHosts(int hosts, int subnet) {
    RemoveStale();
    prefix_ = "hbfr" + std::to_string(getpid()) + "_";
    bridge_ = prefix_ + "br";
    Ip("netns add " + bridge_);
    IpIn(bridge_, "link add br0 type bridge");
    IpIn(bridge_, "link set br0 up");
    for (int i = 1; i <= hosts; ++i) {
      const std::string host = prefix_ + "h" + std::to_string(i);
      const std::string veth = "v" + std::to_string(i);
      Ip("netns add " + host);
      names_.push_back(host);
      IpIn(host, "link add " + veth + " type veth peer name p" +
                     std::to_string(i) + " netns " + bridge_);
      IpIn(bridge_, "link set p" + std::to_string(i) + " master br0");
      IpIn(bridge_, "link set p" + std::to_string(i) + " up");
      IpIn(host, "addr add 10.231." + std::to_string(subnet) + "." +
                     std::to_string(10 + i) + "/24 dev " + veth);
      IpIn(host, "link set " + veth + " up");
      IpIn(host, "link set lo up");
      IpIn(host, "route add 224.0.0.0/4 dev " + veth);
    }
  }
  ~TestHosts() {
    for (const std::string& n : names_) RunCommand("ip netns del " + n);
    RunCommand("ip netns del " + bridge_);
  }
  TestHosts(const TestHosts&) = delete;
  TestHosts& operator=(const TestHosts&) = delete;

  /// `command` run inside host `i` (1-based).
  std::string In(int i, const std::string& command) const {
    return Exec(names_.at(static_cast<size_t>(i - 1))) + command;
  }
  const std::string& Name(int i) const {
    return names_.at(static_cast<size_t>(i - 1));
  }
  bool ok() const { return ok_; }

  /// The prefix that runs a command in namespace `name`. nsenter rather
  /// than `ip netns exec` / `ip -n`: those remount / and /sys, which fails
  /// where / is not a mount point (a chroot).
  static std::string Exec(const std::string& name) {
    return "nsenter --net=/run/netns/" + name + " ";
  }

 private:
  void IpIn(const std::string& name, const std::string& args) {
    const auto r = RunCommand(Exec(name) + "ip " + args);
    if (r.exit_code != 0) {
      ok_ = false;
      ADD_FAILURE() << name << ": ip " << args << ": " << r.output;
    }
  }
  void Ip(const std::string& args) {
    const auto r = RunCommand("ip " + args);
    if (r.exit_code != 0) {
      ok_ = false;
      ADD_FAILURE() << "ip " << args << ": " << r.output;
    }
  }
  static void RemoveStale() {
    const auto list = RunCommand("ip netns list");
    const std::regex name("hbfr([0-9]+)_[a-z0-9]+");
    for (auto it =
             std::sregex_iterator(list.output.begin(), list.output.end(), name);
         it != std::sregex_iterator(); ++it) {
      const pid_t owner = static_cast<pid_t>(std::stol((*it)[1].str()));
      if (owner != getpid() && kill(owner, 0) != 0) {
        RunCommand("ip netns del " + (*it)[0].str());
      }
    }
  }

  std::string prefix_, bridge_;
  std::vector<std::string> names_;
  bool ok_ = true;
};

/// nftables is a declared dependency (launch_scripts/setup.sh): a missing
/// `nft` fails the test, it does not skip it.
inline void RequireNft() {
  const auto r = RunCommand("command -v nft");
  ASSERT_EQ(r.exit_code, 0)
      << "nft (Debian package nftables) is missing: install it with "
         "launch_scripts/setup.sh; the packet-loss tests need it";
}

/// Drops about 1 in `one_in` UDP datagrams to `port` arriving in the
/// current network namespace (or in `host_prefix`, a TestHosts::Exec(X)).
inline void DropUdp(int port, int one_in, const std::string& host_prefix = "") {
  const std::string nft = host_prefix + "nft ";
  ASSERT_EQ(RunCommand(nft + "add table inet hbfloss").exit_code, 0);
  ASSERT_EQ(
      RunCommand(nft + "add chain inet hbfloss in '{ type filter hook input "
                       "priority 0; }'")
          .exit_code,
      0);
  const auto r = RunCommand(nft + "add rule inet hbfloss in udp dport " +
                            std::to_string(port) + " numgen random mod " +
                            std::to_string(one_in) + " 0 counter drop");
  ASSERT_EQ(r.exit_code, 0) << r.output;
}

/// Packets dropped so far by DropUdp's rule.
inline long DroppedPackets(const std::string& host_prefix = "") {
  const auto r = RunCommand(host_prefix + "nft list chain inet hbfloss in");
  const std::regex packets("counter packets ([0-9]+)");
  std::smatch m;
  if (!std::regex_search(r.output, m, packets)) return -1;
  return std::stol(m[1].str());
}

}  // namespace hbf::testing
