// The process memory policy of main() (app/process_memory.hpp), in a process of its own: with
// glibc's allocator and transparent huge pages available, the heap's reserve is one range aligned
// to the huge page size, marked for huge pages, and the arrays the steps make afterwards come from
// it; anywhere else nothing changes and the report says why.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "process_memory.hpp"

namespace {

using mapstation::app::applyProcessMemoryPolicy;
using mapstation::app::ProcessMemoryReport;

bool transparentHugePagesAvailable() {
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  return std::getline(mode, line) && line.find("[never]") == std::string::npos;
}

// The VmFlags of the mapping that holds `addr`, from /proc/self/smaps ("" when none holds it).
std::string vmFlagsAt(std::uintptr_t addr) {
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-' && line.find(':') > line.find(' ')) {
      inside = addr >= lo && addr < hi;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0) return line;
  }
  return {};
}

TEST(ProcessMemory, TheReserveIsOneHugePageAlignedRangeMarkedForHugePagesThatLaterArraysComeFrom) {
  const ProcessMemoryReport r = applyProcessMemoryPolicy();
#if defined(__SANITIZE_ADDRESS__)
  // The sanitizer's allocator takes no glibc options: the policy must leave it alone and say so.
  EXPECT_FALSE(r.thresholds_set);
  EXPECT_EQ(r.reserveBytes(), 0u);
  EXPECT_FALSE(r.note.empty());
  return;
#endif
  ASSERT_TRUE(r.thresholds_set) << r.note;
  if (!transparentHugePagesAvailable()) {
    EXPECT_EQ(r.reserveBytes(), 0u);
    GTEST_SKIP() << "this kernel has no transparent huge pages: " << r.note;
  }
  ASSERT_TRUE(r.note.empty()) << r.note;
  ASSERT_GE(r.reserveBytes(), std::size_t{16} << 20);
  EXPECT_EQ(r.reserve_begin % (std::size_t{2} << 20), 0u);
  EXPECT_EQ(r.reserve_end % (std::size_t{2} << 20), 0u);
  // madvise(MADV_HUGEPAGE) shows as "hg" among the mapping's flags.
  const std::string flags = vmFlagsAt(r.reserve_begin);
  EXPECT_NE(flags.find(" hg"), std::string::npos) << flags;
  // A grid-sized array made now (a few MB, as the planner's are) lies in the reserve, touched.
  std::vector<float> grid(std::size_t{1} << 20, 1.f);
  const auto at = reinterpret_cast<std::uintptr_t>(grid.data());
  EXPECT_GE(at, r.reserve_begin);
  EXPECT_LE(at + grid.size() * sizeof(float), r.reserve_end);
  // Freed and made again, it does not leave the process (the trim threshold is above the reserve).
  grid = {};
  std::vector<float> again(std::size_t{1} << 20, 2.f);
  const auto again_at = reinterpret_cast<std::uintptr_t>(again.data());
  EXPECT_GE(again_at, r.reserve_begin);
  EXPECT_LT(again_at, r.reserve_end);
}

TEST(ProcessMemory, ASecondCallReportsTheFirstAndChangesNothing) {
  const ProcessMemoryReport first = applyProcessMemoryPolicy();
  const ProcessMemoryReport second = applyProcessMemoryPolicy();
  EXPECT_EQ(first.thresholds_set, second.thresholds_set);
  EXPECT_EQ(first.reserve_begin, second.reserve_begin);
  EXPECT_EQ(first.reserve_end, second.reserve_end);
  EXPECT_EQ(first.note, second.note);
}

}  // namespace
