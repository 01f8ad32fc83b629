// Mesh helpers: bounding boxes of one or two point sets, and the diagonal they share with bbox_diagonal.
#include <catch2/catch.hpp>

#include "cagelab/mesh.h"

using cagelab::bbox_diagonal;
using cagelab::bounding_box;
using cagelab::BoundingBox;

TEST_CASE("bounding_box of a point set holds its extreme coordinates", "[mesh]") {
  Eigen::MatrixXd V(3, 3);
  V << 1, -2, 3,   //
      -4, 5, 0.5,  //
      2, 0, -6;
  const BoundingBox b = bounding_box(V);
  REQUIRE_FALSE(b.empty());
  CHECK(b.min == Eigen::RowVector3d(-4, -2, -6));
  CHECK(b.max == Eigen::RowVector3d(2, 5, 3));
  CHECK(b.centre() == Eigen::RowVector3d(-1, 1.5, -1.5));
  CHECK(b.diagonal() == bbox_diagonal(V));
}

TEST_CASE("bounding_box of two point sets is their union", "[mesh]") {
  Eigen::MatrixXd A(2, 3), B(2, 3);
  A << 0, 0, 0,  //
      1, 1, 1;
  B << -1, 0.5, 0.5,  //
      0.5, 0.5, 3;
  const BoundingBox b = bounding_box(A, B);
  CHECK(b.min == Eigen::RowVector3d(-1, 0, 0));
  CHECK(b.max == Eigen::RowVector3d(1, 1, 3));
  Eigen::MatrixXd AB(4, 3);
  AB << A, B;
  CHECK(b.diagonal() == bbox_diagonal(AB));
  // Extending one set by the other gives the same box as the two-set call.
  BoundingBox c = bounding_box(B);
  c.extend(A);
  CHECK(c.min == b.min);
  CHECK(c.max == b.max);
}

TEST_CASE("an empty point set gives an empty box that the other set fills", "[mesh]") {
  const Eigen::MatrixXd none(0, 3);
  const BoundingBox e = bounding_box(none);
  CHECK(e.empty());
  CHECK(e.diagonal() == 0.0);
  CHECK(bbox_diagonal(none) == 0.0);
  Eigen::MatrixXd P(1, 3);
  P << 2, 3, 4;
  const BoundingBox one = bounding_box(none, P);
  REQUIRE_FALSE(one.empty());  // a single point: min == max
  CHECK(one.min == P.row(0));
  CHECK(one.max == P.row(0));
  CHECK(one.diagonal() == 0.0);
  CHECK(bounding_box(P, none).min == one.min);
}
