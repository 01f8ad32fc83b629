#pragma once
/// Simplification of a closed 2-manifold surface by edge collapses ordered by quadric error
/// (Garland & Heckbert 1997), and a fit that pulls its vertices towards the character, where every
/// change is rejected that would
///   - flip a face, or leave a sliver or a folded pair of faces;
///   - let a face touch a forbidden voxel (the character's inside and the band around it);
///   - let two faces intersect (exact predicates, predicates.h);
///   - sweep over a component of the forbidden voxels (leave part of the character outside).
/// So a surface that starts clear of the forbidden voxels and enclosing them stays so.
///
/// Works in grid units (voxel_solid.h).
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <queue>
#include <vector>

#include "../progress.h"
#include "predicates.h"
#include "triangle_bvh.h"
#include "voxel_solid.h"

namespace cagelab::cage_gen {

/// The voxels a cage must keep clear of, and one voxel centre per 26-connected component of them
/// (each must stay inside the cage).
struct ForbiddenVoxels {
  VoxelGrid grid;
  std::vector<uint8_t> mask;
  std::vector<Eigen::Vector3d> representatives;

  /// Whether the closed triangle (a, b, c) (grid units) misses every forbidden voxel cube.
  bool triangle_clear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) const {
    const Eigen::Vector3d lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
    const int n[3] = {grid.nx, grid.ny, grid.nz};
    int ilo[3], ihi[3];
    for (int d = 0; d < 3; ++d) {
      ilo[d] = std::max(0, static_cast<int>(std::floor(lo(d) - 1e-6)));
      ihi[d] = std::min(n[d] - 1, static_cast<int>(std::floor(hi(d) + 1e-6)));
      if (ilo[d] > ihi[d]) return true;
    }
    const Eigen::Vector3d nrm = (b - a).cross(c - a);
    int w = 0;
    if (std::abs(nrm(1)) > std::abs(nrm(w))) w = 1;
    if (std::abs(nrm(2)) > std::abs(nrm(w))) w = 2;
    const int u = (w + 1) % 3, v = (w + 2) % 3;
    const bool flat = std::abs(nrm(w)) < 1e-12 * nrm.norm() || nrm.norm() == 0;
    int idx[3];
    for (int iu = ilo[u]; iu <= ihi[u]; ++iu)
      for (int iv = ilo[v]; iv <= ihi[v]; ++iv) {
        // The plane's extent along w over this column (the whole box range for a degenerate face).
        int wlo = ilo[w], whi = ihi[w];
        if (!flat) {
          double mn = 1e300, mx = -1e300;
          for (int c4 = 0; c4 < 4; ++c4) {
            const double pu = iu + (c4 & 1), pv = iv + (c4 >> 1);
            const double pw = a(w) - (nrm(u) * (pu - a(u)) + nrm(v) * (pv - a(v))) / nrm(w);
            mn = std::min(mn, pw);
            mx = std::max(mx, pw);
          }
          wlo = std::max(wlo, static_cast<int>(std::floor(mn - 1e-6)));
          whi = std::min(whi, static_cast<int>(std::floor(mx + 1e-6)));
        }
        for (int iw = wlo; iw <= whi; ++iw) {
          idx[u] = iu, idx[v] = iv, idx[w] = iw;
          if (!mask[static_cast<size_t>(grid.index(idx[0], idx[1], idx[2]))]) continue;
          const Eigen::Vector3d blo(idx[0], idx[1], idx[2]);
          if (triangle_meets_box(a, b, c, blo, blo + Eigen::Vector3d::Ones(), 1e-6)) return false;
        }
      }
    return true;
  }
};

/// One representative voxel centre per 26-connected component of `mask`.
inline std::vector<Eigen::Vector3d> component_representatives(const VoxelGrid& g, const std::vector<uint8_t>& mask) {
  std::vector<int> label;
  const int n = label_components(g, mask, 1, label, false);
  std::vector<Eigen::Vector3d> reps(static_cast<size_t>(n));
  std::vector<uint8_t> done(static_cast<size_t>(n), 0);
  for (long s = 0; s < g.size(); ++s) {
    const int l = label[static_cast<size_t>(s)];
    if (l < 0 || done[static_cast<size_t>(l)]) continue;
    done[static_cast<size_t>(l)] = 1;
    int i, j, k;
    g.coords(s, i, j, k);
    reps[static_cast<size_t>(l)] = Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
  }
  return reps;
}

