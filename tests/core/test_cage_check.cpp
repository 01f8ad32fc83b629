// Cage checks: topology and orientation of hand-made and real cages, winding numbers, and the count
// of character vertices outside a cage.
#include <map>
#include <random>

#include "cagelab/cage_check.h"
#include "core/quad_fixtures.h"
#include "cagelab/io/read_mesh.h"
#include "test_util.h"

using cagelab::CageOrientation;
using cagelab::CageReport;
using cagelab::Mesh;

namespace {

Mesh load(const std::string& path) {
  Mesh m;
  const cagelab::Status s = cagelab::read_mesh(path, m);
  INFO(s.message);
  REQUIRE(s.ok);
  return m;
}

Mesh tetrahedron() {
  Mesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.F.resize(4, 3);
  m.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return m;
}

Mesh cube() { return load(cagelab_test::test_data("cube_quads.obj")); }

/// Unit icosphere subdivided `level` times (20 · 4^level faces), outward.
Mesh icosphere(int level) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::RowVector3d> V = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                                       {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::RowVector3i> F = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& v : V) v.normalize();
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> mid;
    std::vector<Eigen::RowVector3i> F2;
    auto m = [&](int a, int b) {
      const auto k = std::minmax(a, b);
      auto it = mid.find(k);
      if (it != mid.end()) return it->second;
      V.push_back((V[static_cast<size_t>(a)] + V[static_cast<size_t>(b)]).normalized());
      return mid[k] = static_cast<int>(V.size()) - 1;
    };
    for (auto& f : F) {
      const int a = m(f[0], f[1]), b = m(f[1], f[2]), c = m(f[2], f[0]);
      F2.push_back({f[0], a, c});
      F2.push_back({f[1], b, a});
      F2.push_back({f[2], c, b});
      F2.push_back({a, b, c});
    }
    F = F2;
  }
  Mesh M;
  M.V.resize(static_cast<long>(V.size()), 3);
  M.F.resize(static_cast<long>(F.size()), 3);
  for (size_t i = 0; i < V.size(); ++i) M.V.row(static_cast<long>(i)) = V[i];
  for (size_t i = 0; i < F.size(); ++i) M.F.row(static_cast<long>(i)) = F[i];
  return M;
}

void check_good(const CageReport& r) {
  INFO(cagelab::cage_report_summary(r));
  CHECK(r.closed);
  CHECK(r.manifold);
  CHECK(r.consistently_oriented);
  CHECK(r.orientation == CageOrientation::Outward);
  CHECK(r.boundary_edges == 0);
  CHECK(r.degenerate_faces == 0);
  CHECK(r.ok());
}

}  // namespace

TEST_CASE("cage check: tetrahedron and cube are closed, manifold and outward", "[coords]") {
  const Mesh t = tetrahedron();
  const CageReport rt = cagelab::check_cage(t);
  check_good(rt);
  CHECK(rt.edges == 6);
  CHECK(rt.signed_volume == Approx(1.0 / 6));
  const CageReport rc = cagelab::check_cage(cube());
  check_good(rc);
  // The cube is written as quads: the checks count its 6 quads and 12 edges, not 12 triangles and 18.
  CHECK(rc.quads == 6);
  CHECK(rc.faces == 6);
  CHECK(rc.edges == 12);
  CHECK(rc.signed_volume == Approx(1.0));
  CHECK(cagelab::cage_report_summary(rc) ==
        "8 vertices, 6 faces (6 quads, 0 triangles): closed, manifold, consistently oriented, outward");
  Mesh tri = cube();
  cagelab::forget_quads(tri);
  const CageReport rt2 = cagelab::check_cage(tri);
  CHECK(rt2.faces == 12);
  CHECK(rt2.edges == 18);
}

TEST_CASE("cage check: a cube with a hole is open", "[coords]") {
  const CageReport r = cagelab::check_cage(load(cagelab_test::test_data("bad/cage_open.obj")));
  CHECK_FALSE(r.closed);
  CHECK(r.boundary_edges == 4);
  CHECK(r.manifold);
  CHECK(r.consistently_oriented);
  CHECK_FALSE(r.ok());
  CHECK_THAT(cagelab::cage_report_summary(r), Catch::Contains("open (4 boundary edges)"));
}

