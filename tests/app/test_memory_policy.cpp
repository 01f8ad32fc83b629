// memory_policy: the estimate of a binding's size and the message of commands that cannot hold it.
#include "app/state/memory_policy.h"

#include <catch2/catch.hpp>

#include "cagelab/binding_layout.h"

using namespace cagelab;
using namespace cagelab::app;

TEST_CASE("a binding's size follows each type's columns", "[app]") {
  Mesh counts;  // 10 vertices, 16 triangles
  counts.V = Eigen::MatrixXd::Zero(10, 3);
  counts.F = Eigen::MatrixXi::Zero(16, 3);
  for (const CoordType& t : coord_types()) {
    CAPTURE(t.token);
    const double b = binding_bytes(t.kind, 1000, 10, 16);
    CHECK(b == 1000.0 * double(vertex_columns(t.kind, counts) + face_columns(t.kind, counts)) * 8);
    CHECK(b >= 1000.0 * (t.face_terms ? 26 : 10) * 8);
    CHECK(binding_bytes(t.kind, 1000, 10, 16, 2.0) == 2 * b);
  }
}

TEST_CASE("a binding bigger than the free memory is refused with the figures and what to do", "[app]") {
  const long long free_bytes = available_memory_bytes();
  if (free_bytes < 0) {
    WARN("no /proc/meminfo here");
    return;
  }
  CHECK(free_bytes > 0);
  CHECK(binding_memory_problem(CoordKind::Green, 1000, 100, 196).empty());
  // Twice the free memory, in Green's columns.
  const long nv = static_cast<long>(2.0 * double(free_bytes) / (8.0 * (400 + 796))) + 1;
  const std::string m = binding_memory_problem(CoordKind::Green, nv, 400, 796);
  REQUIRE_FALSE(m.empty());
  CHECK(m.find(std::to_string(nv) + " vertices") != std::string::npos);
  CHECK(m.find(" GB of weights") != std::string::npos);
  CHECK(m.find("GB of memory is free") != std::string::npos);
  CHECK(m.find("fewer threads do not help") != std::string::npos);
  CHECK(m.find("cagelab deform") != std::string::npos);
}
