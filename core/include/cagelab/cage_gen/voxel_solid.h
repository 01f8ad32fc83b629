#pragma once
/// The voxel stages of the cage generator (Bounding Proxies, Calderon & Boubekeur 2017): the voxels
/// the character's triangles touch, its inside (every region the surface encloses, classified by the
/// generalized winding number), the band of voxels too close to it, a morphological closing at a
/// given radius, and the boundary of the closed volume as a closed 2-manifold triangle surface.
///
/// Everything is in grid units: voxel (i, j, k) is the cube [i, i+1]×[j, j+1]×[k, k+1], and a point
/// x of the world is origin + h·x.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <thread>
#include <vector>

#include "../cage_check.h"
#include "../coords/parallel_blocks.h"
#include "triangle_bvh.h"

namespace cagelab::cage_gen {

struct VoxelGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double h = 1.0;  ///< voxel edge length in world units
  int nx = 0, ny = 0, nz = 0;

  long size() const { return static_cast<long>(nx) * ny * nz; }
  long index(int i, int j, int k) const { return i + static_cast<long>(nx) * (j + static_cast<long>(ny) * k); }
  void coords(long id, int& i, int& j, int& k) const {
    i = static_cast<int>(id % nx);
    j = static_cast<int>((id / nx) % ny);
    k = static_cast<int>(id / (static_cast<long>(nx) * ny));
  }
  bool inside(int i, int j, int k) const { return i >= 0 && j >= 0 && k >= 0 && i < nx && j < ny && k < nz; }
  Eigen::Vector3d to_grid(const Eigen::Vector3d& world) const { return (world - origin) / h; }
};

/// A grid of `resolution` voxels along the longest side of the box [lo, hi], with `pad` voxels more
/// on every side.
inline VoxelGrid make_voxel_grid(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int resolution, int pad) {
  VoxelGrid g;
  const double longest = std::max((hi - lo).maxCoeff(), 1e-300);
  g.h = longest / resolution;
  const Eigen::Vector3d ext = (hi - lo) / g.h;
  int n[3];
  for (int d = 0; d < 3; ++d) {
    n[d] = static_cast<int>(std::ceil(ext(d))) + 2 * pad;
    // Centre the character in its cells.
    g.origin(d) = lo(d) - g.h * (0.5 * (n[d] - ext(d)));
  }
  g.nx = n[0], g.ny = n[1], g.nz = n[2];
  return g;
}

namespace voxel_detail {

/// Runs fn(begin, end) over [0, n) split in contiguous parts, one per thread.
template <class Fn>
void split_range(long n, int threads, const Fn& fn) {
  threads = std::max(1, std::min<int>(threads, static_cast<int>(std::max<long>(1, n / 64))));
  if (threads == 1) {
    fn(0L, n);
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back([&, t] { fn(n * t / threads, n * (t + 1) / threads); });
  fn(0L, n / threads);
  for (auto& th : pool) th.join();
}

/// Squared Euclidean distance transform along one line (Felzenszwalb & Huttenlocher 2012):
/// out[q] = min_p (q - p)² + f[p].
inline void edt_line(const float* f, int n, float* out, std::vector<int>& v, std::vector<float>& z) {
  v.resize(static_cast<size_t>(n));
  z.resize(static_cast<size_t>(n) + 1);
  const float inf = std::numeric_limits<float>::infinity();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == inf) continue;
    float s = 0;
    while (k >= 0) {
      const int p = v[static_cast<size_t>(k)];
      s = ((f[q] + static_cast<float>(q) * q) - (f[p] + static_cast<float>(p) * p)) / (2.0f * (q - p));
      if (s > z[static_cast<size_t>(k)]) break;
      --k;
    }
    ++k;
    v[static_cast<size_t>(k)] = q;
    z[static_cast<size_t>(k)] = k == 0 ? -inf : s;
    z[static_cast<size_t>(k) + 1] = inf;
  }
  if (k < 0) {
    std::fill(out, out + n, inf);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<size_t>(j) + 1] < static_cast<float>(q)) ++j;
    const int p = v[static_cast<size_t>(j)];
    out[q] = static_cast<float>(q - p) * static_cast<float>(q - p) + f[p];
  }
}

}  // namespace voxel_detail

