#include "common/memory_monitor.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "common/number_parse.h"

namespace hbf {

namespace {

// The first line of `path`, "" where it cannot be read.
std::string FirstLine(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

// A non-negative count in the first line of `path`, -1 where there is none.
int64_t ReadCount(const std::string& path) {
  const Parsed<int64_t> parsed =
      ParseInt64(FirstLine(path), IntRange{0, INT64_MAX});
  return parsed.ok() ? parsed.value : -1;
}

// The run count (the third field) of a schedstat file open at `fd`, -1
// where it cannot be read.
int64_t ReadRuns(int fd) {
  char text[128];
  const ssize_t n = pread(fd, text, sizeof(text) - 1, 0);
  if (n <= 0) return -1;
  text[n] = '\0';
  unsigned long long run_ns = 0, wait_ns = 0, runs = 0;
  if (std::sscanf(text, "%llu %llu %llu", &run_ns, &wait_ns, &runs) != 3) {
    return -1;
  }
  return static_cast<int64_t>(runs);
}

}  // namespace

std::string MemoryMonitors::Describe() const {
  if (running == 0) return "";
  std::string sampling;
  if (shortest_sample_us > 0) {
    char text[64];
    std::snprintf(text, sizeof(text), ", sampling every %g ms",
                  shortest_sample_us * 1e-3);
    sampling = text;
  }
  return "this machine runs a DAMON memory monitor (" +
         std::to_string(running) + (running == 1 ? " kdamond" : " kdamonds") +
         sampling +
         "): the first step after each of its samples is slower "
         "(docs/real-time.md, \"The machine's memory monitor\")";
}

std::string DamonAdminDir() {
  const char* dir = std::getenv("HBF_DAMON_ADMIN");
  return dir != nullptr && *dir != '\0' ? dir : "/sys/kernel/mm/damon/admin";
}

MemoryMonitors FindMemoryMonitors(const std::string& damon_admin) {
  MemoryMonitors found;
  const std::string kdamonds = damon_admin + "/kdamonds";
  const int64_t count = ReadCount(kdamonds + "/nr_kdamonds");
  for (int64_t k = 0; k < count; ++k) {
    const std::string kdamond = kdamonds + "/" + std::to_string(k);
    if (FirstLine(kdamond + "/state") != "on") continue;
    found.running++;
    const int64_t pid = ReadCount(kdamond + "/pid");
    if (pid > 0) found.pids.push_back(pid);
    const int64_t contexts = ReadCount(kdamond + "/contexts/nr_contexts");
    for (int64_t c = 0; c < contexts; ++c) {
      const int64_t sample_us =
          ReadCount(kdamond + "/contexts/" + std::to_string(c) +
                    "/monitoring_attrs/intervals/sample_us");
      if (sample_us <= 0) continue;
      found.shortest_sample_us =
          found.shortest_sample_us == 0
              ? sample_us
              : std::min(found.shortest_sample_us, sample_us);
    }
  }
  return found;
}

MemoryMonitorWatch::MemoryMonitorWatch(const std::vector<int64_t>& pids,
                                       const std::string& proc) {
  for (const int64_t pid : pids) {
    const std::string path = proc + "/" + std::to_string(pid) + "/schedstat";
    const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) continue;
    const int64_t runs = ReadRuns(fd);
    if (runs < 0) {
      close(fd);
      continue;
    }
    files_.push_back({fd, runs});
  }
}

MemoryMonitorWatch::~MemoryMonitorWatch() {
  for (const Watched& w : files_) close(w.fd);
}

bool MemoryMonitorWatch::RanSinceLastAsked() {
  bool ran = false;
  for (Watched& w : files_) {
    const int64_t runs = ReadRuns(w.fd);
    if (runs >= 0 && runs != w.runs) {
      ran = true;
      w.runs = runs;
    }
  }
  return ran;
}

}  // namespace hbf
