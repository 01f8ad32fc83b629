// The table of coordinate types: names parse back to their entries, and bind() computes every entry with
// the guarantees the entry states (partition of unity always; non-negativity, linear precision and
// interpolation on the cage exactly, to the grid's accuracy, or not claimed).
#include <set>
#include <sstream>
#include <string>

#include "cagelab/bind.h"
#include "cagelab/coord_types.h"
#include "cagelab/io/read_mesh.h"
#include "cagelab/weights_io.h"
#include "core/cage_fixtures.h"
#include "core/quad_fixtures.h"
#include "test_util.h"

using cagelab::Binding;
using cagelab::BindOptions;
using cagelab::CoordKind;
using cagelab::CoordType;
using cagelab::Holds;
using cagelab::Mesh;
using cagelab::Status;

TEST_CASE("coordinate table: tokens, aliases and labels are unique and parse back", "[coords]") {
  std::set<std::string> names, labels;
  for (const CoordType& t : cagelab::coord_types()) {
    CAPTURE(t.token);
    CHECK(names.insert(t.token).second);
    CHECK(labels.insert(t.label).second);
    CoordKind k = CoordKind::None;
    REQUIRE(cagelab::parse_coord_kind(t.token, k));
    CHECK(k == t.kind);
    CHECK(std::string(cagelab::coord_kind_name(t.kind)) == t.token);
    CHECK(std::string(cagelab::coord_kind_label(t.kind)) == t.label);
    CHECK(cagelab::find_coord_type(t.kind) == &t);
    CHECK(cagelab::coord_tokens().find(t.token) != std::string::npos);
    std::string aliases = t.aliases;
    for (size_t b = 0; b < aliases.size();) {
      const size_t e = std::min(aliases.find(' ', b), aliases.size());
      const std::string a = aliases.substr(b, e - b);
      b = e + 1;
      if (a.empty()) continue;
      CHECK(names.insert(a).second);
      CoordKind ka = CoordKind::None;
      CHECK(cagelab::parse_coord_kind(a, ka));
      CHECK(ka == t.kind);
    }
    // The grid types, and only they, take the grid.
    CHECK(t.takes(cagelab::CoordParamId::Grid) == t.on_grid);
  }
  CoordKind k = CoordKind::MeanValue;
  CHECK(cagelab::parse_coord_kind("none", k));
  CHECK(k == CoordKind::None);
  for (const char* bad : {"", "MVC", "mvc ", "green harmonic", "mean", "x"}) {
    CAPTURE(bad);
    CHECK_FALSE(cagelab::parse_coord_kind(bad, k));
  }
  CHECK(cagelab::find_coord_type(CoordKind::None) == nullptr);
  CHECK(std::string(cagelab::coord_kind_name(CoordKind::None)) == "none");
}

TEST_CASE("coordinate table: parameters are range-checked with their name", "[coords]") {
  const cagelab::CoordParam& g = cagelab::coord_param(cagelab::CoordParamId::Grid);
  CHECK(cagelab::check_coord_param(g.id, g.fallback).empty());
  CHECK(cagelab::check_coord_param(g.id, g.min).empty());
  CHECK(cagelab::check_coord_param(g.id, g.max).empty());
  CHECK_THAT(cagelab::check_coord_param(g.id, g.max + 1), Catch::Contains("grid") && Catch::Contains("out of range"));
  CHECK_FALSE(cagelab::check_coord_param(g.id, 33.5).empty());
  CHECK_FALSE(cagelab::check_coord_param(g.id, std::nan("")).empty());
  CHECK(cagelab::CoordParams().grid() == static_cast<int>(g.fallback));

  const Mesh cage = cagelab_test::box();
  const Mesh character{cagelab_test::points_inside(cage, 10), Eigen::MatrixXi(0, 3)};
  for (const CoordType& t : cagelab::coord_types()) {
    if (!t.takes(cagelab::CoordParamId::Grid)) continue;
    BindOptions o;
    o.params[cagelab::CoordParamId::Grid] = g.max * 2;
    Binding b;
    const Status s = cagelab::bind(character, cage, t.kind, b, {}, o);
    CHECK_FALSE(s.ok);
    CHECK_THAT(s.message, Catch::Contains("grid"));
    CHECK(b.vertex_count() == 0);
  }
}