/// Squared distance (in voxels) from each voxel centre to the nearest voxel with mask != 0.
inline std::vector<float> squared_distance_transform(const VoxelGrid& g, const std::vector<uint8_t>& mask,
                                                     int threads) {
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> d(static_cast<size_t>(g.size()));
  for (long i = 0; i < g.size(); ++i) d[static_cast<size_t>(i)] = mask[static_cast<size_t>(i)] ? 0.0f : inf;
  const int dims[3] = {g.nx, g.ny, g.nz};
  const long stride[3] = {1, g.nx, static_cast<long>(g.nx) * g.ny};
  for (int axis = 0; axis < 3; ++axis) {
    const int n = dims[axis];
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const long lines = static_cast<long>(dims[a1]) * dims[a2];
    voxel_detail::split_range(lines, threads, [&](long l0, long l1) {
      std::vector<float> f(static_cast<size_t>(n)), out(static_cast<size_t>(n));
      std::vector<int> v;
      std::vector<float> z;
      for (long l = l0; l < l1; ++l) {
        const long base = (l % dims[a1]) * stride[a1] + (l / dims[a1]) * stride[a2];
        for (int q = 0; q < n; ++q) f[static_cast<size_t>(q)] = d[static_cast<size_t>(base + q * stride[axis])];
        voxel_detail::edt_line(f.data(), n, out.data(), v, z);
        for (int q = 0; q < n; ++q) d[static_cast<size_t>(base + q * stride[axis])] = out[static_cast<size_t>(q)];
      }
    });
  }
  return d;
}

/// Marks (1) every voxel whose closed cube meets a triangle of (V, F) or holds a vertex of V (also one
/// that no face uses), V in world units.
inline std::vector<uint8_t> touched_voxels(const VoxelGrid& g, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                           int threads) {
  std::vector<uint8_t> mark(static_cast<size_t>(g.size()), 0);
  // Each thread owns a slab of z and writes only there, so no two threads touch the same byte.
  voxel_detail::split_range(g.nz, threads, [&](long z0, long z1) {
    for (long f = 0; f < F.rows(); ++f) {
      const Eigen::Vector3d a = g.to_grid(V.row(F(f, 0)).transpose()), b = g.to_grid(V.row(F(f, 1)).transpose()),
                            c = g.to_grid(V.row(F(f, 2)).transpose());
      const Eigen::Vector3d lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
      const int klo = std::max<int>(static_cast<int>(z0), static_cast<int>(std::floor(lo(2) - 1e-9)));
      const int khi = std::min<int>(static_cast<int>(z1) - 1, static_cast<int>(std::floor(hi(2) + 1e-9)));
      if (klo > khi) continue;
      const int ilo = std::max(0, static_cast<int>(std::floor(lo(0) - 1e-9)));
      const int ihi = std::min(g.nx - 1, static_cast<int>(std::floor(hi(0) + 1e-9)));
      const int jlo = std::max(0, static_cast<int>(std::floor(lo(1) - 1e-9)));
      const int jhi = std::min(g.ny - 1, static_cast<int>(std::floor(hi(1) + 1e-9)));
      const bool single = ilo == ihi && jlo == jhi && klo == khi;
      for (int k = klo; k <= khi; ++k)
        for (int j = jlo; j <= jhi; ++j)
          for (int i = ilo; i <= ihi; ++i) {
            uint8_t& m = mark[static_cast<size_t>(g.index(i, j, k))];
            if (m) continue;
            if (single ||
                triangle_meets_box(a, b, c, Eigen::Vector3d(i, j, k), Eigen::Vector3d(i + 1, j + 1, k + 1), 1e-7))
              m = 1;
          }
    }
    for (long v = 0; v < V.rows(); ++v) {
      const Eigen::Vector3d p = g.to_grid(V.row(v).transpose());
      const int i = static_cast<int>(std::floor(p(0))), j = static_cast<int>(std::floor(p(1))),
                k = static_cast<int>(std::floor(p(2)));
      if (k >= z0 && k < z1 && g.inside(i, j, k)) mark[static_cast<size_t>(g.index(i, j, k))] = 1;
    }
  });
  return mark;
}

