#pragma once
/// Large weight matrices that are cheap to fill the first time.
///
/// Touching fresh memory costs one page fault per 4 KB page, which for a large binding adds up to
/// seconds. Asking the kernel for transparent huge pages (2 MB) before the first touch cuts that by
/// orders of magnitude, as long as the host still backs the memory; memory a virtual machine has handed
/// back to its host costs the host's own faults at first touch, which no page size avoids (the README
/// and cagelab-bench give the figures).
/// Eigen allocates such large blocks with malloc, not initialised, so the 2 MB-aligned interior of a
/// block can be advised before anything is written to it (advising pages already in use is harmless).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace cagelab {

/// Asks for transparent huge pages on the 2 MB-aligned part of [data, data + bytes). Harmless (and a
/// no-op) on small blocks, on other systems, or when the kernel refuses. Call before the first write.
inline void advise_huge_pages(void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t huge = std::uintptr_t(2) << 20;
  if (data == nullptr || bytes < 2 * huge) return;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + huge - 1) & ~(huge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(huge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

/// Resizes M to rows×cols without initialising it, and advises huge pages for its storage.
template <class Derived>
void resize_uninitialized_huge(Eigen::PlainObjectBase<Derived>& M, Eigen::Index rows, Eigen::Index cols) {
  M.resize(rows, cols);
  advise_huge_pages(M.data(), static_cast<std::size_t>(M.size()) * sizeof(typename Derived::Scalar));
}

}  // namespace cagelab
