// Mirror symmetry (symmetry.h) and the posing tools' edits (pose_edit.h): plane detection on real
// characters, mirror partners, mirrored poses and edits, rotation about a pivot, soft selection.
#include <catch2/catch.hpp>
#include <cmath>

#include "cagelab/io/read_mesh.h"
#include "cagelab/pose_edit.h"
#include "cagelab/symmetry.h"
#include "test_skip.h"
#include "test_util.h"

using namespace cagelab;

namespace {

Mesh bundled(const char* name) {
  Mesh m;
  REQUIRE(read_mesh(std::string(CAGELAB_ASSETS) + "/" + name, m).ok);
  return m;
}

Eigen::Matrix3d rotation(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

}  // namespace

TEST_CASE("the bundled character and cage are symmetric about x = 0, vertex for vertex on the cage", "[symmetry]") {
  const Mesh character = bundled("character.obj"), cage = bundled("cage.obj");
  SymmetryReport r;
  REQUIRE(detect_mirror_plane(character.V, r).ok);
  CHECK(std::abs(r.plane.normal.dot(Eigen::Vector3d::UnitX())) == Approx(1.0).margin(1e-9));
  CHECK(std::abs(r.plane.offset) < 1e-3 * bbox_diagonal(character.V));
  CHECK(r.mean_error < 0.005);
  std::vector<int> partner;
  REQUIRE(mirror_partners(cage.V, r.plane, 0.01, partner).ok);
  REQUIRE(partner.size() == static_cast<size_t>(cage.vertex_count()));
  long on_plane = 0;
  for (size_t i = 0; i < partner.size(); ++i) {
    CHECK(partner[static_cast<size_t>(partner[i])] == static_cast<int>(i));  // an involution
    on_plane += partner[i] == static_cast<int>(i);
    if (partner[i] != static_cast<int>(i)) CHECK(cage.V(static_cast<long>(i), 0) * cage.V(partner[i], 0) < 0.0);
  }
  CHECK(on_plane < cage.vertex_count() / 2);  // most vertices have a partner on the other side
  // The rest cage is its own mirror image; mirroring twice gives the pose back.
  // (The plane is the character's, found to within its sampling: a few 1e-5 of the diagonal off x = 0.)
  CHECK(cagelab_test::max_abs(mirror_pose(cage.V, r.plane, partner) - cage.V) < 1e-4 * bbox_diagonal(cage.V));
  Eigen::MatrixXd posed = cage.V;
  posed.row(3) += Eigen::RowVector3d(0.1, 0.2, -0.05);
  const Eigen::MatrixXd once = mirror_pose(posed, r.plane, partner);
  CHECK(cagelab_test::max_abs(mirror_pose(once, r.plane, partner) - posed) < 1e-12);
  CHECK((once.row(partner[3]) - r.plane.reflect(posed.row(3))).norm() < 1e-12);
}

TEST_CASE("mirror planes of the shared characters, and a refusal on an asymmetric one", "[symmetry]") {
  if (!cagelab_test::have_shared_data()) CAGELAB_SKIP("no shared data (" << cagelab_test::shared_data() << ")");
  auto read = [](const std::string& rel) {
    Mesh m;
    REQUIRE(read_mesh(cagelab_test::shared_data(rel), m).ok);
    return m;
  };
  for (const char* rel : {"manhead/ManHead.obj", "spikybox/SpikyBox.obj"}) {
    INFO(rel);
    const Mesh m = read(rel);
    SymmetryReport r;
    const Status s = detect_mirror_plane(m.V, r);
    REQUIRE(s.ok);
    CHECK(std::abs(r.plane.normal[0]) == Approx(1.0).margin(1e-9));  // left ↔ right comes first
    CHECK(r.mean_error <= 0.005);
    CHECK(r.max_error <= 0.02);
  }
  // The arm (one arm, bent) has no mirror plane: refused, with the figures, and the report untouched.
  const Mesh arm = read("arm/arm.obj");
  SymmetryReport r;
  r.mean_error = -1.0;
  const Status s = detect_mirror_plane(arm.V, r);
  CHECK_FALSE(s.ok);
  CHECK(s.message.find("not symmetric") != std::string::npos);
  CHECK(r.mean_error == -1.0);
  // SpikyBox's cage is symmetric vertex for vertex about the character's plane.
  const Mesh box = read("spikybox/SpikyBox.obj"), box_cage = read("spikybox/SpikyBox_Cage.obj");
  SymmetryReport br;
  REQUIRE(detect_mirror_plane(box.V, br).ok);
  std::vector<int> partner;
  CHECK(mirror_partners(box_cage.V, br.plane, 0.01, partner).ok);
}

TEST_CASE("a cage that is not symmetric says which vertex has no partner", "[symmetry]") {
  Mesh cage = bundled("cage.obj");
  const MirrorPlane x{Eigen::Vector3d::UnitX(), 0.0};
  cage.V.row(10) += Eigen::RowVector3d(0.0, 0.1, 0.0) * bbox_diagonal(cage.V);
  std::vector<int> partner = {7};
  const Status s = mirror_partners(cage.V, x, 0.01, partner);
  REQUIRE_FALSE(s.ok);
  INFO(s.message);
  CHECK(s.message.find("no mirror partner") != std::string::npos);
  CHECK(s.message.find("x = 0") != std::string::npos);
  CHECK(partner == std::vector<int>{7});
  // Non-finite and empty input.
  Eigen::MatrixXd bad = cage.V;
  bad(0, 1) = std::nan("");
  SymmetryReport r;
  CHECK_FALSE(detect_mirror_plane(bad, r).ok);
  CHECK_FALSE(mirror_partners(bad, x, 0.01, partner).ok);
  CHECK_FALSE(detect_mirror_plane(Eigen::MatrixXd(0, 3), r).ok);
}

TEST_CASE("rotation about a pivot equals the closed form", "[pose_edit]") {
  Eigen::MatrixXd P(4, 3);
  P << 1, 0, 0, 0, 2, 0, -1, 1, 3, 0.5, -0.5, 0.25;
  const Eigen::RowVector3d c(0.3, -0.2, 0.7);
  const double t = 0.7;
  const Eigen::MatrixXd Q = apply_map(P, PoseMap::about(rotation(t, Eigen::Vector3d::UnitZ()), c));
  for (long i = 0; i < P.rows(); ++i) {
    const double x = P(i, 0) - c[0], y = P(i, 1) - c[1];
    const Eigen::RowVector3d expected(c[0] + std::cos(t) * x - std::sin(t) * y,
                                      c[1] + std::sin(t) * x + std::cos(t) * y, P(i, 2));
    CHECK((Q.row(i) - expected).norm() < 1e-14);
  }
  // The pivot stays; distances to it are kept; a translation moves every row by its shift.
  const PoseMap r = PoseMap::about(rotation(1.1, Eigen::Vector3d(1, 2, 3)), c);
  CHECK((r(c) - c).norm() < 1e-15);
  const Eigen::MatrixXd R = apply_map(P, r);
  for (long i = 0; i < P.rows(); ++i) CHECK((R.row(i) - c).norm() == Approx((P.row(i) - c).norm()).epsilon(1e-14));
  const Eigen::RowVector3d d(0.1, -0.2, 0.3);
  CHECK(cagelab_test::max_abs(apply_map(P, PoseMap::translation(d)) - (P.rowwise() + d)) < 1e-15);
  // Mirrored: reflecting, mapping and reflecting back equals the mirrored map.
  const MirrorPlane plane{Eigen::Vector3d(1, 1, 0).normalized(), 0.2};
  const PoseMap m = r.mirrored(plane);
  for (long i = 0; i < P.rows(); ++i) CHECK((m(P.row(i)) - plane.reflect(r(plane.reflect(P.row(i))))).norm() < 1e-14);
}

TEST_CASE("soft selection: the selection moves fully, neighbours less with distance, far vertices not", "[pose_edit]") {
  Eigen::MatrixXd P(6, 3);
  P << 0, 0, 0, 0.25, 0, 0, 0.5, 0, 0, 0.75, 0, 0, 1.0, 0, 0, 3.0, 0, 0;
  const Eigen::VectorXd w = falloff_weights(P, {0}, 1.0);
  CHECK(w[0] == 1.0);
  for (int i = 1; i < 4; ++i) CHECK(w[i] < w[i - 1]);
  CHECK(w[2] == Approx(std::pow(1.0 - 0.25, 2)));
  CHECK(w[4] == 0.0);
  CHECK(w[5] == 0.0);
  CHECK(falloff_weights(P, {0}, 0.0).sum() == 1.0);  // no radius: the selection alone
  const Eigen::RowVector3d d(0.0, 1.0, 0.0);
  const Eigen::MatrixXd moved = apply_weighted(P, w, PoseMap::translation(d));
  for (long i = 0; i < P.rows(); ++i) CHECK((moved.row(i) - P.row(i) - w[i] * d).norm() < 1e-15);
}

TEST_CASE("a mirrored edit equals the edit applied twice by hand", "[pose_edit][symmetry]") {
  const Mesh cage = bundled("cage.obj");
  const MirrorPlane x{Eigen::Vector3d::UnitX(), 0.0};
  std::vector<int> partner;
  REQUIRE(mirror_partners(cage.V, x, 0.01, partner).ok);
  // The left paw's vertices (largest x).
  std::vector<int> left;
  const double reach = cage.V.col(0).maxCoeff();
  for (long i = 0; i < cage.vertex_count(); ++i)
    if (cage.V(i, 0) > 0.8 * reach) left.push_back(static_cast<int>(i));
  REQUIRE(left.size() >= 3);
  const PoseMap map =
      PoseMap::about(rotation(0.6, Eigen::Vector3d(0.2, 0.3, 1.0)), Eigen::RowVector3d(0.6 * reach, 1.4, 0));
  for (double radius : {0.0, 0.3}) {
    INFO("falloff " << radius);
    const Eigen::VectorXd w = falloff_weights(cage.V, left, radius);
    const Eigen::MatrixXd mirrored = apply_mirrored(cage.V, w, map, x, partner);
    // By hand: the edit on the left, then the reflected edit about the reflected pivot on the
    // partners of the left, with their own falloff.
    Eigen::MatrixXd by_hand = apply_weighted(cage.V, w, map);
    std::vector<int> right;
    for (int i : left) right.push_back(partner[static_cast<size_t>(i)]);
    const Eigen::VectorXd w_right = falloff_weights(cage.V, right, radius);
    by_hand = apply_weighted(by_hand, w_right, map.mirrored(x));
    CHECK(cagelab_test::max_abs(mirrored - by_hand) < 1e-12);
    // The result is its own mirror image: the edit is symmetric.
    CHECK(cagelab_test::max_abs(mirror_pose(mirrored, x, partner) - mirrored) < 1e-9);
    CHECK(cagelab_test::max_abs(mirrored - cage.V) > 0.05);
  }
}
