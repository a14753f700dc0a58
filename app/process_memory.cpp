#include "process_memory.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace mapstation::app {
namespace {

// Why: every step works on arrays over the whole grid or cloud (distance fields, labels, search
// state), a few MB each, and a command runs once per process, so nearly all of that memory is
// touched for the first time: one page fault per 4 KiB, about 7 µs each on the benchmark machine
// (a VM). That was a fifth of the CPU time of a whole `mapstation plan` on the benchmark maps
// (issue 21: 38.7 against 31 ms on giraff_sarmis2, 250 against about 215 ms on strands_g4s_y2).
// With the heap's working part in transparent huge pages a fault maps 2 MiB.

#if defined(__GLIBC__)
std::size_t hugePageSize() {
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  // "always [madvise] never": huge pages where madvise asks for them, or everywhere; not "[never]".
  if (!std::getline(mode, line) || line.find("[never]") != std::string::npos) return 0;
  std::ifstream size("/sys/kernel/mm/transparent_hugepage/hpage_pmd_size");
  std::size_t bytes = 0;
  if (!(size >> bytes) || bytes == 0 || (bytes & (bytes - 1)) != 0) return 0;
  return bytes;
}

ProcessMemoryReport apply(const ProcessMemoryPolicy& policy) {
  ProcessMemoryReport r;
  const auto asInt = [](std::size_t v) { return static_cast<int>(std::min<std::size_t>(v, 1u << 30)); };
  r.thresholds_set = mallopt(M_MMAP_THRESHOLD, asInt(policy.mmap_threshold_bytes)) == 1 &&
                     mallopt(M_TRIM_THRESHOLD, asInt(policy.trim_threshold_bytes)) == 1;
  if (!r.thresholds_set) {
    r.note = "the allocator does not take glibc's options (another malloc, a sanitizer's)";
    return r;
  }
  const char* env = std::getenv("MAPSTATION_HUGE_PAGES");
  if (!policy.huge_pages || (env && std::string(env) == "0")) {
    r.note = "huge pages turned off";
    return r;
  }
  const std::size_t huge = hugePageSize();
  if (huge == 0) {
    r.note = "the kernel has no transparent huge pages (or they are off)";
    return r;
  }
  if (policy.heap_reserve_bytes < huge) {
    r.note = "the heap reserve is smaller than one huge page";
    return r;
  }
  // The break moved up to a huge page boundary first (glibc takes a foreign sbrk: its next top
  // chunk starts there, the old top goes to its free lists), so the reserve starts on one.
  auto* const current = static_cast<char*>(sbrk(0));
  if (current == reinterpret_cast<char*>(-1)) {
    r.note = "the heap has no break to grow";
    return r;
  }
  const auto current_addr = reinterpret_cast<std::uintptr_t>(current);
  const std::uintptr_t begin = (current_addr + huge - 1) & ~(huge - 1);
  if (begin > current_addr && sbrk(static_cast<intptr_t>(begin - current_addr)) == reinterpret_cast<void*>(-1)) {
    r.note = "the heap cannot grow";
    return r;
  }
  // A block no free chunk can hold makes glibc grow the heap by it plus the top pad; freed, it is
  // all one free top chunk, kept (the trim threshold is above it).
  const std::size_t ask = mallinfo2().fordblks + (std::size_t{1} << 20);
  if (ask >= policy.mmap_threshold_bytes) {
    r.note = "the heap's free space is already larger than the mmap threshold";
    return r;
  }
  mallopt(M_TOP_PAD, asInt(policy.heap_reserve_bytes));
  void* volatile block = std::malloc(ask);  // volatile: the pair is not optimised away
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0)) & ~(huge - 1);
  std::free(block);
  mallopt(M_TOP_PAD, 128 << 10);  // glibc's default again: later growth in small steps
  if (block == nullptr || end <= begin) {
    r.note = "the heap did not grow at its break";
    return r;
  }
  if (madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE) != 0) {
    r.note = "madvise(MADV_HUGEPAGE) was refused";
    return r;
  }
  r.reserve_begin = begin;
  r.reserve_end = end;
  return r;
}
#else
ProcessMemoryReport apply(const ProcessMemoryPolicy&) {
  ProcessMemoryReport r;
  r.note = "not glibc's allocator";
  return r;
}
#endif

}  // namespace

ProcessMemoryReport applyProcessMemoryPolicy(const ProcessMemoryPolicy& policy) {
  static const ProcessMemoryReport applied = apply(policy);
  return applied;
}

}  // namespace mapstation::app
