#include <catch2/catch.hpp>
#include <cstdint>
#include <limits>
#include <vector>

#include "cagelab/normals.h"

using cagelab::vertex_normals;

namespace {

// A unit cube, counter-clockwise seen from outside: each corner's normal is the normalised sum of its
// three faces' normals, weighted by area (the two triangles of a face are equal).
void unit_cube(Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  V.resize(8, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1;
  F.resize(12, 3);
  F << 0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 2, 3, 7, 2, 7, 6, 1, 2, 6, 1, 6, 5, 0, 4, 7, 0, 7, 3;
}

}  // namespace

TEST_CASE("vertex normals: a flat triangle's corners get its unit normal", "[mesh]") {
  Eigen::MatrixXd V(3, 3);
  V << 0, 0, 0, 2, 0, 0, 0, 3, 0;
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 2;
  const Eigen::MatrixXd N = vertex_normals(V, F);
  REQUIRE(N.rows() == 3);
  for (int i = 0; i < 3; ++i) CHECK((N.row(i) - Eigen::RowVector3d(0, 0, 1)).norm() == Approx(0).margin(1e-15));
  // Clockwise corners face the other way.
  F << 0, 2, 1;
  CHECK((vertex_normals(V, F).row(0) - Eigen::RowVector3d(0, 0, -1)).norm() == Approx(0).margin(1e-15));
}

TEST_CASE("vertex normals: a cube's corners point along the diagonals, outward", "[mesh]") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  unit_cube(V, F);
  const Eigen::MatrixXd N = vertex_normals(V, F);
  REQUIRE(N.rows() == 8);
  const Eigen::RowVector3d centre(0.5, 0.5, 0.5);
  for (int i = 0; i < 8; ++i) {
    INFO("vertex " << i);
    CHECK(N.row(i).norm() == Approx(1).epsilon(1e-15));
    // A corner lies in one or two triangles of each of its three faces: its normal leans towards the
    // outward diagonal without lying on it.
    CHECK(N.row(i).dot((V.row(i) - centre).normalized()) > 0.8);
  }
}

TEST_CASE("vertex normals: faces are weighted by their area", "[mesh]") {
  // Vertex 0 is shared by a large triangle in the z = 0 plane and a small one in the x = 0 plane.
  Eigen::MatrixXd V(5, 3);
  V << 0, 0, 0, 4, 0, 0, 0, 4, 0, 0, 0, 1, 0, 1, 0;
  Eigen::MatrixXi F(2, 3);
  F << 0, 1, 2, 0, 4, 3;  // normals +z (area 8) and +x (area 0.5)
  const Eigen::MatrixXd N = vertex_normals(V, F);
  const Eigen::RowVector3d expected = Eigen::RowVector3d(1, 0, 16).normalized();
  CHECK((N.row(0) - expected).norm() == Approx(0).margin(1e-15));
}

TEST_CASE("vertex normals: zero-area faces and unused vertices get (0, 0, 1)", "[mesh]") {
  Eigen::MatrixXd V(7, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0,  // a proper triangle
      5, 5, 5, 6, 6, 6, 7, 7, 7,   // three collinear points
      9, 9, 9;                     // used by no face
  Eigen::MatrixXi F(3, 3);
  F << 0, 1, 2, 3, 4, 5, 3, 3, 3;  // a triangle, a collinear one and one with a repeated corner
  const Eigen::MatrixXd N = vertex_normals(V, F);
  for (int i = 0; i < 3; ++i) CHECK((N.row(i) - Eigen::RowVector3d(0, 0, 1)).norm() == Approx(0).margin(1e-15));
  for (int i = 3; i < 7; ++i) {
    INFO("vertex " << i);
    CHECK(N.row(i) == Eigen::RowVector3d(0, 0, 1));
  }
  // A zero-area face next to a proper one leaves the proper normal unchanged.
  Eigen::MatrixXi G(2, 3);
  G << 0, 2, 1, 0, 1, 1;
  CHECK((vertex_normals(V, G).row(0) - Eigen::RowVector3d(0, 0, -1)).norm() == Approx(0).margin(1e-15));
}

TEST_CASE("vertex normals: non-finite positions give (0, 0, 1), never NaN", "[mesh]") {
  Eigen::MatrixXd V(3, 3);
  V << 0, 0, 0, std::numeric_limits<double>::infinity(), 0, 0, 0, 1, 0;
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 2;
  const Eigen::MatrixXd N = vertex_normals(V, F);
  REQUIRE(N.allFinite());
  for (int i = 0; i < 3; ++i) CHECK(N.row(i) == Eigen::RowVector3d(0, 0, 1));
  V(1, 0) = std::numeric_limits<double>::quiet_NaN();
  CHECK(vertex_normals(V, F).allFinite());
}

TEST_CASE("vertex normals: float positions and unsigned indices mapped from flat arrays", "[mesh]") {
  // The renderer's layout: xyz floats vertex after vertex and a flat triangle list.
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  unit_cube(V, F);
  std::vector<float> P;
  std::vector<std::uint32_t> T;
  for (int i = 0; i < 8; ++i)
    for (int c = 0; c < 3; ++c) P.push_back(static_cast<float>(V(i, c)));
  for (int f = 0; f < 12; ++f)
    for (int c = 0; c < 3; ++c) T.push_back(static_cast<std::uint32_t>(F(f, c)));
  using Rows = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
  using Triangles = Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const Eigen::Matrix<float, Eigen::Dynamic, 3> Nf =
      vertex_normals(Eigen::Map<const Rows>(P.data(), 8, 3), Eigen::Map<const Triangles>(T.data(), 12, 3));
  const Eigen::MatrixXd Nd = vertex_normals(V, F);
  CHECK((Nf.cast<double>() - Nd).cwiseAbs().maxCoeff() < 1e-6);
}
