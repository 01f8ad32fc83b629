#pragma once
/// How the process allocates the large weight matrices.
///
/// glibc maps every block above 32 MB with mmap and unmaps it when it is freed, so each new binding of
/// a large character page-faults and zeroes all its weight storage again (about 5–10% of a bind of
/// 200k vertices). The viewer and the benchmark ask glibc instead to take large blocks from the heap and
/// to keep freed memory there, so that a re-bind, a switch of coordinates or a second cage reuses the
/// pages of the binding it replaces. The price: the process keeps the memory of its largest moment
/// until it exits (or release_freed_memory is called).

namespace cagelab::app {

/// Call once at start-up, before other threads run. A no-op where the C library is not glibc.
void keep_freed_memory_for_reuse();

/// Gives the freed memory kept so far back to the system (the next allocations start on fresh pages,
/// as in a new process).
void release_freed_memory();

}  // namespace cagelab::app
