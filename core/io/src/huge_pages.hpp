#pragma once
// A hint to Linux to back a large, not yet touched buffer with 2 MiB pages. Reading a big point
// cloud fills hundreds of megabytes of fresh memory, and faulting that in 4 KiB at a time costs
// (on a virtual machine) about as much as decoding the LAZ stream. Only a hint: contents and
// results are the same with or without it, and elsewhere it does nothing.
#include <cstddef>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace mapstation::io::detail {

constexpr std::size_t kHugePage = std::size_t(2) << 20;
// Buffers smaller than this are not worth the call (and hold at most one whole huge page).
constexpr std::size_t kHugePageWorthIt = 2 * kHugePage;

// Advises the whole huge pages inside [data, data + bytes).
inline void adviseHugePages(const void* data, std::size_t bytes) {
#if defined(MADV_HUGEPAGE)
  if (bytes < kHugePageWorthIt) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = (begin + kHugePage - 1) & ~(kHugePage - 1), last = (begin + bytes) & ~(kHugePage - 1);
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace mapstation::io::detail
