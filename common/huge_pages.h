#pragma once

#include <string>

namespace hbf {

// Transparent huge pages for a real-time learner's training memory
// (docs/real-time.md, "Memory").
//
// A learner's training touches all of its networks, their Adam moments and
// targets, and random rows of its replay memory in every update: a few to
// tens of MiB, on 4 KiB pages thousands of page-table entries. Between two
// steps the training threads of 16 learners walk through all of them, and
// each acting thread finds its own translations gone when the step comes,
// which on a virtual machine with shadow page tables costs a trip to the
// hypervisor per page. Backed by 2 MiB pages the same memory is a few
// entries. The kernel does that for memory it is asked to (madvise) when
// transparent huge pages are on ("always" or "madvise" in
// /sys/kernel/mm/transparent_hugepage/enabled).

/// Makes malloc serve every allocation of up to 32 MiB from its heap (the
/// brk one, a single mapping) instead of a mapping of its own, so that
/// AdviseHeapHugePages() reaches them. Call it before the allocations; it
/// holds for the whole process (main thread's arena).
void KeepLargeAllocationsOnHeap();

struct HugePageGrant {
  bool granted = false;
  std::string what;  // e.g. "12.0 of 12.6 MiB of the heap in huge pages"
};

/// Asks the kernel to back the heap with transparent huge pages: what is
/// there now is collapsed into them (MADV_COLLAPSE, Linux 6.1 and later;
/// before, the kernel's khugepaged does it in the background) and what the
/// heap holds later comes in them (MADV_HUGEPAGE). Never throws: where the
/// kernel has no huge pages or refuses, the grant says why.
HugePageGrant AdviseHeapHugePages();

}  // namespace hbf
