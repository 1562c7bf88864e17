#include "common/huge_pages.h"

#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>

namespace hbf {
namespace {

std::string HugePageMode() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  std::getline(in, line);
  return line;
}

// Whether [address, address + bytes) lies inside this process's [heap].
bool OnHeap(const void* address, size_t bytes) {
  std::ifstream in("/proc/self/maps");
  std::string line;
  const auto a = reinterpret_cast<uintptr_t>(address);
  while (std::getline(in, line)) {
    if (line.find("[heap]") == std::string::npos) continue;
    uintptr_t start = 0;
    uintptr_t end = 0;
    if (std::sscanf(line.c_str(), "%" SCNxPTR "-%" SCNxPTR, &start, &end) ==
        2) {
      return a >= start && a + bytes <= end;
    }
  }
  return false;
}

TEST(HugePagesTest, LargeAllocationsGoToTheHeapAndItsPagesBecomeHuge) {
  KeepLargeAllocationsOnHeap();
  // 8 MiB, the size of a half-cheetah member's replay observations: above
  // glibc's default threshold (128 KiB), so without the call it would be a
  // mapping of its own.
  constexpr size_t kBytes = size_t{8} << 20;
  std::unique_ptr<char[]> block(new char[kBytes]);
  std::memset(block.get(), 1, kBytes);
  EXPECT_TRUE(OnHeap(block.get(), kBytes));

  const HugePageGrant grant = AdviseHeapHugePages();
  const std::string mode = HugePageMode();
  if (mode.empty() || mode.find("[never]") != std::string::npos) {
    EXPECT_FALSE(grant.granted);
    EXPECT_NE(grant.what.find("not available"), std::string::npos)
        << grant.what;
    return;
  }
  ASSERT_TRUE(grant.granted) << grant.what;
  // "huge pages: X of Y MiB of the heap": an 8 MiB block holds at least
  // three whole aligned 2 MiB pages.
  double huge_mib = 0;
  double heap_mib = 0;
  ASSERT_EQ(std::sscanf(grant.what.c_str(), "huge pages: %lf of %lf MiB",
                        &huge_mib, &heap_mib),
            2)
      << grant.what;
  EXPECT_GE(huge_mib, 6.0) << grant.what;
  EXPECT_LE(huge_mib, heap_mib) << grant.what;
}

}  // namespace
}  // namespace hbf
