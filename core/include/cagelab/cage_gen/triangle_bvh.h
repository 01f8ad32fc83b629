#pragma once
/// A bounding volume hierarchy of axis-aligned boxes over the triangles of a mesh (V #V×3, F #F×3):
/// which triangles may meet a given triangle or box, and the distance from a point to the mesh.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "../closest_point.h"

namespace cagelab::cage_gen {

struct Box3 {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  void add(const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void add(const Box3& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  bool overlaps(const Box3& b) const {
    return (lo.array() <= b.hi.array()).all() && (b.lo.array() <= hi.array()).all();
  }
  /// Squared distance from p to the box (0 inside).
  double distance2(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
    return d.squaredNorm();
  }
};

/// Whether the closed triangle (a, b, c) meets the closed box [lo, hi] (separating axis test of
/// Akenine-Möller, 2001), made conservative by `pad` (the box grows by it on every side).
inline bool triangle_meets_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                               const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double pad) {
  const Eigen::Vector3d centre = 0.5 * (lo + hi), half = 0.5 * (hi - lo) + Eigen::Vector3d::Constant(pad);
  const Eigen::Vector3d v0 = a - centre, v1 = b - centre, v2 = c - centre;
  for (int k = 0; k < 3; ++k) {
    const double mn = std::min({v0(k), v1(k), v2(k)}), mx = std::max({v0(k), v1(k), v2(k)});
    if (mn > half(k) || mx < -half(k)) return false;
  }
  const Eigen::Vector3d e[3] = {v1 - v0, v2 - v1, v0 - v2};
  const Eigen::Vector3d n = e[0].cross(e[1]);
  {
    const double r = half.dot(n.cwiseAbs()), s = n.dot(v0);
    if (s > r || s < -r) return false;
  }
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d axis = Eigen::Vector3d::Zero();
      axis(k) = 1.0;
      axis = axis.cross(e[i]);
      const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
      const double r = half.dot(axis.cwiseAbs());
      const double mn = std::min({p0, p1, p2}), mx = std::max({p0, p1, p2});
      // Rounding in the projections: widen by a relative margin so the test stays conservative.
      const double slack = 1e-12 * (std::abs(mn) + std::abs(mx) + r);
      if (mn > r + slack || mx < -r - slack) return false;
    }
  return true;
}

/// The hierarchy over the triangles of (V, F). It keeps references to V and F: they must outlive it.
class TriangleBvh {
 public:
  TriangleBvh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) : V_(V), F_(F) {
    const long nf = F.rows();
    order_.resize(static_cast<size_t>(nf));
    std::vector<Box3> boxes(static_cast<size_t>(nf));
    std::vector<Eigen::Vector3d> centres(static_cast<size_t>(nf));
    for (long f = 0; f < nf; ++f) {
      order_[static_cast<size_t>(f)] = static_cast<int>(f);
      Box3 b;
      for (int k = 0; k < 3; ++k) b.add(V.row(F(f, k)).transpose());
      boxes[static_cast<size_t>(f)] = b;
      centres[static_cast<size_t>(f)] = 0.5 * (b.lo + b.hi);
    }
    nodes_.reserve(static_cast<size_t>(4 * nf / kLeaf + 2));
    if (nf > 0) {
      nodes_.push_back(Node());
      build(0, 0, static_cast<int>(nf), boxes, centres);
    }
  }

  const Eigen::MatrixXd& V() const { return V_; }
  const Eigen::MatrixXi& F() const { return F_; }

