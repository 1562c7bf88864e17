#pragma once

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

// For the tests labelled timing (tests/CMakeLists.txt): a failed one says
// how busy the machine was when it failed, so that a failure on a loaded
// machine is not read as a defect of hbf. Include this header once in the
// test's file; it registers itself with gtest.

namespace hbf::testing {

/// The machine's load now: the load averages against the CPUs, and the
/// kernel's CPU pressure (the share of time some task waited for a CPU),
/// e.g. "load average 5.1 (1 min) on 2 CPUs; CPU pressure 61 % (some, last
/// 60 s)". The test's own processes count in both.
inline std::string MachineLoad() {
  std::string text;
  double one = 0;
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &one) == 1) {
      char line[96];
      std::snprintf(line, sizeof(line), "load average %.2f (1 min) on %ld CPUs",
                    one, ::sysconf(_SC_NPROCESSORS_ONLN));
      text = line;
    }
    std::fclose(f);
  }
  std::ifstream pressure("/proc/pressure/cpu");
  std::string word;
  while (pressure >> word) {
    if (word.rfind("avg60=", 0) == 0) {
      text += (text.empty() ? "" : "; ") + std::string("CPU pressure ") +
              word.substr(6) + " % (some, last 60 s)";
      break;
    }
  }
  return text.empty() ? "the machine's load is not known" : text;
}

/// Prints MachineLoad() after each failed test.
class BusyMachineNote : public ::testing::EmptyTestEventListener {
 public:
  void OnTestEnd(const ::testing::TestInfo& info) override {
    if (info.result() == nullptr || !info.result()->Failed()) return;
    std::printf(
        "%s.%s failed, a test that needs the machine to itself; the "
        "machine then: %s. A load well above the CPUs, or a high pressure, "
        "means other work shared the machine.\n",
        info.test_suite_name(), info.name(), MachineLoad().c_str());
  }
};

inline const bool kBusyMachineNoteRegistered = [] {
  ::testing::UnitTest::GetInstance()->listeners().Append(new BusyMachineNote);
  return true;
}();

}  // namespace hbf::testing
