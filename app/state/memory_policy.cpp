#include "app/state/memory_policy.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "cagelab/binding_layout.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace cagelab::app {

void keep_freed_memory_for_reuse() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_MAX, 0);         // large blocks from the heap, where freed ones stay mapped
  mallopt(M_TRIM_THRESHOLD, -1);  // and are never given back by trimming the heap
#endif
}

void release_freed_memory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

long long available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  long long kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024;
  return -1;
}

double binding_bytes(CoordKind kind, long vertices, long cage_vertices, long cage_faces, double copies) {
  Mesh counts;  // the layouts depend on the counts only (binding_layout.h), quads aside
  counts.V = Eigen::MatrixXd::Zero(cage_vertices, 3);
  counts.F = Eigen::MatrixXi::Zero(cage_faces, 3);
  const double columns = double(vertex_columns(kind, counts) + face_columns(kind, counts));
  return copies * double(vertices) * columns * sizeof(double);
}

namespace {

std::string gigabytes(double bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f GB", bytes / 1e9);
  return b;
}

}  // namespace

std::string binding_memory_problem(CoordKind kind, long vertices, long cage_vertices, long cage_faces, double copies) {
  const long long free_bytes = available_memory_bytes();
  const double need = binding_bytes(kind, vertices, cage_vertices, cage_faces, copies);
  if (free_bytes < 0 || need <= double(free_bytes)) return {};
  std::ostringstream o;
  o << coord_kind_label(kind) << " coordinates of " << vertices << " vertices in a cage of " << cage_vertices
    << " vertices need about " << gigabytes(need) << " of weights, but " << gigabytes(double(free_bytes))
    << " of memory is free; fewer threads do not help: use a character with fewer vertices, or pose one frame at a "
       "time with `cagelab deform` (it never holds the weights)";
  return o.str();
}

}  // namespace cagelab::app