/// Labels the 6-connected components of the voxels with mask == value (others get -1); returns the
/// number of components.
inline int label_components(const VoxelGrid& g, const std::vector<uint8_t>& mask, uint8_t value,
                            std::vector<int>& label, bool face_connected = true) {
  label.assign(static_cast<size_t>(g.size()), -1);
  int count = 0;
  std::vector<long> stack;
  for (long s = 0; s < g.size(); ++s) {
    if (mask[static_cast<size_t>(s)] != value || label[static_cast<size_t>(s)] >= 0) continue;
    label[static_cast<size_t>(s)] = count;
    stack.push_back(s);
    while (!stack.empty()) {
      const long id = stack.back();
      stack.pop_back();
      int i, j, k;
      g.coords(id, i, j, k);
      for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int manhattan = std::abs(di) + std::abs(dj) + std::abs(dk);
            if (manhattan == 0 || (face_connected && manhattan != 1)) continue;
            if (!g.inside(i + di, j + dj, k + dk)) continue;
            const long n = g.index(i + di, j + dj, k + dk);
            if (mask[static_cast<size_t>(n)] != value || label[static_cast<size_t>(n)] >= 0) continue;
            label[static_cast<size_t>(n)] = count;
            stack.push_back(n);
          }
    }
    ++count;
  }
  return count;
}

/// Sets to 1 every voxel with mask == 0 that is not connected (6-connected, through zeros) to the
/// grid's border: cavities are filled.
inline void fill_cavities(const VoxelGrid& g, std::vector<uint8_t>& mask) {
  std::vector<int> label;
  const int n = label_components(g, mask, 0, label);
  std::vector<uint8_t> border(static_cast<size_t>(n), 0);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        if (i != 0 && j != 0 && k != 0 && i != g.nx - 1 && j != g.ny - 1 && k != g.nz - 1) continue;
        const int l = label[static_cast<size_t>(g.index(i, j, k))];
        if (l >= 0) border[static_cast<size_t>(l)] = 1;
      }
  for (long s = 0; s < g.size(); ++s) {
    const int l = label[static_cast<size_t>(s)];
    if (l >= 0 && !border[static_cast<size_t>(l)]) mask[static_cast<size_t>(s)] = 1;
  }
}