TEST_CASE("cage check: an inverted cube is inward until flipped", "[coords]") {
  Mesh m = load(cagelab_test::test_data("bad/cage_inverted.obj"));
  CageReport r = cagelab::check_cage(m);
  CHECK(r.closed);
  CHECK(r.consistently_oriented);
  CHECK(r.orientation == CageOrientation::Inward);
  CHECK(r.signed_volume == Approx(-1.0));
  CHECK_FALSE(r.ok());
  CHECK_THAT(cagelab::cage_report_summary(r), Catch::Contains("inward"));
  cagelab::flip_orientation(m);
  check_good(cagelab::check_cage(m));
  CHECK(cagelab::quad_layout_error(m).empty());
}

TEST_CASE("cage check: cages of triangles and quads are checked as polygons", "[coords]") {
  for (Mesh m : {cagelab_test::quad_prism(0.4), cagelab_test::quad_sphere(3, 1.0, 0.2)}) {
    const Mesh before = m;
    const CageReport r = cagelab::check_cage(m);
    check_good(r);
    CHECK(r.quads == m.quad_count());
    CHECK(r.faces == m.face_count() - m.quad_count());
    CHECK(2 * r.edges == 3 * (r.faces - r.quads) + 4 * r.quads);  // closed: each edge in two polygons
    cagelab::flip_orientation(m);
    CHECK(cagelab::quad_layout_error(m).empty());
    const CageReport f = cagelab::check_cage(m);
    CHECK(f.orientation == CageOrientation::Inward);
    CHECK(f.quads == r.quads);
    for (Eigen::Index q = 0; q < m.Q.rows(); ++q)  // (a, b, c, d) -> (a, d, c, b)
      CHECK(m.Q.row(q) == Eigen::RowVector4i(before.Q(q, 0), before.Q(q, 3), before.Q(q, 2), before.Q(q, 1)));
    cagelab::flip_orientation(m);
    CHECK(m.F == before.F);
    CHECK(m.Q == before.Q);
  }
  // A quad whose corners do not match its triangles is not counted as a quad.
  Mesh bad = cagelab_test::quad_prism();
  bad.Q(0, 2) = bad.Q(0, 3);
  CHECK_FALSE(cagelab::quad_layout_error(bad).empty());
  CHECK(cagelab::check_cage(bad).quads == 0);
}

TEST_CASE("cage check: one face wound the wrong way is inconsistent", "[coords]") {
  const CageReport r = cagelab::check_cage(load(cagelab_test::test_data("bad/cage_inconsistent.obj")));
  CHECK(r.closed);
  CHECK_FALSE(r.consistently_oriented);
  CHECK(r.inconsistent_edges == 4);  // the quad's four outer edges
  CHECK(r.orientation == CageOrientation::Unknown);
  CHECK_FALSE(r.ok());
}

TEST_CASE("cage check: non-manifold vertices and edges", "[coords]") {
  const CageReport bow = cagelab::check_cage(load(cagelab_test::test_data("bad/cage_non_manifold.obj")));
  CHECK(bow.closed);
  CHECK_FALSE(bow.manifold);
  CHECK(bow.non_manifold_vertices == 1);
  CHECK(bow.non_manifold_edges == 0);
  CHECK_FALSE(bow.ok());

  Mesh fin = tetrahedron();  // a third face on edge (0, 1)
  fin.V.conservativeResize(5, 3);
  fin.V.row(4) << 0.5, -1, 0.5;
  fin.F.conservativeResize(5, 3);
  fin.F.row(4) << 0, 1, 4;
  const CageReport r = cagelab::check_cage(fin);
  CHECK(r.non_manifold_edges == 1);
  CHECK(r.boundary_edges == 2);
  CHECK_FALSE(r.closed);
  CHECK_FALSE(r.manifold);
  CHECK_FALSE(r.consistently_oriented);
}

TEST_CASE("cage check: degenerate faces relative to the size", "[coords]") {
  for (double scale : {1e-3, 1.0, 1e3}) {
    Mesh m = tetrahedron();
    m.V *= scale;
    CHECK(cagelab::check_cage(m).degenerate_faces == 0);
    m.V.conservativeResize(6, 3);
    m.V.row(4) = 0.5 * (m.V.row(1) + m.V.row(2));  // on an edge: a sliver of zero area
    m.V.row(5) = m.V.row(1);
    m.F.conservativeResize(6, 3);
    m.F.row(4) << 1, 2, 4;
    m.F.row(5) << 0, 0, 3;  // repeated corner
    CHECK(cagelab::check_cage(m).degenerate_faces == 2);
  }
  CHECK(cagelab::check_cage(Mesh()).faces == 0);
  CHECK_FALSE(cagelab::check_cage(Mesh()).ok());
}

