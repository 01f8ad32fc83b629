// Mean value and Green coordinates on the research datasets of ../shared/data: rest reproduction on
// every (character, triangle cage) pair, finite output for every deformed pose, and the quad cages
// (split into triangles at load) where they enclose the character.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "cagelab/bind.h"
#include "cagelab/io/read_mesh.h"
#include "core/cage_fixtures.h"
#include "test_util.h"

using namespace cagelab;

namespace {

struct Pair {
  const char* character;
  const char* cage;
  const char* pose;  // nullptr when the dataset has no deformed cage
};

const Pair kTriangleCages[] = {
    {"arm/arm.obj", "arm/arm_cage.obj", nullptr},
    {"ogre/Ogre.obj", "ogre/ogre_cage_tri.obj", "ogre/ogre_cage_tri_deformed.obj"},
    {"spikybox/SpikyBox.obj", "spikybox/spikybox_cage_tri.obj", "spikybox/spikybox_cage_tri_deformed.obj"},
    {"manhead/ManHead.obj", "manhead/manhead_cage_tri.obj", "manhead/manhead_cage_tri_deformed.obj"},
};

const Pair kQuadCages[] = {
    {"ogre/Ogre.obj", "ogre/Ogre_Cage.obj", "ogre/Ogre_Cage_Deformed.obj"},
    {"spikybox/SpikyBox.obj", "spikybox/SpikyBox_Cage.obj", "spikybox/SpikyBox_Cage_Deformed.obj"},
    {"manhead/ManHead.obj", "manhead/ManHead_Cage.obj", "manhead/ManHead_Cage_Deformed.obj"},
};

/// Every vertex in optimised builds; a subsample where sanitizers or -O0 make binding slow.
Mesh load_character(const std::string& rel) {
  Mesh m;
  const Status s = read_mesh(cagelab_test::shared_data(rel), m);
  REQUIRE(s.ok);
#if defined(NDEBUG) && !defined(__SANITIZE_ADDRESS__)
  const Eigen::Index stride = 1;
#else
  const Eigen::Index stride = 9;
#endif
  if (stride > 1) {
    Eigen::MatrixXd V((m.V.rows() + stride - 1) / stride, 3);
    for (Eigen::Index i = 0; i < V.rows(); ++i) V.row(i) = m.V.row(i * stride);
    m.V = V;
  }
  return m;
}

Mesh load_real_mesh(const std::string& rel) {
  Mesh m;
  const Status s = read_mesh(cagelab_test::shared_data(rel), m);
  INFO(s.message);
  REQUIRE(s.ok);
  return m;
}

double signed_volume(const Mesh& m) {
  double v = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    v += Eigen::Vector3d(m.V.row(m.F(f, 0)))
             .dot(Eigen::Vector3d(m.V.row(m.F(f, 1))).cross(Eigen::Vector3d(m.V.row(m.F(f, 2)))));
  return v / 6;
}

/// Largest distance (over vertices inside the cage, or all when `all`) between deform(rest) and V.
double rest_error(const Binding& b, const Mesh& character, const Mesh& cage, bool all, long* counted = nullptr) {
  const Eigen::MatrixXd D = b.deform(cage.V);
  double worst = 0;
  long n = 0;
  for (Eigen::Index i = 0; i < character.V.rows(); ++i) {
    if (!all && cagelab_test::winding(cage, character.V.row(i).transpose()) < 0.5) continue;
    ++n;
    worst = std::max(worst, (D.row(i) - character.V.row(i)).norm());
  }
  if (counted) *counted = n;
  return worst / bbox_diagonal(character.V);
}

}  // namespace

TEST_CASE("real data: rest reproduction and finite poses on every triangle cage", "[coords][deform][slow]") {
  CAGELAB_REQUIRE_SHARED_DATA();
  for (const Pair& p : kTriangleCages) {
    const Mesh character = load_character(p.character);
    const Mesh cage = load_real_mesh(p.cage);
    REQUIRE(signed_volume(cage) > 0);  // outward faces
    for (CoordKind kind : {CoordKind::MeanValue, CoordKind::Green}) {
      INFO(p.character << " in " << p.cage << " with " << coord_kind_name(kind));
      Binding b;
      const Status s = bind(character, cage, kind, b);
      REQUIRE(s.ok);
      // Green reproduces every vertex (the exterior ones through the extension); mean value
      // coordinates are checked where the cage encloses the character.
      CHECK(rest_error(b, character, cage, kind == CoordKind::Green) <= 1e-10);
      if (p.pose) {
        const Mesh pose = load_real_mesh(p.pose);
        REQUIRE(pose.V.rows() == cage.V.rows());
        REQUIRE(pose.F == cage.F);
        const Eigen::MatrixXd D = b.deform(pose.V);
        CHECK(D.rows() == character.V.rows());
        CHECK(D.allFinite());
        // The pose moves the character, and boundedly: within a few cage diagonals.
        CHECK(cagelab_test::max_row_distance(D, character.V) > 1e-3 * bbox_diagonal(cage.V));
        CHECK(cagelab_test::max_row_distance(D, character.V) < 10 * bbox_diagonal(pose.V));
      }
    }
  }
}

TEST_CASE("real data: quad cages split at load bind and reproduce the rest pose", "[coords][deform][slow]") {
  CAGELAB_REQUIRE_SHARED_DATA();
  for (const Pair& p : kQuadCages) {
    const Mesh character = load_character(p.character);
    const Mesh cage = load_real_mesh(p.cage);
    CHECK(cage.triangulated);
    CHECK(cage.F.rows() > cage.polygon_count);
    REQUIRE(signed_volume(cage) > 0);
    const Mesh pose = load_real_mesh(p.pose);
    REQUIRE(pose.F == cage.F);  // split the same way
    for (CoordKind kind : {CoordKind::MeanValue, CoordKind::Green}) {
      INFO(p.character << " in " << p.cage << " with " << coord_kind_name(kind));
      Binding b;
      REQUIRE(bind(character, cage, kind, b).ok);
      long inside = 0;
      CHECK(rest_error(b, character, cage, false, &inside) <= 1e-10);
      CHECK(inside > character.V.rows() / 2);
      if (kind == CoordKind::Green) CHECK(rest_error(b, character, cage, true) <= 1e-10);
      CHECK(b.deform(pose.V).allFinite());
    }
  }
}