namespace {

/// The grids of the grid types here: under AddressSanitizer (several times slower) coarser ones, on
/// the same code paths; the tolerances follow the cell.
#if defined(__SANITIZE_ADDRESS__)
constexpr int kGrid = 24, kOptimisedGrid = 16;
#else
constexpr int kGrid = 48, kOptimisedGrid = 24;
#endif

/// Bound of a property the table claims: tight for Exactly, the grid's accuracy for Approximately.
double tolerance(Holds h, double cell) { return h == Holds::Exactly ? 1e-9 : 0.75 * cell; }

}  // namespace

TEST_CASE("bind: every type of the table, with the guarantees its entry states", "[coords][deform]") {
  for (const auto& cc : cagelab_test::cages()) {
    const Mesh& cage = cc.cage;
    // Points well inside, and points on the cage: a vertex, an edge point and a face point of face 0.
    Eigen::MatrixXd X = cagelab_test::points_inside(cage, 40, 3);
    const Eigen::RowVector3d a = cage.V.row(cage.F(0, 0)), b = cage.V.row(cage.F(0, 1)), c = cage.V.row(cage.F(0, 2));
    const double bary[3][3] = {{1, 0, 0}, {0.5, 0.5, 0}, {0.2, 0.3, 0.5}};
    for (int i = 0; i < 3; ++i) X.row(i) = bary[i][0] * a + bary[i][1] * b + bary[i][2] * c;
    const Mesh character{X, Eigen::MatrixXi(0, 3)};
    for (const CoordType& t : cagelab::coord_types()) {
      CAPTURE(cc.name, t.token);
      BindOptions o;
      // The types optimised on the grid run tens of iterations per solve: a coarser grid keeps them quick.
      const bool optimised = t.kind == CoordKind::BoundedBiharmonic || t.kind == CoordKind::LocalBarycentric;
      const int grid = optimised ? kOptimisedGrid : kGrid;
      o.params[cagelab::CoordParamId::Grid] = grid;
      const double cell = (cage.V.colwise().maxCoeff() - cage.V.colwise().minCoeff()).maxCoeff() / grid;
      Binding bnd;
      const Status s = cagelab::bind(character, cage, t.kind, bnd, {}, o);
      REQUIRE(s.ok);
      CHECK(bnd.kind() == t.kind);
      REQUIRE(bnd.W().rows() == X.rows());
      REQUIRE(bnd.W().cols() == cagelab::vertex_columns(t.kind, cage));
      CHECK(bnd.Psi().rows() == (t.face_terms ? X.rows() : 0));
      CHECK(bnd.Psi().cols() == cagelab::face_columns(t.kind, cage));
      CHECK(bnd.W().allFinite());
      if (!t.face_terms) {  // partition of unity (Green's φ sum to 1 inside only; see test_green)
        const Eigen::VectorXd sums = bnd.W().rowwise().sum();
        CHECK((sums.array() - 1.0).abs().maxCoeff() < 1e-9);
      }
      if (t.non_negative != Holds::No) CHECK(bnd.W().minCoeff() >= -1e-12);
      if (t.linear_precision != Holds::No) {
        // At rest, and under a similarity of the cage (rotation, uniform scale, shift; Green coordinates
        // follow no more than that) the character follows.
        const Eigen::Matrix3d A =
            1.3 * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
        const Eigen::RowVector3d shift(0.3, -0.2, 0.5);
        const Eigen::MatrixXd posed = (cage.V * A.transpose()).rowwise() + shift;
        const Eigen::MatrixXd want = (X * A.transpose()).rowwise() + shift;
        const double tol = tolerance(t.linear_precision, cell) * 2.0;
        CHECK(cagelab_test::max_row_distance(bnd.deform(cage.V), X) < tolerance(t.linear_precision, cell));
        CHECK(cagelab_test::max_row_distance(bnd.deform(posed), want) < tol);
      }
      if (t.interpolating != Holds::No) {
        // On face 0 the weights are the face's barycentric coordinates.
        const double tol = t.interpolating == Holds::Exactly ? 1e-9 : 0.25;
        for (int i = 0; i < 3; ++i) {
          CAPTURE(i);
          Eigen::RowVectorXd want = Eigen::RowVectorXd::Zero(cage.V.rows());
          for (int k = 0; k < 3; ++k) want[cage.F(0, k)] += bary[i][k];
          CHECK((bnd.W().row(i) - want).cwiseAbs().maxCoeff() < tol);
        }
      }
    }
  }
}

