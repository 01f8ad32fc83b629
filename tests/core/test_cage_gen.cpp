// generate_cage: every generated cage is checked here by code of its own, not the generator's
// (floating-point segment–triangle tests, solid-angle winding numbers, brute-force distances): closed,
// 2-manifold, outward, no self-intersection, every character vertex inside with clearance, no character
// triangle crossing it, the vertex count near the target, and tight. Bad input fails cleanly.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "cagelab/bind.h"
#include "cagelab/cage_gen/generate_cage.h"
#include "cagelab/closest_point.h"
#include "cagelab/io/read_mesh.h"
#include "core/cage_fixtures.h"
#include "test_skip.h"
#include "test_util.h"

using cagelab::Mesh;

namespace {

// ---- characters ----

Mesh gen_transformed(const Mesh& m, const Eigen::Vector3d& scale, const Eigen::Vector3d& shift) {
  Mesh r = m;
  for (Eigen::Index i = 0; i < r.V.rows(); ++i)
    r.V.row(i) = (r.V.row(i).transpose().cwiseProduct(scale) + shift).transpose();
  return r;
}

/// The parts laid in one triangle soup (they may overlap: the union is not a manifold surface).
Mesh gen_soup(const std::vector<Mesh>& parts) {
  Mesh r;
  Eigen::Index nv = 0, nf = 0;
  for (const Mesh& p : parts) nv += p.V.rows(), nf += p.F.rows();
  r.V.resize(nv, 3);
  r.F.resize(nf, 3);
  nv = nf = 0;
  for (const Mesh& p : parts) {
    r.V.middleRows(nv, p.V.rows()) = p.V;
    r.F.middleRows(nf, p.F.rows()) = p.F.array() + static_cast<int>(nv);
    nv += p.V.rows(), nf += p.F.rows();
  }
  r.polygon_count = r.F.rows();
  return r;
}

/// A four-legged animal: an ellipsoid body, a head and four thin legs, overlapping.
Mesh gen_legged_character() {
  using cagelab_test::icosphere;
  const Mesh body = icosphere(3), limb = icosphere(2);
  std::vector<Mesh> parts = {gen_transformed(body, {1.0, 0.45, 0.35}, {0, 0, 0}),
                             gen_transformed(body, {0.3, 0.25, 0.25}, {1.15, 0, 0.3})};
  for (double x : {-0.6, 0.6})
    for (double y : {-0.25, 0.25}) parts.push_back(gen_transformed(limb, {0.06, 0.06, 0.5}, {x, y, -0.6}));
  return gen_soup(parts);
}

/// A torus (major radius 1, minor 0.35) of n×m quads split in triangles.
Mesh gen_torus(int n, int m) {
  Mesh t;
  t.V.resize(n * m, 3);
  t.F.resize(2 * n * m, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      t.V.row(i * m + j) << (1 + 0.35 * std::cos(v)) * std::cos(u), (1 + 0.35 * std::cos(v)) * std::sin(u),
          0.35 * std::sin(v);
      const int a = i * m + j, b = ((i + 1) % n) * m + j, c = ((i + 1) % n) * m + (j + 1) % m, d = i * m + (j + 1) % m;
      t.F.row(2 * (i * m + j)) << a, b, c;
      t.F.row(2 * (i * m + j) + 1) << a, c, d;
    }
  t.polygon_count = t.F.rows();
  return t;
}

/// An icosphere with a hole: the faces near its north pole removed.
Mesh gen_open_sphere() {
  const Mesh s = cagelab_test::icosphere(3);
  std::vector<Eigen::RowVector3i> kept;
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    const double z = (s.V(s.F(f, 0), 2) + s.V(s.F(f, 1), 2) + s.V(s.F(f, 2), 2)) / 3.0;
    if (z < 0.7) kept.push_back(s.F.row(f));
  }
  Mesh r = s;
  r.F.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (size_t i = 0; i < kept.size(); ++i) r.F.row(static_cast<Eigen::Index>(i)) = kept[i];
  r.polygon_count = r.F.rows();
  return r;
}

// ---- the independent checks ----

