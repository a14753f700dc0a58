#pragma once
// Where a mapstation command takes its working memory from: set once, before the command runs
// (not for the GUI, a long-lived process whose freed memory should go back to the system).
#include <cstddef>
#include <cstdint>
#include <string>

namespace mapstation::app {

struct ProcessMemoryPolicy {
  // The heap is grown by this much up front, in one piece aligned to the huge page size and
  // marked for transparent huge pages (madvise): the steps' arrays over the whole grid or cloud
  // are first touched in it at one page fault per 2 MiB instead of one per 4 KiB.
  std::size_t heap_reserve_bytes = std::size_t{32} << 20;
  // Blocks up to this size come from the heap, not from a fresh mapping each time.
  std::size_t mmap_threshold_bytes = std::size_t{32} << 20;
  // Free memory at the heap's top up to this size stays in the process (above the reserve, so the
  // reserve is not handed back by the first free()).
  std::size_t trim_threshold_bytes = std::size_t{128} << 20;
  bool huge_pages = true;
};

struct ProcessMemoryReport {
  bool thresholds_set = false;      // the allocator took the mmap and trim thresholds
  std::uintptr_t reserve_begin = 0;  // the huge-page range of the heap, [begin, end)
  std::uintptr_t reserve_end = 0;
  std::string note;                 // why there is no huge-page range (empty when there is one)
  std::size_t reserveBytes() const { return reserve_end - reserve_begin; }
};

// Applies the policy to glibc's allocator (2.33 or later). There is no huge-page range (a note
// says why) under another allocator (a sanitizer's refuses the thresholds; a preloaded one leaves
// glibc's heap unused), when the kernel has no transparent huge pages, when the heap cannot grow,
// or when MAPSTATION_HUGE_PAGES=0 is in the environment. Call it before any other thread starts
// (it moves the heap's break). A second call only reports the first one's result, whatever policy
// it is given.
ProcessMemoryReport applyProcessMemoryPolicy(const ProcessMemoryPolicy& policy = {});

}  // namespace mapstation::app