  /// Calls fn(f) for every triangle f whose box overlaps a node path accepted by `accept(box)`;
  /// fn returns false to stop. Returns false when stopped.
  template <class Accept, class Fn>
  bool visit(const Accept& accept, const Fn& fn) const {
    if (nodes_.empty()) return true;
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[static_cast<size_t>(stack[--top])];
      if (!accept(n.box)) continue;
      if (n.count > 0) {
        for (int i = n.first; i < n.first + n.count; ++i)
          if (!fn(order_[static_cast<size_t>(i)])) return false;
      } else {
        stack[top++] = n.first;
        stack[top++] = n.first + 1;
      }
    }
    return true;
  }

  /// Triangles whose box meets triangle (a, b, c) (padded by `pad`): fn(f) for each, false to stop.
  template <class Fn>
  bool near_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, double pad,
                     const Fn& fn) const {
    return visit([&](const Box3& box) { return triangle_meets_box(a, b, c, box.lo, box.hi, pad); }, fn);
  }

  /// Squared distance from p to the mesh (infinity when it has no triangles), below `bound2` only.
  double distance2(const Eigen::Vector3d& p, double bound2 = std::numeric_limits<double>::infinity()) const {
    double best = bound2;
    if (nodes_.empty()) return best;
    struct Item {
      double d;
      int node;
    };
    Item stack[128];
    int top = 0;
    stack[top++] = {nodes_[0].box.distance2(p), 0};
    while (top > 0) {
      const Item it = stack[--top];
      if (it.d >= best) continue;
      const Node& n = nodes_[static_cast<size_t>(it.node)];
      if (n.count > 0) {
        for (int i = n.first; i < n.first + n.count; ++i) {
          const int f = order_[static_cast<size_t>(i)];
          double bary[3];
          const double d = closest_point_on_triangle(p, V_.row(F_(f, 0)).transpose(), V_.row(F_(f, 1)).transpose(),
                                                     V_.row(F_(f, 2)).transpose(), bary);
          best = std::min(best, d);
        }
      } else {
        const double d0 = nodes_[static_cast<size_t>(n.first)].box.distance2(p);
        const double d1 = nodes_[static_cast<size_t>(n.first + 1)].box.distance2(p);
        // Nearer child on top of the stack.
        if (d0 < d1) {
          stack[top++] = {d1, n.first + 1};
          stack[top++] = {d0, n.first};
        } else {
          stack[top++] = {d0, n.first};
          stack[top++] = {d1, n.first + 1};
        }
      }
    }
    return best;
  }

 private:
  static constexpr int kLeaf = 4;
  struct Node {
    Box3 box;
    int first = 0;  // leaf: first index in order_; inner: index of the first child
    int count = 0;  // leaf: number of triangles; inner: 0
  };

  // Fills node `slot` with the triangles order_[begin, end); its two children go next to each other.
  void build(int slot, int begin, int end, const std::vector<Box3>& boxes,
             const std::vector<Eigen::Vector3d>& centres) {
    Box3 box, cbox;
    for (int i = begin; i < end; ++i) {
      box.add(boxes[static_cast<size_t>(order_[static_cast<size_t>(i)])]);
      cbox.add(centres[static_cast<size_t>(order_[static_cast<size_t>(i)])]);
    }
    nodes_[static_cast<size_t>(slot)].box = box;
    if (end - begin <= kLeaf) {
      nodes_[static_cast<size_t>(slot)].first = begin;
      nodes_[static_cast<size_t>(slot)].count = end - begin;
      return;
    }
    int axis = 0;
    const Eigen::Vector3d ext = cbox.hi - cbox.lo;
    if (ext(1) > ext(axis)) axis = 1;
    if (ext(2) > ext(axis)) axis = 2;
    const int mid = (begin + end) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end, [&](int x, int y) {
      return centres[static_cast<size_t>(x)](axis) < centres[static_cast<size_t>(y)](axis);
    });
    const int children = static_cast<int>(nodes_.size());
    nodes_.push_back(Node());
    nodes_.push_back(Node());
    nodes_[static_cast<size_t>(slot)].first = children;
    nodes_[static_cast<size_t>(slot)].count = 0;
    build(children, begin, mid, boxes, centres);
    build(children + 1, mid, end, boxes, centres);
  }

  const Eigen::MatrixXd& V_;
  const Eigen::MatrixXi& F_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace cagelab::cage_gen
