#pragma once
/// Per-vertex normals of a triangle mesh, for shading and for the normals a glTF file carries.
#include <Eigen/Core>
#include <cmath>

namespace cagelab {

/// Area-weighted unit vertex normals: each triangle adds its cross product (twice its area, along its
/// normal for counter-clockwise corners) to its three corners, and each sum is normalised.
///
///   V  #V×3 positions (double, or float for GPU arrays; any storage order, Eigen::Map included)
///   F  #F×3 zero-based triangle indices, all in range
///   returns N  #V×3, of V's scalar type, every row of unit length
///
/// A vertex whose triangles all have zero area, or that no triangle uses, or whose sum is not finite
/// (non-finite or overflowing positions) gets (0, 0, 1): shaders and glTF's NORMAL attribute need a
/// unit vector, and a zero one would shade black or be rejected.
template <class DerivedV, class DerivedF>
Eigen::Matrix<typename DerivedV::Scalar, Eigen::Dynamic, 3> vertex_normals(const Eigen::MatrixBase<DerivedV>& V,
                                                                           const Eigen::MatrixBase<DerivedF>& F) {
  using Scalar = typename DerivedV::Scalar;
  using Row = Eigen::Matrix<Scalar, 1, 3>;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 3> N = Eigen::Matrix<Scalar, Eigen::Dynamic, 3>::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Index a = static_cast<Eigen::Index>(F(f, 0)), b = static_cast<Eigen::Index>(F(f, 1)),
                       c = static_cast<Eigen::Index>(F(f, 2));
    const Row pa = V.row(a), u = Row(V.row(b)) - pa, v = Row(V.row(c)) - pa;
    const Row n(u(1) * v(2) - u(2) * v(1), u(2) * v(0) - u(0) * v(2), u(0) * v(1) - u(1) * v(0));
    N.row(a) += n;
    N.row(b) += n;
    N.row(c) += n;
  }
  for (Eigen::Index i = 0; i < N.rows(); ++i) {
    const Scalar len = N.row(i).norm();
    if (len > Scalar(0) && std::isfinite(len))
      N.row(i) /= len;
    else
      N.row(i) = Row(Scalar(0), Scalar(0), Scalar(1));
  }
  return N;
}

}  // namespace cagelab
