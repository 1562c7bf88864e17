#include "common/huge_pages.h"

#include <malloc.h>
#include <sys/mman.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>

#ifndef MADV_COLLAPSE
#define MADV_COLLAPSE 25  // Linux 6.1 (uapi/asm-generic/mman-common.h)
#endif

namespace hbf {

namespace {

constexpr int kLargestOnHeap = 32 << 20;  // glibc's most for M_MMAP_THRESHOLD

// The setting in /sys/kernel/mm/transparent_hugepage/enabled ("always",
// "madvise", "never"), or "" where the file is absent (no THP in the
// kernel).
std::string HugePageMode() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  if (!std::getline(in, line)) return "";
  const size_t open = line.find('[');
  const size_t close = line.find(']', open);
  if (open == std::string::npos || close == std::string::npos) return "";
  return line.substr(open + 1, close - open - 1);
}

struct HeapMapping {
  uintptr_t start = 0;
  uintptr_t end = 0;
  int64_t rss_kib = 0;
  int64_t huge_kib = 0;
};

// The [heap] mapping of this process and how much of it is resident and in
// huge pages (/proc/self/smaps); start == end when there is none.
HeapMapping FindHeap() {
  std::ifstream in("/proc/self/smaps");
  HeapMapping heap;
  bool in_heap = false;
  std::string line;
  while (std::getline(in, line)) {
    uintptr_t start = 0;
    uintptr_t end = 0;
    // A mapping's first line ("start-end perms offset dev inode path");
    // no attribute line ("Rss:", "AnonHugePages:") reads as two numbers.
    if (std::sscanf(line.c_str(), "%" SCNxPTR "-%" SCNxPTR, &start, &end) ==
        2) {
      if (in_heap) break;
      in_heap =
          line.size() >= 6 && line.compare(line.size() - 6, 6, "[heap]") == 0;
      if (in_heap) {
        heap.start = start;
        heap.end = end;
      }
      continue;
    }
    if (!in_heap) continue;
    long long kib = 0;
    if (std::sscanf(line.c_str(), "Rss: %lld kB", &kib) == 1) {
      heap.rss_kib = kib;
    } else if (std::sscanf(line.c_str(), "AnonHugePages: %lld kB", &kib) == 1) {
      heap.huge_kib = kib;
    }
  }
  return heap;
}

std::string Mib(int64_t kib) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f", static_cast<double>(kib) / 1024);
  return text;
}

}  // namespace

void KeepLargeAllocationsOnHeap() {
  // Fixing the threshold also stops glibc from moving it (its dynamic
  // threshold), so the choice does not depend on what was freed before.
  mallopt(M_MMAP_THRESHOLD, kLargestOnHeap);
}

HugePageGrant AdviseHeapHugePages() {
  HugePageGrant grant;
  const std::string mode = HugePageMode();
  if (mode.empty()) {
    grant.what =
        "huge pages: not available (no "
        "/sys/kernel/mm/transparent_hugepage/enabled)";
    return grant;
  }
  if (mode == "never") {
    grant.what =
        "huge pages: not available (transparent_hugepage/enabled is never)";
    return grant;
  }
  HeapMapping heap = FindHeap();
  if (heap.end <= heap.start) {
    grant.what = "huge pages: not asked (no heap mapping found)";
    return grant;
  }
  void* start = reinterpret_cast<void*>(heap.start);
  const size_t length = heap.end - heap.start;
  if (::madvise(start, length, MADV_HUGEPAGE) != 0) {
    grant.what = std::string("huge pages: refused (madvise: ") +
                 std::strerror(errno) + ")";
    return grant;
  }
  // Best effort: a range the kernel cannot collapse now (EAGAIN, or
  // EINVAL before Linux 6.1) stays for khugepaged.
  const bool collapsed = ::madvise(start, length, MADV_COLLAPSE) == 0;
  heap = FindHeap();
  grant.granted = true;
  grant.what = "huge pages: " + Mib(heap.huge_kib) + " of " +
               Mib(heap.rss_kib) + " MiB of the heap" +
               (collapsed ? "" : " (the rest left to khugepaged)");
  return grant;
}

}  // namespace hbf
