#include "app/bench/cage_bench.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "app/bench/stream_bench.h"
#include "cagelab/cage_gen/generate_cage.h"

namespace cagelab::app {
namespace {

/// A closed UV sphere of about `n` vertices, scaled by `radii` and moved to `centre`, appended to m.
void append_ellipsoid(Mesh& m, long n, const Eigen::Vector3d& radii, const Eigen::Vector3d& centre) {
  const int rings = std::max(3, static_cast<int>(std::sqrt(static_cast<double>(n) / 2.0)));
  const int segments = std::max(3, static_cast<int>((n - 2) / (rings - 1)));
  const Eigen::Index v0 = m.V.rows(), f0 = m.F.rows();
  const Eigen::Index nv = 2 + static_cast<Eigen::Index>(rings - 1) * segments;
  const Eigen::Index nf = 2 * static_cast<Eigen::Index>(segments) * (rings - 1);
  m.V.conservativeResize(v0 + nv, 3);
  m.F.conservativeResize(f0 + nf, 3);
  auto put = [&](Eigen::Index i, double th, double ph) {
    const Eigen::Vector3d d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
    m.V.row(v0 + i) = (centre + d.cwiseProduct(radii)).transpose();
  };
  put(0, 0, 0);
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) put(1 + (i - 1) * segments + j, M_PI * i / rings, 2 * M_PI * j / segments);
  put(nv - 1, M_PI, 0);
  auto id = [&](int i, int j) { return static_cast<int>(v0 + 1 + (i - 1) * segments + (j % segments)); };
  Eigen::Index f = f0;
  for (int j = 0; j < segments; ++j) m.F.row(f++) << static_cast<int>(v0), id(1, j), id(1, j + 1);
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      m.F.row(f++) << id(i, j), id(i + 1, j), id(i + 1, j + 1);
      m.F.row(f++) << id(i, j), id(i + 1, j + 1), id(i, j + 1);
    }
  for (int j = 0; j < segments; ++j)
    m.F.row(f++) << static_cast<int>(v0 + nv - 1), id(rings - 1, j + 1), id(rings - 1, j);
  m.F.conservativeResize(f, 3);
}

/// A four-legged animal of about `n` vertices: body, head, tail and thin legs, overlapping parts.
Mesh four_legged_animal(long n) {
  Mesh m;
  m.V.resize(0, 3);
  m.F.resize(0, 3);
  append_ellipsoid(m, n * 40 / 100, {1.0, 0.4, 0.35}, {0, 0, 0});
  append_ellipsoid(m, n * 16 / 100, {0.3, 0.22, 0.25}, {1.1, 0, 0.35});
  append_ellipsoid(m, n * 4 / 100, {0.5, 0.04, 0.04}, {-1.3, 0, 0.2});
  for (double x : {-0.65, 0.65})
    for (double y : {-0.22, 0.22}) append_ellipsoid(m, n * 10 / 100, {0.07, 0.07, 0.55}, {x, y, -0.6});
  m.polygon_count = m.F.rows();
  return m;
}

}  // namespace

void bench_cage_generation(int threads, bool quick) {
  std::printf("\ncage generation: 150-vertex cage of a generated four-legged character, %d threads\n", threads);
  std::vector<long> sizes = quick ? std::vector<long>{10000} : std::vector<long>{50000, 200000};
  for (long n : sizes) {
    const Mesh animal = four_legged_animal(n);
    CageGenOptions opt;
    opt.threads = threads;
    Mesh cage;
    CageGenStats st;
    const bool reset = reset_peak_memory();
    const auto t0 = std::chrono::steady_clock::now();
    const Status s = cagelab::generate_cage(animal, opt, cage, &st);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double peak = reset ? peak_memory_mb() : -1;
    const double target = n >= 200000 ? 15.0 : n >= 50000 ? 5.0 : 0.0;
    std::printf(
        "  %7ld vertices: %s in %.2f s (voxelise %.2f, close %.2f, surface %.2f [%ld vertices], simplify %.2f, "
        "fit %.2f, check %.2f), peak memory %.0f MB",
        static_cast<long>(animal.V.rows()), s ? (std::to_string(cage.V.rows()) + " vertices").c_str() : "FAILED", wall,
        st.voxelise_seconds, st.close_seconds, st.extract_seconds, st.surface_vertices, st.simplify_seconds,
        st.fit_seconds, st.check_seconds, peak);
    if (s)
      std::printf(", clearance %.2f%%, mean distance %.2f%% of the diagonal",
                  100 * st.validity.clearance / st.validity.diagonal,
                  100 * st.validity.mean_distance / st.validity.diagonal);
    else
      std::printf(": %s", s.message.c_str());
    if (target > 0) std::printf(" [<= %.0f s: %s]", target, s && wall <= target ? "PASS" : "MISS");
    std::printf("\n");
  }
}

}  // namespace cagelab::app