namespace simplify_detail {

struct Quadric {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double c = 0;
  void add_plane(const Eigen::Vector3d& n, double d, double w) {
    A += w * n * n.transpose();
    b += w * d * n;
    c += w * d * d;
  }
  Quadric operator+(const Quadric& o) const {
    Quadric q;
    q.A = A + o.A, q.b = b + o.b, q.c = c + o.c;
    return q;
  }
  double cost(const Eigen::Vector3d& p) const { return std::max(0.0, p.dot(A * p) + 2 * b.dot(p) + c); }
};

/// Signed solid angle of triangle (a, b, c) seen from p.
inline double solid_angle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c) {
  double num, den;
  const Eigen::Vector3d x = a - p, y = b - p, z = c - p;
  cage_detail::solid_angle_terms(x(0), x(1), x(2), y(0), y(1), y(2), z(0), z(1), z(2), num, den);
  return 2.0 * std::atan2(num, den);
}

/// 4√3·area / (sum of squared edges): 1 for an equilateral triangle, 0 for a degenerate one.
inline double triangle_quality(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double l = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  return l > 0 ? 2.0 * std::sqrt(3.0) * (b - a).cross(c - a).norm() / l : 0.0;
}

}  // namespace simplify_detail

/// The surface being simplified (grid units): positions, faces, and which faces each vertex has.
class ConstrainedSimplifier {
 public:
  /// P: the surface's vertices, T: its triangles (closed, 2-manifold, outward, clear of `forbidden`).
  ConstrainedSimplifier(const ForbiddenVoxels& forbidden, std::vector<Eigen::Vector3d> P,
                        const std::vector<std::array<int, 3>>& T)
      : forb_(forbidden), P_(std::move(P)) {
    vf_.resize(P_.size());
    vertex_alive_.assign(P_.size(), 1);
    stamp_.assign(P_.size(), 0);
    const VoxelGrid& g = forb_.grid;
    cells_[0] = std::max(1, (g.nx + kCell - 1) / kCell);
    cells_[1] = std::max(1, (g.ny + kCell - 1) / kCell);
    cells_[2] = std::max(1, (g.nz + kCell - 1) / kCell);
    hash_.resize(static_cast<size_t>(cells_[0]) * cells_[1] * cells_[2]);
    for (const auto& t : T) add_face(t);
    alive_vertices_ = 0;
    for (size_t v = 0; v < P_.size(); ++v) {
      if (vf_[v].empty())
        vertex_alive_[v] = 0;
      else
        ++alive_vertices_;
    }
  }

  long vertex_count() const { return alive_vertices_; }

  /// Collapses edges, cheapest quadric error first, until `target` vertices remain or no collapse is
  /// allowed. Returns false when cancelled.
  bool simplify(long target, const Progress& progress) {
    using simplify_detail::Quadric;
    quadric_.assign(P_.size(), Quadric());
    for (size_t f = 0; f < F_.size(); ++f) {
      if (!face_alive_[f]) continue;
      const auto& t = F_[f];
      Eigen::Vector3d n = (P_[t[1]] - P_[t[0]]).cross(P_[t[2]] - P_[t[0]]);
      const double area2 = n.norm();
      if (area2 == 0) continue;
      n /= area2;
      for (int k = 0; k < 3; ++k) quadric_[static_cast<size_t>(t[k])].add_plane(n, -n.dot(P_[t[0]]), 0.5 * area2);
    }
    const long start = alive_vertices_;
    long since_report = 0;
    for (int round = 0; round < 3 && alive_vertices_ > target; ++round) {
      const long before = alive_vertices_;
      Heap heap;
      for (size_t f = 0; f < F_.size(); ++f) {
        if (!face_alive_[f]) continue;
        for (int k = 0; k < 3; ++k) {
          const int a = F_[f][k], b = F_[f][(k + 1) % 3];
          if (a < b) push_edge(heap, a, b);
        }
      }
      while (!heap.empty() && alive_vertices_ > target) {
        const Candidate top = heap.top();
        heap.pop();
        if (!vertex_alive_[static_cast<size_t>(top.u)] || !vertex_alive_[static_cast<size_t>(top.v)] ||
            stamp_[static_cast<size_t>(top.u)] != top.su || stamp_[static_cast<size_t>(top.v)] != top.sv)
          continue;
        if (!try_collapse(top.u, top.v)) continue;
        for (int w : neighbours(top.v)) push_edge(heap, top.v, w);
        if (++since_report >= 256) {
          since_report = 0;
          const double done =
              static_cast<double>(start - alive_vertices_) / static_cast<double>(std::max(1L, start - target));
          if (!report(progress, std::min(1.0, done))) return false;
        }
      }
      if (alive_vertices_ == before) break;
    }
    return true;
  }