TEST_CASE("winding number: inside, outside, open and inverted", "[coords]") {
  const Mesh c = cube();
  const Eigen::RowVector3d centre(0.5, 0.5, 0.5);
  CHECK(cagelab::winding_number(c.V, c.F, centre) == Approx(1.0).margin(1e-12));
  CHECK(cagelab::winding_number(c.V, c.F, Eigen::RowVector3d(0.01, 0.99, 0.5)) == Approx(1.0).margin(1e-12));
  CHECK(cagelab::winding_number(c.V, c.F, Eigen::RowVector3d(1.5, 0.5, 0.5)) == Approx(0.0).margin(1e-12));
  CHECK(cagelab::winding_number(c.V, c.F, Eigen::RowVector3d(-1e6, 3e6, 2)) == Approx(0.0).margin(1e-12));
  // With one face missing, the centre sees 5/6 of the sphere.
  const Mesh open = load(cagelab_test::test_data("bad/cage_open.obj"));
  CHECK(cagelab::winding_number(open.V, open.F, centre) == Approx(5.0 / 6.0).margin(1e-12));
  const Mesh inv = load(cagelab_test::test_data("bad/cage_inverted.obj"));
  CHECK(cagelab::winding_number(inv.V, inv.F, centre) == Approx(-1.0).margin(1e-12));
}

TEST_CASE("count_outside: agrees with the exact winding number, near the surface too", "[coords]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.2, 1.2);
  const Mesh c = cube();
  const Mesh sphere = icosphere(2);
  Eigen::MatrixXd P(2000, 3);
  for (long i = 0; i < P.rows(); ++i) P.row(i) << u(rng), u(rng), u(rng);
  // Points on the cube's face planes, edges and corners, and just off them, where rays graze edges.
  for (long i = 0; i < 300; ++i) {
    const double a = std::round(u(rng) * 4) / 4, b = std::round(u(rng) * 4) / 4;
    const double off = (i % 3 - 1) * 1e-9;
    P.row(i) << a + off, b, (i % 2) + off;
  }
  for (const Mesh* cage : {&c, &sphere}) {
    const double tol = 1e-10 * std::sqrt(3.0) * (cage == &c ? 1.0 : 2.0);  // bbox diagonals: unit cube, unit sphere
    auto on_surface = [&](long i) {
      for (long f = 0; f < cage->F.rows(); ++f)
        if (cagelab::cage_detail::point_triangle_distance2(P.row(i), cage->V.row(cage->F(f, 0)),
                                                           cage->V.row(cage->F(f, 1)),
                                                           cage->V.row(cage->F(f, 2))) <= tol * tol)
          return true;
      return false;
    };
    std::vector<int> expect_idx;
    for (long i = 0; i < P.rows(); ++i)
      if (cagelab::winding_number(cage->V, cage->F, P.row(i)) < 0.5 && !on_surface(i))
        expect_idx.push_back(static_cast<int>(i));
    for (int threads : {1, 2}) {
      std::vector<int> out;
      const long n = cagelab::count_outside(P, *cage, &out, threads);
      CHECK(n == static_cast<long>(expect_idx.size()));
      CHECK(out == expect_idx);
    }
  }
  // Open cages use the solid-angle sum (points off the surface only: on it the answer is "inside").
  const Mesh open = load(cagelab_test::test_data("bad/cage_open.obj"));
  const Eigen::MatrixXd Q = P.bottomRows(P.rows() - 300);
  long expect = 0;
  for (long i = 0; i < Q.rows(); ++i) expect += cagelab::winding_number(open.V, open.F, Q.row(i)) < 0.5;
  CHECK(cagelab::count_outside(Q, open) == expect);
}