/// The inside of the character: the voxels it touches, every region it encloses away from the
/// grid's border, and the voxels of the outer region whose centres have a generalized winding number
/// above 1/2 (open characters: the outer region leaks in through the holes). Winding numbers are
/// evaluated at the centres of blocks of s³ voxels within the character's box, s chosen so that at most
/// `budget` triangle evaluations are made, and spread to the block.
inline std::vector<uint8_t> inside_voxels(const VoxelGrid& g, const std::vector<uint8_t>& touched,
                                          const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int threads,
                                          bool open_character, double budget = 1e8) {
  std::vector<uint8_t> inside = touched;
  fill_cavities(g, inside);
  if (!open_character || F.rows() == 0) return inside;
  // Outer voxels within the character's box: sample blocks of s³ voxels at their centres.
  Eigen::RowVector3d lo, hi;
  cage_detail::bounds(V, lo, hi);
  const Eigen::Vector3d glo = g.to_grid(lo.transpose()), ghi = g.to_grid(hi.transpose());
  const double box_voxels = std::max(1.0, (ghi - glo).prod());
  int stride = 2;
  while (stride < 16 && box_voxels / (stride * stride * stride) * static_cast<double>(F.rows()) > budget) ++stride;
  const int cells = stride * stride * stride;
  auto cell = [&](const std::array<int, 3>& b, int c, int& a, int& bb, int& d) {
    a = b[0] + c % stride;
    bb = b[1] + (c / stride) % stride;
    d = b[2] + c / (stride * stride);
  };
  std::vector<std::array<int, 3>> blocks;
  for (int k = std::max(0, static_cast<int>(glo(2))); k <= std::min(g.nz - 1, static_cast<int>(ghi(2))); k += stride)
    for (int j = std::max(0, static_cast<int>(glo(1))); j <= std::min(g.ny - 1, static_cast<int>(ghi(1))); j += stride)
      for (int i = std::max(0, static_cast<int>(glo(0))); i <= std::min(g.nx - 1, static_cast<int>(ghi(0)));
           i += stride) {
        bool any = false;
        for (int c = 0; c < cells && !any; ++c) {
          int a, b, d;
          cell({i, j, k}, c, a, b, d);
          if (g.inside(a, b, d) && !inside[static_cast<size_t>(g.index(a, b, d))]) any = true;
        }
        if (any) blocks.push_back({i, j, k});
      }
  std::vector<uint8_t> in_block(blocks.size(), 0);
  // Triangles as structure of arrays in grid units, so the solid-angle loop vectorises.
  const long nf = F.rows();
  std::vector<double> T(static_cast<size_t>(9 * nf));
  for (long f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d q = g.to_grid(V.row(F(f, k)).transpose());
      for (int d = 0; d < 3; ++d) T[static_cast<size_t>((3 * k + d) * nf + f)] = q(d);
    }
  voxel_detail::split_range(static_cast<long>(blocks.size()), threads, [&](long b0, long b1) {
    const double* t = T.data();
    for (long b = b0; b < b1; ++b) {
      const double px = blocks[static_cast<size_t>(b)][0] + 0.5 * stride,
                   py = blocks[static_cast<size_t>(b)][1] + 0.5 * stride,
                   pz = blocks[static_cast<size_t>(b)][2] + 0.5 * stride;
      double sum = 0;
#pragma omp simd reduction(+ : sum)
      for (long f = 0; f < nf; ++f) {
        double num, den;
        cage_detail::solid_angle_terms(t[f] - px, t[nf + f] - py, t[2 * nf + f] - pz, t[3 * nf + f] - px,
                                       t[4 * nf + f] - py, t[5 * nf + f] - pz, t[6 * nf + f] - px, t[7 * nf + f] - py,
                                       t[8 * nf + f] - pz, num, den);
        sum += num != 0 ? cage_detail::fast_atan2(num, den) : 0.0;
      }
      in_block[static_cast<size_t>(b)] = std::abs(sum / (2.0 * M_PI)) > 0.5 ? 1 : 0;
    }
  });
  for (size_t b = 0; b < blocks.size(); ++b) {
    if (!in_block[b]) continue;
    for (int c = 0; c < cells; ++c) {
      int a, bb, d;
      cell(blocks[b], c, a, bb, d);
      if (g.inside(a, bb, d)) inside[static_cast<size_t>(g.index(a, bb, d))] = 1;
    }
  }
  return inside;
}

/// Whether the 2×2×2 block of voxels at (i, j, k)…(i+1, j+1, k+1) makes the boundary of the solid
/// non-manifold: its solid voxels, or its empty ones, are not face-connected within the block.
inline bool block_is_critical(const VoxelGrid& g, const std::vector<uint8_t>& solid, int i, int j, int k) {
  int bits = 0;
  const long base = g.index(i, j, k), sy = g.nx, sz = static_cast<long>(g.nx) * g.ny;
  for (int c = 0; c < 8; ++c)
    if (solid[static_cast<size_t>(base + (c & 1) + ((c >> 1) & 1) * sy + (c >> 2) * sz)]) bits |= 1 << c;
  if (bits == 0 || bits == 0xff) return false;
  auto connected = [](int set) {
    if (set == 0) return true;
    int seen = set & -set, grown = seen;
    do {
      seen = grown;
      for (int c = 0; c < 8; ++c)
        if (seen & (1 << c))
          for (int axis = 0; axis < 3; ++axis) {
            const int n = c ^ (1 << axis);
            if (set & (1 << n)) grown |= 1 << n;
          }
    } while (grown != seen);
    return grown == set;
  };
  return !connected(bits) || !connected(~bits & 0xff);
}