/// Möller–Trumbore: the segment [p, q] meets triangle (a, b, c), touching included (tolerance tol).
bool gen_segment_hits(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                      const Eigen::Vector3d& b, const Eigen::Vector3d& c, double tol) {
  const Eigen::Vector3d d = q - p, e1 = b - a, e2 = c - a;
  const Eigen::Vector3d h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-300) return false;  // parallel: not counted (the cages here are generic)
  const Eigen::Vector3d s = p - a;
  const double u = s.dot(h) / det;
  const Eigen::Vector3d qv = s.cross(e1);
  const double v = d.dot(qv) / det, t = e2.dot(qv) / det;
  return u >= -tol && v >= -tol && u + v <= 1 + tol && t >= -tol && t <= 1 + tol;
}

bool gen_triangles_meet(const Eigen::Vector3d A[3], const Eigen::Vector3d B[3], double tol) {
  for (int k = 0; k < 3; ++k) {
    if (gen_segment_hits(A[k], A[(k + 1) % 3], B[0], B[1], B[2], tol)) return true;
    if (gen_segment_hits(B[k], B[(k + 1) % 3], A[0], A[1], A[2], tol)) return true;
  }
  return false;
}

Eigen::Vector3d gen_corner(const Mesh& m, Eigen::Index f, int k) { return m.V.row(m.F(f, k)).transpose(); }

struct GenCheck {
  bool closed_consistent = true;
  bool vertex_fans = true;
  double volume = 0;
  long self_hits = 0;
  long outside = 0;
  long crossings = 0;
  double clearance = std::numeric_limits<double>::infinity();
  double mean_distance = 0;
};

GenCheck gen_check(const Mesh& character, const Mesh& cage) {
  GenCheck r;
  // Every directed edge once, and its reverse once.
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index f = 0; f < cage.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++directed[{cage.F(f, k), cage.F(f, (k + 1) % 3)}];
  for (const auto& [e, n] : directed) {
    const auto back = directed.find({e.second, e.first});
    if (n != 1 || back == directed.end() || back->second != 1) r.closed_consistent = false;
  }
  // Each vertex's faces form one fan: following next-edges around it visits all of them.
  std::vector<std::vector<Eigen::Index>> vf(static_cast<size_t>(cage.V.rows()));
  for (Eigen::Index f = 0; f < cage.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) vf[static_cast<size_t>(cage.F(f, k))].push_back(f);
  for (size_t v = 0; v < vf.size() && r.closed_consistent; ++v) {
    if (vf[v].empty()) continue;
    std::map<int, int> next;  // corner after v -> corner before v, per face
    for (Eigen::Index f : vf[v])
      for (int k = 0; k < 3; ++k)
        if (cage.F(f, k) == static_cast<int>(v)) next[cage.F(f, (k + 1) % 3)] = cage.F(f, (k + 2) % 3);
    size_t steps = 0;
    int at = next.begin()->first;
    do {
      at = next.count(at) ? next[at] : -1;
      ++steps;
    } while (at != next.begin()->first && at >= 0 && steps <= vf[v].size());
    if (steps != vf[v].size()) r.vertex_fans = false;
  }
  for (Eigen::Index f = 0; f < cage.F.rows(); ++f)
    r.volume += gen_corner(cage, f, 0).dot(gen_corner(cage, f, 1).cross(gen_corner(cage, f, 2))) / 6.0;
  const double diag = cagelab::bbox_diagonal(character.V);
  const double tol = 1e-9;
  // Self-intersection: faces without a shared corner must not meet; faces with one shared corner must
  // not have an opposite edge through the other.
  for (Eigen::Index f = 0; f < cage.F.rows(); ++f)
    for (Eigen::Index g = f + 1; g < cage.F.rows(); ++g) {
      int shared = 0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) shared += cage.F(f, i) == cage.F(g, j);
      const Eigen::Vector3d A[3] = {gen_corner(cage, f, 0), gen_corner(cage, f, 1), gen_corner(cage, f, 2)};
      const Eigen::Vector3d B[3] = {gen_corner(cage, g, 0), gen_corner(cage, g, 1), gen_corner(cage, g, 2)};
      if (shared == 0 && gen_triangles_meet(A, B, tol)) ++r.self_hits;
      if (shared == 1) {
        int ia = 0, ib = 0;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            if (cage.F(f, i) == cage.F(g, j)) ia = i, ib = j;
        if (gen_segment_hits(A[(ia + 1) % 3], A[(ia + 2) % 3], B[0], B[1], B[2], -tol) ||
            gen_segment_hits(B[(ib + 1) % 3], B[(ib + 2) % 3], A[0], A[1], A[2], -tol))
          ++r.self_hits;
      }
    }
  // Enclosure: winding number of every character vertex, distance to the cage.
  for (Eigen::Index i = 0; i < character.V.rows(); ++i) {
    const Eigen::Vector3d p = character.V.row(i).transpose();
    if (cagelab_test::winding(cage, p) < 0.5) ++r.outside;
    for (Eigen::Index f = 0; f < cage.F.rows(); ++f) {
      double bary[3];
      r.clearance =
          std::min(r.clearance, std::sqrt(cagelab::closest_point_on_triangle(
                                    p, gen_corner(cage, f, 0), gen_corner(cage, f, 1), gen_corner(cage, f, 2), bary)));
    }
  }
  // No character triangle meets a cage face (boxes first).
  for (Eigen::Index f = 0; f < cage.F.rows(); ++f) {
    const Eigen::Vector3d A[3] = {gen_corner(cage, f, 0), gen_corner(cage, f, 1), gen_corner(cage, f, 2)};
    const Eigen::Vector3d lo = A[0].cwiseMin(A[1]).cwiseMin(A[2]), hi = A[0].cwiseMax(A[1]).cwiseMax(A[2]);
    for (Eigen::Index g = 0; g < character.F.rows(); ++g) {
      const Eigen::Vector3d B[3] = {gen_corner(character, g, 0), gen_corner(character, g, 1),
                                    gen_corner(character, g, 2)};
      const Eigen::Vector3d blo = B[0].cwiseMin(B[1]).cwiseMin(B[2]), bhi = B[0].cwiseMax(B[1]).cwiseMax(B[2]);
      if ((blo.array() > hi.array()).any() || (bhi.array() < lo.array()).any()) continue;
      if (gen_triangles_meet(A, B, tol)) ++r.crossings;
    }
  }
  // Tightness: mean distance from the cage's vertices to the character's triangles.
  for (Eigen::Index v = 0; v < cage.V.rows(); ++v) {
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index g = 0; g < character.F.rows(); ++g) {
      double bary[3];
      best = std::min(
          best, cagelab::closest_point_on_triangle(cage.V.row(v).transpose(), gen_corner(character, g, 0),
                                                   gen_corner(character, g, 1), gen_corner(character, g, 2), bary));
    }
    r.mean_distance += std::sqrt(best);
  }
  r.mean_distance /= static_cast<double>(std::max<Eigen::Index>(1, cage.V.rows())) * diag;
  r.clearance /= diag;
  return r;
}

