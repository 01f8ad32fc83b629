#include "app/state/memory_policy.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace cagelab::app {

void keep_freed_memory_for_reuse() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_MAX, 0);  // large blocks from the heap, where freed ones stay mapped
  mallopt(M_TRIM_THRESHOLD, -1);          // and are never given back by trimming the heap
#endif
}

void release_freed_memory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

}  // namespace cagelab::app