  /// Moves each vertex towards the forbidden voxels along the gradient of `distance` (distance in
  /// voxels from the voxel centres to the nearest forbidden centre, as squared_distance_transform
  /// gives squared), stopping `gap` voxels short, for `rounds` sweeps. Returns false when cancelled.
  bool fit(const std::vector<float>& distance2, double gap, int rounds, const Progress& progress) {
    auto dist = [&](const Eigen::Vector3d& p) { return sample_distance(distance2, p); };
    for (int r = 0; r < rounds; ++r) {
      for (size_t v = 0; v < P_.size(); ++v) {
        if (!vertex_alive_[v]) continue;
        const Eigen::Vector3d p = P_[v];
        const double d = dist(p);
        if (!(d > gap + 0.05)) continue;
        const double e = 0.5;
        Eigen::Vector3d grad(dist(p + Eigen::Vector3d(e, 0, 0)) - dist(p - Eigen::Vector3d(e, 0, 0)),
                             dist(p + Eigen::Vector3d(0, e, 0)) - dist(p - Eigen::Vector3d(0, e, 0)),
                             dist(p + Eigen::Vector3d(0, 0, e)) - dist(p - Eigen::Vector3d(0, 0, e)));
        if (!(grad.norm() > 1e-6)) continue;
        grad.normalize();
        const std::vector<int> old = vf_[v];
        std::vector<std::array<int, 3>> faces;
        for (int f : old) faces.push_back(F_[static_cast<size_t>(f)]);
        for (double t : {1.0, 0.5, 0.25}) {
          const Eigen::Vector3d q = p - t * (d - gap) * grad;
          if (change_allowed(old, faces, old, static_cast<int>(v), q)) {
            apply_change(old, faces, static_cast<int>(v), q);
            break;
          }
        }
      }
      if (!report(progress, static_cast<double>(r + 1) / rounds)) return false;
    }
    return true;
  }

  /// The surface: V (#V×3, grid units), F (#F×3), compacted.
  void result(Eigen::MatrixXd& V, Eigen::MatrixXi& F) const {
    std::vector<int> remap(P_.size(), -1);
    long nv = 0, nf = 0;
    for (size_t f = 0; f < F_.size(); ++f)
      if (face_alive_[f]) {
        ++nf;
        for (int k = 0; k < 3; ++k)
          if (remap[static_cast<size_t>(F_[f][k])] < 0) remap[static_cast<size_t>(F_[f][k])] = static_cast<int>(nv++);
      }
    V.resize(nv, 3);
    F.resize(nf, 3);
    for (size_t v = 0; v < P_.size(); ++v)
      if (remap[v] >= 0) V.row(remap[v]) = P_[v].transpose();
    long r = 0;
    for (size_t f = 0; f < F_.size(); ++f)
      if (face_alive_[f]) {
        for (int k = 0; k < 3; ++k) F(r, k) = remap[static_cast<size_t>(F_[f][k])];
        ++r;
      }
  }

 private:
  static constexpr int kCell = 4;  // voxels per cell of the face hash
  struct Candidate {
    double cost;
    int u, v, su, sv;
    bool operator<(const Candidate& o) const { return cost > o.cost; }  // min-heap
  };
  using Heap = std::priority_queue<Candidate>;