/// Generates a cage of `target` vertices and checks it independently.
void gen_require_valid(const Mesh& character, long target, const std::string& name, Mesh* out = nullptr) {
  INFO(name << " (" << character.V.rows() << " vertices), target " << target);
  cagelab::CageGenOptions opt;
  opt.vertices = target;
  Mesh cage;
  cagelab::CageGenStats stats;
  const cagelab::Status s = cagelab::generate_cage(character, opt, cage, &stats);
  INFO(s.message);
  REQUIRE(s.ok);
  const GenCheck c = gen_check(character, cage);
  CHECK(c.closed_consistent);
  CHECK(c.vertex_fans);
  CHECK(c.volume > 0);
  CHECK(c.self_hits == 0);
  CHECK(c.outside == 0);
  CHECK(c.crossings == 0);
  CHECK(c.clearance > 0);
  CHECK(4 * cage.V.rows() >= 3 * target);
  CHECK(4 * cage.V.rows() <= 5 * target);
  if (target >= 150) CHECK(c.mean_distance <= 0.06);
  // What the generator measured agrees with what was measured here.
  CHECK(stats.validity.mean_distance / stats.validity.diagonal == Approx(c.mean_distance).epsilon(1e-6));
  if (out) *out = cage;
}

}  // namespace

// (The torus: below, with its hole.)
TEST_CASE("generate_cage: a sphere, two components, an open mesh", "[cage_gen]") {
  gen_require_valid(cagelab_test::icosphere(4), 150, "sphere");
  gen_require_valid(gen_soup({gen_transformed(cagelab_test::icosphere(3), {1, 1, 1}, {-1.6, 0, 0}),
                              gen_transformed(cagelab_test::icosphere(3), {0.6, 0.6, 0.6}, {1.6, 0.3, 0})}),
                    150, "two spheres");
  gen_require_valid(gen_open_sphere(), 150, "open sphere");
}

