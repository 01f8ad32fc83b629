// check_cage_pose and same_polygons: a pose is its vertex positions; the polygons' order and starting
// corners do not matter, other polygons are a warning, another vertex count an error.
#include <catch2/catch.hpp>

#include "cagelab/cage_pose.h"

using cagelab::check_cage_pose;
using cagelab::Mesh;
using cagelab::polygon_mesh;
using cagelab::same_polygons;
using cagelab::Status;

namespace {

/// The unit cube as six outward quads, or as the triangles and quads given.
Mesh cube(const std::vector<std::vector<int>>& polygons) {
  Eigen::MatrixXd V(8, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1;
  return polygon_mesh(V, polygons);
}

const std::vector<std::vector<int>> kQuads = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                              {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};

}  // namespace

TEST_CASE("a pose with the cage's polygons in another order and rotated fits without a warning", "[mesh]") {
  const Mesh cage = cube(kQuads);
  // Reversed order, and every quad starting at its second, third or fourth corner.
  std::vector<std::vector<int>> shuffled;
  for (size_t i = kQuads.size(); i-- > 0;) {
    const std::vector<int>& q = kQuads[i];
    const size_t r = 1 + i % 3;
    shuffled.push_back({q[r % 4], q[(r + 1) % 4], q[(r + 2) % 4], q[(r + 3) % 4]});
  }
  Mesh pose = cube(shuffled);
  pose.V *= 2.0;
  REQUIRE(pose.F != cage.F);
  CHECK(same_polygons(pose, cage));
  const Status s = check_cage_pose("pose.obj", pose, cage);
  CHECK(s.ok);
  CHECK(s.warnings.empty());
}

TEST_CASE("a pose with mixed triangles and quads reordered fits", "[mesh]") {
  std::vector<std::vector<int>> mixed = kQuads;
  mixed[1] = {4, 5, 6};
  mixed.push_back({4, 6, 7});
  const Mesh cage = cube(mixed);
  std::vector<std::vector<int>> reordered(mixed.rbegin(), mixed.rend());
  reordered[0] = {7, 4, 6};  // the last triangle, from another corner
  CHECK(same_polygons(cube(reordered), cage));
  CHECK(check_cage_pose("pose.obj", cube(reordered), cage).warnings.empty());
}

TEST_CASE("a pose whose polygons really differ fits with a warning naming the file", "[mesh]") {
  const Mesh cage = cube(kQuads);
  std::vector<std::vector<int>> flipped = kQuads;
  flipped[2] = {4, 5, 1, 0};  // the same corners, turned over
  CHECK_FALSE(same_polygons(cube(flipped), cage));
  const Status s = check_cage_pose("pose.obj", cube(flipped), cage);
  CHECK(s.ok);
  REQUIRE(s.warnings.size() == 1);
  CHECK(s.warnings[0].rfind("pose.obj: the pose's polygons differ", 0) == 0);

  // The same quad split into two triangles is other polygons too.
  std::vector<std::vector<int>> split = kQuads;
  split[2] = {0, 1, 5};
  split.push_back({0, 5, 4});
  CHECK_FALSE(same_polygons(cube(split), cage));
  CHECK(check_cage_pose("pose.obj", cube(split), cage).warnings.size() == 1);
}

TEST_CASE("a pose of another vertex count is refused", "[mesh]") {
  const Mesh cage = cube(kQuads);
  Mesh pose = cage;
  pose.V.conservativeResize(7, 3);
  const Status s = check_cage_pose("pose.obj", pose, cage);
  CHECK_FALSE(s.ok);
  CHECK(s.message == "pose.obj: the pose has 7 vertices but the cage has 8");
}