  double sample_distance(const std::vector<float>& d2, const Eigen::Vector3d& p) const {
    const VoxelGrid& g = forb_.grid;
    const Eigen::Vector3d q = p - Eigen::Vector3d::Constant(0.5);  // voxel centres at integers
    const int i = static_cast<int>(std::floor(q(0))), j = static_cast<int>(std::floor(q(1))),
              k = static_cast<int>(std::floor(q(2)));
    const double fx = q(0) - i, fy = q(1) - j, fz = q(2) - k;
    double s = 0;
    for (int c = 0; c < 8; ++c) {
      const int a = std::clamp(i + (c & 1), 0, g.nx - 1), b = std::clamp(j + ((c >> 1) & 1), 0, g.ny - 1),
                e = std::clamp(k + (c >> 2), 0, g.nz - 1);
      const double w = ((c & 1) ? fx : 1 - fx) * (((c >> 1) & 1) ? fy : 1 - fy) * ((c >> 2) ? fz : 1 - fz);
      s += w * std::sqrt(static_cast<double>(d2[static_cast<size_t>(g.index(a, b, e))]));
    }
    return s;
  }

  void cell_range(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int c0[3], int c1[3]) const {
    for (int d = 0; d < 3; ++d) {
      c0[d] = std::clamp(static_cast<int>(std::floor(lo(d) / kCell)), 0, cells_[d] - 1);
      c1[d] = std::clamp(static_cast<int>(std::floor(hi(d) / kCell)), 0, cells_[d] - 1);
    }
  }

  int add_face(const std::array<int, 3>& t) {
    const int id = static_cast<int>(F_.size());
    F_.push_back(t);
    face_alive_.push_back(1);
    face_mark_.push_back(0);
    for (int k = 0; k < 3; ++k) vf_[static_cast<size_t>(t[k])].push_back(id);
    Eigen::Vector3d lo = P_[t[0]].cwiseMin(P_[t[1]]).cwiseMin(P_[t[2]]),
                    hi = P_[t[0]].cwiseMax(P_[t[1]]).cwiseMax(P_[t[2]]);
    int c0[3], c1[3];
    cell_range(lo, hi, c0, c1);
    for (int z = c0[2]; z <= c1[2]; ++z)
      for (int y = c0[1]; y <= c1[1]; ++y)
        for (int x = c0[0]; x <= c1[0]; ++x) {
          auto& cell = hash_[static_cast<size_t>(x + cells_[0] * (y + static_cast<long>(cells_[1]) * z))];
          if (cell.size() >= 32 && cell.size() == cell.capacity()) {
            // Drop dead faces before growing.
            cell.erase(
                std::remove_if(cell.begin(), cell.end(), [&](int f) { return !face_alive_[static_cast<size_t>(f)]; }),
                cell.end());
          }
          cell.push_back(id);
        }
    return id;
  }

  std::vector<int> neighbours(int v) const {
    std::vector<int> n;
    for (int f : vf_[static_cast<size_t>(v)])
      for (int k = 0; k < 3; ++k)
        if (F_[static_cast<size_t>(f)][k] != v) n.push_back(F_[static_cast<size_t>(f)][k]);
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
    return n;
  }

