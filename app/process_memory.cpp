#include "process_memory.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>

#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
#define MAPSTATION_GLIBC_HEAP 1  // mallinfo2 is glibc 2.33 on
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace mapstation::app {
namespace {

// Why: every step works on arrays over the whole grid or cloud (distance fields, labels, search
// state), a few MB each, and a command runs once per process, so nearly all of that memory is
// touched for the first time: one page fault per 4 KiB, about 7 µs each on the benchmark machine
// (a VM). That was a quarter of the plan's CPU time in `mapstation plan` on the benchmark maps
// (issue 21: about 33 against 24 ms on giraff_sarmis2, 229 against 177 ms on strands_g4s_y2).
// With the heap's working part in transparent huge pages a fault maps 2 MiB.

#if defined(MAPSTATION_GLIBC_HEAP)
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
    r.note = "the allocator refused glibc's thresholds (another malloc, a sanitizer's, or limits of this glibc)";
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
  // Blocks of whole huge pages that no free chunk can hold: glibc takes them from a new top chunk.
  const std::size_t pages = (mallinfo2().fordblks + (std::size_t{1} << 20) + 2 * sizeof(std::size_t) + huge - 1) / huge;
  const std::size_t block_bytes = pages * huge - 2 * sizeof(std::size_t);  // a chunk of exactly `pages` huge pages
  if ((pages + 1) * huge + huge > policy.heap_reserve_bytes || (pages + 1) * huge >= policy.mmap_threshold_bytes) {
    r.note = "the heap's free space is too large for the reserve";
    return r;
  }
  // The break moved up to the next huge page boundary first (glibc takes a foreign sbrk: its next
  // top chunk starts there, the old top goes to its free lists), so the reserve starts on one.
  auto* const current = static_cast<char*>(sbrk(0));
  if (current == reinterpret_cast<char*>(-1)) {
    r.note = "the heap has no break to grow";
    return r;
  }
  const auto current_addr = reinterpret_cast<std::uintptr_t>(current);
  const std::uintptr_t begin = (current_addr + huge) & ~(huge - 1);  // strictly above: always a foreign sbrk
  if (sbrk(static_cast<intptr_t>(begin - current_addr)) == reinterpret_cast<void*>(-1)) {
    r.note = "the heap cannot grow";
    return r;
  }
  // The block grows the heap by itself plus the top pad; freed, it is all one free top chunk from
  // `begin`, kept (the trim threshold is above it).
  mallopt(M_TOP_PAD, asInt(policy.heap_reserve_bytes));
  void* volatile block = std::malloc(block_bytes);  // volatile: the pair is not optimised away
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0)) & ~(huge - 1);
  const bool from_break = reinterpret_cast<std::uintptr_t>(block) == begin + 2 * sizeof(std::size_t);
  std::free(block);
  mallopt(M_TOP_PAD, 128 << 10);  // glibc's default again: later growth in small steps
  if (!from_break || end <= begin + (pages + 2) * huge) {
    r.note = "the heap did not grow at its break";
    return r;
  }
  if (madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE) != 0) {
    r.note = "madvise(MADV_HUGEPAGE) was refused";
    return r;
  }
  // glibc wrote chunk headers at `begin` and `pages` huge pages on before the madvise, and a huge
  // page is only made for 2 MiB not touched yet: those pages would stay in 4 KiB pages. A block
  // held for the life of the process covers them (address space only: two pages of it touched),
  // so the heap's working part starts on the next huge page.
  static void* held = nullptr;
  held = std::malloc((pages + 1) * huge - 2 * sizeof(std::size_t));
  if (reinterpret_cast<std::uintptr_t>(held) != begin + 2 * sizeof(std::size_t)) {
    r.note = "the heap's first huge pages could not be set aside";
    return r;
  }
  r.reserve_begin = begin + (pages + 1) * huge;
  r.reserve_end = end;
  return r;
}
#else
ProcessMemoryReport apply(const ProcessMemoryPolicy&) {
  ProcessMemoryReport r;
  r.note = "not glibc's allocator (2.33 or later)";
  return r;
}
#endif

}  // namespace

ProcessMemoryReport applyProcessMemoryPolicy(const ProcessMemoryPolicy& policy) {
  static const ProcessMemoryReport applied = apply(policy);
  return applied;
}

}  // namespace mapstation::app