TEST_CASE("generate_cage: a torus keeps its hole at 150 vertices", "[cage_gen]") {
  Mesh cage;
  gen_require_valid(gen_torus(96, 32), 150, "torus", &cage);
  CHECK(cagelab_test::winding(cage, Eigen::Vector3d::Zero()) < 0.5);
}

TEST_CASE("generate_cage: thin legs get their own parts of the cage", "[cage_gen]") {
  Mesh cage;
  const Mesh animal = gen_legged_character();
  gen_require_valid(animal, 150, "legged character", &cage);
  // Between the legs, below the body: outside the cage (no webbing).
  CHECK(cagelab_test::winding(cage, Eigen::Vector3d(0, 0, -0.75)) < 0.5);
  CHECK(cagelab_test::winding(cage, Eigen::Vector3d(0.6, 0, -0.75)) < 0.5);
}

TEST_CASE("generate_cage: the vertex count follows the target", "[cage_gen][heavy]") {
  const Mesh animal = gen_legged_character();
  for (long target : {60L, 150L, 400L}) gen_require_valid(animal, target, "legged character");
}

TEST_CASE("generate_cage: the cage binds, and MVC and Green reproduce the character at rest", "[cage_gen]") {
  const Mesh sphere = cagelab_test::icosphere(3);
  Mesh cage;
  gen_require_valid(sphere, 150, "sphere", &cage);
  for (cagelab::CoordKind kind : {cagelab::CoordKind::MeanValue, cagelab::CoordKind::Green}) {
    cagelab::Binding b;
    REQUIRE(cagelab::bind(sphere, cage, kind, b, cagelab::no_progress(), {}).ok);
    CHECK(cagelab_test::max_row_distance(b.deform(cage.V), sphere.V) < 1e-10);
  }
}

TEST_CASE("generate_cage: the bundled character", "[cage_gen][heavy]") {
  Mesh character;
  REQUIRE(cagelab::read_mesh(std::string(CAGELAB_ASSETS) + "/character.obj", character).ok);
  gen_require_valid(character, 150, "assets/character.obj");
}

TEST_CASE("generate_cage: every character of the shared data", "[cage_gen][slow][heavy]") {
  if (!cagelab_test::have_shared_data()) CAGELAB_SKIP("no shared data at " << CAGELAB_SHARED_DATA);
  const std::vector<std::string> characters = {"arm/arm.obj", "manhead/ManHead.obj", "ogre/Ogre.obj",
                                               "spikybox/SpikyBox.obj"};
  for (const std::string& rel : characters) {
    const std::string path = cagelab_test::shared_data(rel);
    if (!std::filesystem::exists(path)) CAGELAB_SKIP(path << " is missing");
    Mesh character;
    REQUIRE(cagelab::read_mesh(path, character).ok);
    gen_require_valid(character, 150, rel);
  }
}

TEST_CASE("generate_cage: bad input fails with a clear message and leaves the cage untouched", "[cage_gen]") {
  const Mesh sphere = cagelab_test::icosphere(2);
  const Mesh before = cagelab_test::box();
  auto fails_with = [&](const Mesh& character, const cagelab::CageGenOptions& opt, const std::string& words,
                        const cagelab::Progress& progress = cagelab::no_progress()) {
    Mesh cage = before;
    const cagelab::Status s = cagelab::generate_cage(character, opt, cage, nullptr, progress);
    INFO(s.message);
    CHECK_FALSE(s.ok);
    CHECK(s.message.find(words) != std::string::npos);
    CHECK(s.message.find('\n') == std::string::npos);
    CHECK(cagelab_test::bit_equal(cage.V, before.V));
  };
  fails_with(Mesh{}, {}, "empty");
  Mesh nan = sphere;
  nan.V(3, 1) = std::nan("");
  fails_with(nan, {}, "non-finite");
  cagelab::CageGenOptions few;
  few.vertices = cagelab::kMinCageVertices - 1;
  fails_with(sphere, few, "at least");
  fails_with(sphere, {}, "cancelled", [](double f) { return f < 0.5; });
  fails_with(sphere, {}, "cancelled", [](double) { return false; });
}