  void candidate_positions(int u, int v, std::vector<std::pair<double, Eigen::Vector3d>>& out) const {
    const simplify_detail::Quadric q = quadric_[static_cast<size_t>(u)] + quadric_[static_cast<size_t>(v)];
    out.clear();
    const Eigen::Vector3d pu = P_[static_cast<size_t>(u)], pv = P_[static_cast<size_t>(v)];
    const double tr = q.A.trace();
    if (tr > 0 && std::abs(q.A.determinant()) > 1e-4 * tr * tr * tr / 27.0) {
      const Eigen::Vector3d p = -q.A.ldlt().solve(q.b);
      // Only near the edge: a far optimum means the quadric is nearly singular.
      const double len = (pu - pv).norm();
      if (p.allFinite() && (p - 0.5 * (pu + pv)).norm() < 2.0 * len + 1.0) out.emplace_back(q.cost(p), p);
    }
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.5 * (pu + pv)), pu, pv}) out.emplace_back(q.cost(p), p);
    std::stable_sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  }

  void push_edge(Heap& heap, int a, int b) {
    std::vector<std::pair<double, Eigen::Vector3d>> c;
    candidate_positions(a, b, c);
    const double len2 = (P_[static_cast<size_t>(a)] - P_[static_cast<size_t>(b)]).squaredNorm();
    // Ties (flat regions) go to the shortest edge first, which keeps the faces even.
    heap.push({c.front().first + 1e-9 * len2, a, b, stamp_[static_cast<size_t>(a)], stamp_[static_cast<size_t>(b)]});
  }

  bool try_collapse(int u, int v) {
    // Link condition: the common neighbours of u and v are exactly the two faces' opposite corners.
    const std::vector<int> nu = neighbours(u), nv = neighbours(v);
    std::vector<int> common;
    std::set_intersection(nu.begin(), nu.end(), nv.begin(), nv.end(), std::back_inserter(common));
    std::vector<int> old;
    int shared_faces = 0;
    for (int f : vf_[static_cast<size_t>(u)]) {
      old.push_back(f);
      const auto& t = F_[static_cast<size_t>(f)];
      if (t[0] == v || t[1] == v || t[2] == v) ++shared_faces;
    }
    if (shared_faces != 2 || common.size() != 2) return false;
    if (nu.size() + nv.size() - 4 < 3) return false;
    for (int w : common)
      if (neighbours(w).size() <= 3) return false;
    for (int f : vf_[static_cast<size_t>(v)]) {
      const auto& t = F_[static_cast<size_t>(f)];
      if (t[0] != u && t[1] != u && t[2] != u) old.push_back(f);
    }
    std::vector<std::array<int, 3>> faces;
    std::vector<int> origin;
    for (int f : old) {
      std::array<int, 3> t = F_[static_cast<size_t>(f)];
      bool has_u = false, has_v = false;
      for (int k = 0; k < 3; ++k) {
        if (t[k] == v) has_v = true;
        if (t[k] == u) has_u = true, t[k] = v;
      }
      if (has_u && has_v) continue;
      faces.push_back(t);
      origin.push_back(f);
    }
    std::vector<std::pair<double, Eigen::Vector3d>> cands;
    candidate_positions(u, v, cands);
    for (const auto& c : cands) {
      if (!change_allowed(old, faces, origin, v, c.second)) continue;
      apply_change(old, faces, v, c.second);
      vertex_alive_[static_cast<size_t>(u)] = 0;
      vf_[static_cast<size_t>(u)].clear();
      --alive_vertices_;
      quadric_[static_cast<size_t>(v)] = quadric_[static_cast<size_t>(u)] + quadric_[static_cast<size_t>(v)];
      return true;
    }
    return false;
  }

  Eigen::Vector3d position(int vertex, int moved, const Eigen::Vector3d& moved_to) const {
    return vertex == moved ? moved_to : P_[static_cast<size_t>(vertex)];
  }

  /// Whether the old faces all lie in one plane and the new ones (corners X) are in it too, each turning
  /// the same way: then the new faces tile exactly the polygon the old ones tiled, so nothing else
  /// (the character, the rest of the cage) can be affected. Exact predicates.
  bool planar_retiling(const std::vector<int>& old, const std::vector<std::array<Eigen::Vector3d, 3>>& X) const {
    const auto& t0 = F_[static_cast<size_t>(old.front())];
    const double* a = P_[static_cast<size_t>(t0[0])].data();
    const double* b = P_[static_cast<size_t>(t0[1])].data();
    const double* c = P_[static_cast<size_t>(t0[2])].data();
    for (int f : old)
      for (int k = 0; k < 3; ++k)
        if (orient3d(a, b, c, P_[static_cast<size_t>(F_[static_cast<size_t>(f)][k])].data()) != 0) return false;
    for (const auto& x : X)
      for (int k = 0; k < 3; ++k)
        if (orient3d(a, b, c, x[static_cast<size_t>(k)].data()) != 0) return false;
    double n[3];
    predicates_detail::normal_of(a, b, c, n);
    int i, j;
    predicates_detail::drop_axis(n, i, j);
    auto turn = [&](const double* p, const double* q, const double* r) {
      const double u[2] = {p[i], p[j]}, v[2] = {q[i], q[j]}, w[2] = {r[i], r[j]};
      return orient2d(u, v, w);
    };
    const int s0 = turn(a, b, c);
    if (s0 == 0) return false;
    for (const auto& x : X)
      if (turn(x[0].data(), x[1].data(), x[2].data()) != s0) return false;
    return true;
  }

  /// Whether replacing the faces `old` by `faces` (whose normals should follow those of the faces
  /// `origin`, one each) with vertex `moved` at `to` keeps the surface valid.
  bool change_allowed(const std::vector<int>& old, const std::vector<std::array<int, 3>>& faces,
                      const std::vector<int>& origin, int moved, const Eigen::Vector3d& to) {
    using simplify_detail::triangle_quality;
    const size_t nf = faces.size();
    std::vector<std::array<Eigen::Vector3d, 3>> X(nf);
    std::vector<Eigen::Vector3d> N(nf);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (size_t i = 0; i < nf; ++i) {
      for (int k = 0; k < 3; ++k) {
        X[i][static_cast<size_t>(k)] = position(faces[i][static_cast<size_t>(k)], moved, to);
        lo = lo.cwiseMin(X[i][static_cast<size_t>(k)]);
        hi = hi.cwiseMax(X[i][static_cast<size_t>(k)]);
      }
      if (triangle_quality(X[i][0], X[i][1], X[i][2]) < 0.04) return false;
      N[i] = (X[i][1] - X[i][0]).cross(X[i][2] - X[i][0]).normalized();
      const auto& t = F_[static_cast<size_t>(origin[i])];
      const Eigen::Vector3d n0 = (P_[t[1]] - P_[t[0]]).cross(P_[t[2]] - P_[t[0]]).normalized();
      if (N[i].dot(n0) < 0.2) return false;
    }
    if (planar_retiling(old, X)) return true;
    for (int f : old) face_mark_[static_cast<size_t>(f)] = 1;
    struct Unmark {
      std::vector<uint8_t>& m;
      const std::vector<int>& o;
      ~Unmark() {
        for (int f : o) m[static_cast<size_t>(f)] = 0;
      }
    } unmark{face_mark_, old};
    // Folds: the face across each edge must not turn back onto the new face.
    for (size_t i = 0; i < nf; ++i)
      for (int k = 0; k < 3; ++k) {
        const int a = faces[i][static_cast<size_t>(k)], b = faces[i][static_cast<size_t>((k + 1) % 3)];
        Eigen::Vector3d other = Eigen::Vector3d::Zero();
        bool found = false;
        for (size_t j = 0; j < nf && !found; ++j)
          for (int m = 0; m < 3; ++m)
            if (faces[j][static_cast<size_t>(m)] == b && faces[j][static_cast<size_t>((m + 1) % 3)] == a) {
              other = N[j];
              found = true;
            }
        for (size_t q = 0; q < vf_[static_cast<size_t>(a)].size() && !found; ++q) {
          const int f = vf_[static_cast<size_t>(a)][q];
          if (face_mark_[static_cast<size_t>(f)]) continue;
          const auto& t = F_[static_cast<size_t>(f)];
          for (int m = 0; m < 3; ++m)
            if (t[static_cast<size_t>(m)] == b && t[static_cast<size_t>((m + 1) % 3)] == a) {
              other = (P_[t[1]] - P_[t[0]]).cross(P_[t[2]] - P_[t[0]]).normalized();
              found = true;
            }
        }
        if (found && N[i].dot(other) < -0.85) return false;
      }
    for (size_t i = 0; i < nf; ++i)
      if (!forb_.triangle_clear(X[i][0], X[i][1], X[i][2])) return false;
    // Parts of the forbidden voxels swept over: their winding number about old minus new faces.
    for (const Eigen::Vector3d& r : forb_.representatives) {
      Eigen::Vector3d olo = lo, ohi = hi;
      for (int f : old)
        for (int k = 0; k < 3; ++k) {
          olo = olo.cwiseMin(P_[static_cast<size_t>(F_[static_cast<size_t>(f)][k])]);
          ohi = ohi.cwiseMax(P_[static_cast<size_t>(F_[static_cast<size_t>(f)][k])]);
        }
      if ((r.array() < olo.array()).any() || (r.array() > ohi.array()).any()) continue;
      double omega = 0;
      for (int f : old) {
        const auto& t = F_[static_cast<size_t>(f)];
        omega += simplify_detail::solid_angle(r, P_[t[0]], P_[t[1]], P_[t[2]]);
      }
      for (size_t i = 0; i < nf; ++i) omega -= simplify_detail::solid_angle(r, X[i][0], X[i][1], X[i][2]);
      if (std::abs(omega) > 2.0 * M_PI) return false;
    }
    // Self-intersection against the rest of the surface, and among the new faces.
    for (size_t i = 0; i < nf; ++i) {
      const Eigen::Vector3d flo = X[i][0].cwiseMin(X[i][1]).cwiseMin(X[i][2]);
      const Eigen::Vector3d fhi = X[i][0].cwiseMax(X[i][1]).cwiseMax(X[i][2]);
      for (size_t j = i + 1; j < nf; ++j)
        if (faces_meet(faces[i], X[i].data(), faces[j], X[j].data())) return false;
      int c0[3], c1[3];
      cell_range(flo, fhi, c0, c1);
      ++query_;
      for (int z = c0[2]; z <= c1[2]; ++z)
        for (int y = c0[1]; y <= c1[1]; ++y)
          for (int x = c0[0]; x <= c1[0]; ++x)
            for (int f : hash_[static_cast<size_t>(x + cells_[0] * (y + static_cast<long>(cells_[1]) * z))]) {
              if (!face_alive_[static_cast<size_t>(f)] || face_mark_[static_cast<size_t>(f)]) continue;
              if (seen_.size() < F_.size()) seen_.resize(F_.size(), 0);
              if (seen_[static_cast<size_t>(f)] == query_) continue;
              seen_[static_cast<size_t>(f)] = query_;
              const auto& t = F_[static_cast<size_t>(f)];
              const std::array<Eigen::Vector3d, 3> Y = {P_[t[0]], P_[t[1]], P_[t[2]]};
              const Eigen::Vector3d glo = Y[0].cwiseMin(Y[1]).cwiseMin(Y[2]), ghi = Y[0].cwiseMax(Y[1]).cwiseMax(Y[2]);
              if ((glo.array() > fhi.array()).any() || (ghi.array() < flo.array()).any()) continue;
              if (faces_meet(faces[i], X[i].data(), t, Y.data())) return false;
            }
    }
    return true;
  }

  void apply_change(const std::vector<int>& old, const std::vector<std::array<int, 3>>& faces, int moved,
                    const Eigen::Vector3d& to) {
    std::vector<int> touched;
    for (int f : old) {
      face_alive_[static_cast<size_t>(f)] = 0;
      for (int k = 0; k < 3; ++k) touched.push_back(F_[static_cast<size_t>(f)][k]);
    }
    P_[static_cast<size_t>(moved)] = to;
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    for (int v : touched) {
      auto& l = vf_[static_cast<size_t>(v)];
      l.erase(std::remove_if(l.begin(), l.end(), [&](int f) { return !face_alive_[static_cast<size_t>(f)]; }), l.end());
    }
    for (const auto& t : faces) add_face(t);
    // Only the moved vertex's edges change cost; the others are re-checked when they come up.
    ++stamp_[static_cast<size_t>(moved)];
  }

  const ForbiddenVoxels& forb_;
  std::vector<Eigen::Vector3d> P_;
  std::vector<std::array<int, 3>> F_;
  std::vector<uint8_t> face_alive_, face_mark_, vertex_alive_;
  std::vector<std::vector<int>> vf_;
  std::vector<int> stamp_;
  std::vector<simplify_detail::Quadric> quadric_;
  long alive_vertices_ = 0;
  int cells_[3] = {1, 1, 1};
  std::vector<std::vector<int>> hash_;
  std::vector<unsigned> seen_;
  unsigned query_ = 0;
};

}  // namespace cagelab::cage_gen