TEST_CASE("bind: every type on cages of quads; weights files and drags reproduce the deformation",
          "[coords][deform][io]") {
  const std::vector<std::pair<const char*, Mesh>> cages = {
      {"twisted prism (2 triangles, 3 non-planar quads)", cagelab_test::quad_prism(0.5)},
      {"bumpy quad sphere", cagelab_test::quad_sphere(2, 1.0, 0.15)}};
  for (const auto& [name, cage] : cages) {
    Eigen::MatrixXd X = cagelab_test::points_inside(cage, 30, 7);
    const Mesh character{X, Eigen::MatrixXi(0, 3)};
    Eigen::MatrixXd posed = cage.V;
    for (Eigen::Index i = 0; i < posed.rows(); ++i)
      posed.row(i) += 0.1 * Eigen::RowVector3d(std::sin(3.0 * i), std::cos(i), 0.5);
    for (const CoordType& t : cagelab::coord_types()) {
      CAPTURE(name, t.token);
      BindOptions o;
      o.params[cagelab::CoordParamId::Grid] = 24;
      Binding b;
      const Status s = cagelab::bind(character, cage, t.kind, b, {}, o);
      REQUIRE(s.ok);
      REQUIRE(b.W().cols() == cagelab::vertex_columns(t.kind, cage));
      REQUIRE(b.Psi().cols() == cagelab::face_columns(t.kind, cage));
      CHECK(b.cage().Q == cage.Q);
      const Eigen::MatrixXd D = b.deform(posed);
      REQUIRE(D.rows() == X.rows());
      CHECK(D.allFinite());
      // Saved and read back for this cage (the file's width and --coords pick the layout): the same
      // deformation, bit for bit.
      std::ostringstream os;
      REQUIRE(cagelab::write_weights(os, "w.txt", b.W(), b.Psi()).ok);
      cagelab::WeightsFile wf;
      std::string text = os.str();
      REQUIRE(cagelab::io_detail::parse_weights(text, "w.txt", X.rows(), cage.vertex_count(),
                                                cagelab::weights_layouts(cage), wf, t.kind, 1)
                  .ok);
      CHECK(wf.kind == t.kind);
      Binding r;
      REQUIRE(Binding::from_weights(cage, t.kind, wf.W, wf.Psi, r, o.params).ok);
      CHECK(cagelab_test::bit_equal(r.deform(posed), D));
      // The viewer's pose: a full re-pose and a sequence of drags agree with the double deformation to
      // the float rounding of the weights.
      cagelab::PosedCharacter pose(b, 2);
      pose.set_pose(posed);
      const double diag = cagelab::bbox_diagonal(cage.V);
      CHECK(cagelab_test::max_row_distance(pose.vertices(), D) < 1e-5 * diag);
      pose.set_pose(cage.V);
      Eigen::MatrixXd C = cage.V;
      for (int j = 0; j < static_cast<int>(cage.vertex_count()); ++j) {
        C.row(j) = posed.row(j);
        pose.move_handles({j}, C);
      }
      CHECK(cagelab_test::max_row_distance(pose.vertices(), D) < 1e-5 * diag);
    }
  }
}

TEST_CASE("bind: the quad types refuse polygons of more than four corners; the others bind their fans", "[coords]") {
  Mesh cage;
  REQUIRE(cagelab::read_mesh(cagelab_test::test_data("bad/cage_pentagon.obj"), cage).ok);
  REQUIRE(cage.large_polygons == 2);
  const Mesh character{cagelab_test::points_inside(cage, 10, 5), Eigen::MatrixXi(0, 3)};
  for (const CoordType& t : cagelab::coord_types()) {
    CAPTURE(t.token);
    BindOptions o;
    o.params[cagelab::CoordParamId::Grid] = 16;
    Binding b;
    const Status s = cagelab::bind(character, cage, t.kind, b, {}, o);
    CHECK(s.ok != t.quads);
    if (t.quads) {
      CHECK_THAT(s.message, Catch::Contains("2 polygons of more than four corners"));
      CHECK(b.vertex_count() == 0);
    }
  }
}