TEST_CASE("count_outside: points on the cage surface are inside", "[coords]") {
  for (const Mesh& cage : {cube(), icosphere(2), load(cagelab_test::test_data("bad/cage_open.obj"))}) {
    const long nf = cage.F.rows();
    Eigen::MatrixXd P(cage.V.rows() + 2 * nf, 3);
    P.topRows(cage.V.rows()) = cage.V;  // on every vertex
    for (long f = 0; f < nf; ++f) {
      const Eigen::RowVector3d a = cage.V.row(cage.F(f, 0)), b = cage.V.row(cage.F(f, 1)), c = cage.V.row(cage.F(f, 2));
      P.row(cage.V.rows() + 2 * f) = (a + b + c) / 3;        // on every face
      P.row(cage.V.rows() + 2 * f + 1) = 0.3 * a + 0.7 * b;  // on every edge
    }
    CHECK(cagelab::count_outside(P, cage) == 0);
  }
  // On a face of a closed cage the winding number is 1/2.
  CHECK(cagelab::winding_number(cube().V, cube().F, Eigen::RowVector3d(0.3, 0.6, 0)) == Approx(0.5).margin(1e-12));
  // Just off the surface, outside, is outside.
  Eigen::MatrixXd out(2, 3);
  out << 0.3, 0.6, -1e-7, 1 + 1e-8, 0.5, 0.5;
  CHECK(cagelab::count_outside(out, cube()) == 2);
}

TEST_CASE("count_outside: a cage too small leaves the corners out", "[coords]") {
  const Mesh small = load(cagelab_test::test_data("bad/cage_too_small.obj"));
  std::vector<int> out;
  CHECK(cagelab::count_outside(cube().V, small, &out) == 8);
  CHECK(out.size() == 8);
  Eigen::MatrixXd inside(1, 3);
  inside << 0.5, 0.5, 0.5;
  CHECK(cagelab::count_outside(inside, small) == 0);
  Mesh broken = small;
  broken.F(0, 0) = 99;  // invalid cage: nothing is inside it
  CHECK(cagelab::count_outside(inside, broken) == 1);
}

TEST_CASE("count_outside: many points in a 1280-face cage, on two threads", "[coords]") {
  const long n = 20000;  // its speed on 200k points: cagelab-bench
  const Mesh sphere = icosphere(3);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.1, 1.1);
  Eigen::MatrixXd P(n, 3);
  for (long i = 0; i < n; ++i) P.row(i) << u(rng), u(rng), u(rng);
  const long out = cagelab::count_outside(P, sphere, nullptr, 2);
  // Compare with |p| < 1 away from the (polygonal) sphere's surface.
  long sure_out = 0, sure_in = 0;
  for (long i = 0; i < n; ++i) {
    const double r = P.row(i).norm();
    sure_out += r > 1.0;
    sure_in += r < 0.99;
  }
  CHECK(out >= sure_out);
  CHECK(out <= n - sure_in);
}

TEST_CASE("cage check: the shared cages are closed and outward and enclose their characters", "[coords]") {
  CAGELAB_REQUIRE_SHARED_DATA();
  struct Pair {
    const char *cage, *character;
    bool must_enclose;
  };
  const std::vector<Pair> pairs = {{"ogre/ogre_cage_tri.obj", "ogre/Ogre.obj", true},
                                   {"arm/arm_cage.obj", "arm/arm.obj", true},
                                   {"manhead/manhead_cage_tri.obj", "manhead/ManHead.obj", true},
                                   {"spikybox/spikybox_cage_tri.obj", "spikybox/SpikyBox.obj", true}};
  for (const Pair& p : pairs) {
    INFO(p.cage);
    const Mesh cage = load(cagelab_test::shared_data(p.cage));
    const CageReport r = cagelab::check_cage(cage);
    check_good(r);
    const Mesh ch = load(cagelab_test::shared_data(p.character));
    const long out = cagelab::count_outside(ch.V, cage);
    if (p.must_enclose) CHECK(out == 0);
  }
}

TEST_CASE("cage check: the shared quad cages split consistently", "[coords]") {
  CAGELAB_REQUIRE_SHARED_DATA();
  for (const char* f :
       {"ogre/Ogre_Cage.obj", "manhead/ManHead_Cage.obj", "spikybox/SpikyBox_Cage.obj", "ogre/Ogre_Cage_Deformed.obj",
        "manhead/ManHead_Cage_Deformed.obj", "spikybox/SpikyBox_Cage_Deformed.obj"}) {
    INFO(f);
    const Mesh cage = load(cagelab_test::shared_data(f));
    CHECK(cage.triangulated);
    CHECK(cage.polygon_count < cage.F.rows());
    const CageReport r = cagelab::check_cage(cage);
    INFO(cagelab::cage_report_summary(r));
    CHECK(r.closed);
    CHECK(r.consistently_oriented);
    CHECK(r.orientation != CageOrientation::Unknown);
  }
}
