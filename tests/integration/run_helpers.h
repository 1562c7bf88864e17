#pragma once

// Helpers for tests that start whole runs: commands, run folders, CSVs.
// These tests run inside their own network namespace (hbf_test NETNS).

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace hbf::testing {

inline std::string SourceDir() { return HBF_SOURCE_DIR; }
inline std::string BinaryDir() { return HBF_BINARY_DIR; }

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

/// Runs `command` with /bin/sh, the build folder as HBF_BUILD_DIR.
inline CommandResult RunCommand(const std::string& command) {
  const std::string full = "cd '" + SourceDir() + "' && HBF_BUILD_DIR='" +
                           BinaryDir() + "' " + command + " 2>&1";
  CommandResult result;
  FILE* pipe = ::popen(full.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) {
    result.output.append(buffer, n);
  }
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  return result;
}

/// A fresh, empty folder for one test.
inline std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/hbf_" + name;
  RunCommand("rm -rf '" + dir + "' && mkdir -p '" + dir + "'");
  return dir;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

/// A CSV file as rows of cells; the first row is the header.
inline std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream stream(line);
    std::string cell;
    while (std::getline(stream, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

/// Column `name` of a CSV read by ReadCsv, as doubles (header skipped).
inline std::vector<double> Column(
    const std::vector<std::vector<std::string>>& rows,
    const std::string& name) {
  std::vector<double> out;
  if (rows.empty()) return out;
  size_t index = rows[0].size();
  for (size_t i = 0; i < rows[0].size(); ++i) {
    if (rows[0][i] == name) index = i;
  }
  EXPECT_LT(index, rows[0].size()) << "no column " << name;
  for (size_t r = 1; r < rows.size(); ++r) {
    if (index < rows[r].size()) out.push_back(std::stod(rows[r][index]));
  }
  return out;
}

/// The end performance of the run in `run_dir`: the mean of the last `n`
/// test returns of its results.csv; NaN (and a failure) with fewer.
inline double MeanOfLastTestReturns(const std::string& run_dir, size_t n = 10) {
  const std::vector<double> returns =
      Column(ReadCsv(run_dir + "/results.csv"), "test_return");
  if (returns.size() < n || n == 0) {
    ADD_FAILURE() << run_dir << "/results.csv has " << returns.size()
                  << " test returns, fewer than " << n;
    return std::nan("");
  }
  double sum = 0;
  for (size_t i = returns.size() - n; i < returns.size(); ++i) {
    sum += returns[i];
  }
  return sum / static_cast<double>(n);
}

}  // namespace hbf::testing