/// Adds voxels to `solid` until its boundary is a 2-manifold: a critical block is filled. Only ever
/// adds, so the solid still holds what it held. The solid must not touch the grid's border.
inline void make_boundary_manifold(const VoxelGrid& g, std::vector<uint8_t>& solid) {
  std::vector<std::array<int, 3>> todo;
  for (int k = 0; k + 1 < g.nz; ++k)
    for (int j = 0; j + 1 < g.ny; ++j)
      for (int i = 0; i + 1 < g.nx; ++i)
        if (block_is_critical(g, solid, i, j, k)) todo.push_back({i, j, k});
  std::vector<uint8_t> queued(static_cast<size_t>(g.size()), 0);
  for (const auto& b : todo) queued[static_cast<size_t>(g.index(b[0], b[1], b[2]))] = 1;
  while (!todo.empty()) {
    std::vector<std::array<int, 3>> next;
    for (const auto& b : todo) {
      queued[static_cast<size_t>(g.index(b[0], b[1], b[2]))] = 0;
      if (!block_is_critical(g, solid, b[0], b[1], b[2])) continue;
      for (int c = 0; c < 8; ++c)
        solid[static_cast<size_t>(g.index(b[0] + (c & 1), b[1] + ((c >> 1) & 1), b[2] + (c >> 2)))] = 1;
      // The blocks that share a voxel with this one may have become critical.
      for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int a = b[0] + di, bb = b[1] + dj, d = b[2] + dk;
            if (a < 0 || bb < 0 || d < 0 || a + 1 >= g.nx || bb + 1 >= g.ny || d + 1 >= g.nz) continue;
            uint8_t& q = queued[static_cast<size_t>(g.index(a, bb, d))];
            if (!q) {
              q = 1;
              next.push_back({a, bb, d});
            }
          }
    }
    todo.swap(next);
  }
}

/// The grid of blocks of `factor`³ voxels of g (same origin), and the mask of the blocks that hold a
/// voxel with mask != 0: a coarser solid that contains the fine one.
inline VoxelGrid coarsen(const VoxelGrid& g, const std::vector<uint8_t>& mask, int factor, std::vector<uint8_t>& out) {
  VoxelGrid c;
  c.origin = g.origin;
  c.h = g.h * factor;
  c.nx = (g.nx + factor - 1) / factor, c.ny = (g.ny + factor - 1) / factor, c.nz = (g.nz + factor - 1) / factor;
  out.assign(static_cast<size_t>(c.size()), 0);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        if (mask[static_cast<size_t>(g.index(i, j, k))])
          out[static_cast<size_t>(c.index(i / factor, j / factor, k / factor))] = 1;
  return c;
}

/// The boundary of the solid as triangles (two per voxel face), outward, vertices at voxel corners
/// in grid units. P is #P×3, T is #T×3.
inline void boundary_surface(const VoxelGrid& g, const std::vector<uint8_t>& solid, std::vector<Eigen::Vector3d>& P,
                             std::vector<std::array<int, 3>>& T) {
  P.clear();
  T.clear();
  const long cx = g.nx + 1, cy = g.ny + 1;
  std::vector<int> corner(static_cast<size_t>(cx * cy * (g.nz + 1)), -1);
  auto vertex = [&](int i, int j, int k) {
    int& id = corner[static_cast<size_t>(i + cx * (j + cy * k))];
    if (id < 0) {
      id = static_cast<int>(P.size());
      P.emplace_back(i, j, k);
    }
    return id;
  };
  auto quad = [&](int a, int b, int c, int d) {
    T.push_back({a, b, c});
    T.push_back({a, c, d});
  };
  auto at = [&](int i, int j, int k) { return g.inside(i, j, k) && solid[static_cast<size_t>(g.index(i, j, k))]; };
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        if (!at(i, j, k)) continue;
        if (!at(i + 1, j, k))
          quad(vertex(i + 1, j, k), vertex(i + 1, j + 1, k), vertex(i + 1, j + 1, k + 1), vertex(i + 1, j, k + 1));
        if (!at(i - 1, j, k)) quad(vertex(i, j, k), vertex(i, j, k + 1), vertex(i, j + 1, k + 1), vertex(i, j + 1, k));
        if (!at(i, j + 1, k))
          quad(vertex(i, j + 1, k), vertex(i, j + 1, k + 1), vertex(i + 1, j + 1, k + 1), vertex(i + 1, j + 1, k));
        if (!at(i, j - 1, k)) quad(vertex(i, j, k), vertex(i + 1, j, k), vertex(i + 1, j, k + 1), vertex(i, j, k + 1));
        if (!at(i, j, k + 1))
          quad(vertex(i, j, k + 1), vertex(i + 1, j, k + 1), vertex(i + 1, j + 1, k + 1), vertex(i, j + 1, k + 1));
        if (!at(i, j, k - 1)) quad(vertex(i, j, k), vertex(i, j + 1, k), vertex(i + 1, j + 1, k), vertex(i + 1, j, k));
      }
}

}  // namespace cagelab::cage_gen
