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

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MAPSTATION_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define MAPSTATION_TEST_ASAN 1
#endif

// The kernel's transparent huge page size, 0 when they are off (or absent).
std::size_t hugePageBytes() {
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  if (!std::getline(mode, line) || line.find("[never]") != std::string::npos) return 0;
  std::ifstream size("/sys/kernel/mm/transparent_hugepage/hpage_pmd_size");
  std::size_t bytes = 0;
  return size >> bytes ? bytes : 0;
}

// A field of the mapping that holds `addr`, from /proc/self/smaps ("" when none holds it).
std::string smapsField(std::uintptr_t addr, const std::string& field) {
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
    if (inside && line.rfind(field + ":", 0) == 0) return line;
  }
  return {};
}

// The kernel's count of huge page faults it could not serve (memory too fragmented).
long thpFaultFallbacks() {
  std::ifstream vmstat("/proc/vmstat");
  std::string name;
  long value = 0;
  while (vmstat >> name >> value)
    if (name == "thp_fault_fallback") return value;
  return -1;
}

TEST(ProcessMemory, TheReserveIsOneHugePageAlignedRangeMarkedForHugePagesThatLaterArraysComeFrom) {
  const long fallbacks_before = thpFaultFallbacks();
  const ProcessMemoryReport r = applyProcessMemoryPolicy();
#if defined(MAPSTATION_TEST_ASAN)
  // The sanitizer's allocator takes no glibc options: the policy must leave it alone and say so.
  EXPECT_FALSE(r.thresholds_set);
  EXPECT_EQ(r.reserveBytes(), 0u);
  EXPECT_FALSE(r.note.empty());
  return;
#endif
  ASSERT_TRUE(r.thresholds_set) << r.note;
  const char* env = std::getenv("MAPSTATION_HUGE_PAGES");
  const std::size_t huge = hugePageBytes();
  if (huge == 0 || (env && std::string(env) == "0")) {
    EXPECT_EQ(r.reserveBytes(), 0u);
    EXPECT_FALSE(r.note.empty());
    GTEST_SKIP() << "no transparent huge pages here (or MAPSTATION_HUGE_PAGES=0): " << r.note;
  }
  ASSERT_TRUE(r.note.empty()) << r.note;
  ASSERT_GE(r.reserveBytes(), std::size_t{16} << 20);
  EXPECT_EQ(r.reserve_begin % huge, 0u);
  EXPECT_EQ(r.reserve_end % huge, 0u);
  // madvise(MADV_HUGEPAGE) shows as "hg" among the mapping's flags.
  const std::string flags = smapsField(r.reserve_begin, "VmFlags");
  EXPECT_NE(flags.find(" hg"), std::string::npos) << flags;
  // A grid-sized array made now (a few MB, as the planner's are) lies in the reserve, and once
  // touched it is in huge pages (unless the kernel had none to give: it counts that).
  std::vector<float> grid(std::size_t{1} << 20, 1.f);
  const auto at = reinterpret_cast<std::uintptr_t>(grid.data());
  EXPECT_GE(at, r.reserve_begin);
  EXPECT_LE(at + grid.size() * sizeof(float), r.reserve_end);
  const std::string huge_kb = smapsField(at, "AnonHugePages");
  std::istringstream kb(huge_kb.substr(huge_kb.find(':') + 1));
  std::size_t anon_huge_kb = 0;
  kb >> anon_huge_kb;
  if (thpFaultFallbacks() == fallbacks_before) {
    EXPECT_GE(anon_huge_kb * 1024, huge) << huge_kb;
  }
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
