// cagelab-bench: binding and deformation timings of every coordinate type of the table (coord_types.h).
//
//   cagelab-bench                      full run on generated scenes (and ../shared/data/ogre if present)
//   cagelab-bench --quick              the same on small scenes, a few seconds
//   cagelab-bench --mesh M --cage C --coords TOKEN [--grid N] [--threads N] [--repeat K] --csv
//
// Types solved on a grid (harmonic) cost a solve per cage vertex whatever the character's size: they
// are timed, twice, on the scenes of at most 50k vertices in cages of at most 200 vertices. The types
// optimised on the grid (bbw, lbc) are timed apart, each bind in a fresh process with its peak memory,
// beside harmonic coordinates on the same grids (32, 64, 128; --only grids runs only that part), on the
// generated blob, on the shared characters in their published cages and on the ogre in cages of 50, 150
// and 400 vertices generated around it (with the shared data; --quick: the blob and the arm), with a
// summary of the ratios against the targets (bbw <= 5x, lbc <= 10x harmonic):
//
//   cagelab-bench --only grids [--grids 32,64,128]
//
// Times are wall-clock seconds; "ns/pair" is seconds × threads / (#vertices × #cage faces), i.e. the
// cost of one (vertex, face) evaluation on one thread. The same figure from the process's CPU time is
// printed too: time a thread spends waiting for a core does not count in it.
// A "cold" bind is the first one in a fresh process (forked for it: fresh pages, cold caches), the
// others are "warm"; for repeated measurements the best and the median are shown. The kernel (system)
// time of each is printed beside it. On a virtual machine whose host takes freed memory back, the first
// touch of every page is a fault on the host too: the 200k-vertex scene times a cold bind both on
// memory the system had just in use and on memory left free for a few seconds, beside the first touch
// alone of as many bytes.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "app/bench/cage_bench.h"
#include "app/bench/fit_bench.h"
#include "app/bench/stream_bench.h"
#include "app/cli/options.h"
#include "cagelab/bind.h"
#include "cagelab/cage_gen/generate_cage.h"
#include "app/state/memory_policy.h"
#include "cagelab/aligned_storage.h"
#include "cagelab/cage_check.h"
#include "cagelab/coords/harmonic.h"
#include "cagelab/io/read_mesh.h"
#include "cagelab/weights_io.h"

using namespace cagelab;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double best(std::vector<double> v) { return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end()); }
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

/// System (kernel) CPU time of the whole process, in seconds.
double system_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_stime.tv_usec);
}

/// User + system CPU time of the whole process (all threads), in seconds.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KB on Linux
}

const char* verdict(bool ok) { return ok ? "PASS" : "MISS"; }

/// Smooth radial bump in [-1, 1] used to make the generated cages non-convex.
double bump(const Eigen::Vector3d& d) {
  return std::sin(4.0 * d.x() + 1.0) * std::cos(3.0 * d.y()) * std::sin(2.0 * d.z() + 0.5);
}

/// A closed UV sphere with `lat` rings and `lon` segments (2 + (lat−1)·lon vertices), radius 1 ± 10%.
Mesh uv_cage(int lat, int lon) {
  Mesh m = uv_sphere(lat, lon);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const Eigen::Vector3d p = m.V.row(i).transpose();
    m.V.row(i) = (p * (1.0 + 0.1 * bump(p))).transpose();
  }
  return m;
}

/// A cage of 6n² quads: the cube with each side cut into n×n quads, pushed onto the sphere of radius
/// 1 ± 10% (the bumps of uv_cage), so that its quads are not planar.
Mesh quad_cage(int n) {
  std::map<std::array<int, 3>, int> index;
  std::vector<Eigen::Vector3d> P;
  const auto vertex = [&](const std::array<int, 3>& g) {
    const auto it = index.find(g);
    if (it != index.end()) return it->second;
    const Eigen::Vector3d d = Eigen::Vector3d(2.0 * g[0] / n - 1, 2.0 * g[1] / n - 1, 2.0 * g[2] / n - 1).normalized();
    P.push_back(d * (1.0 + 0.1 * bump(d)));
    return index[g] = static_cast<int>(P.size()) - 1;
  };
  std::vector<std::vector<int>> faces;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const auto at = [&](int di, int dj) {
            std::array<int, 3> g{};
            g[static_cast<size_t>(axis)] = side ? n : 0;
            g[static_cast<size_t>((axis + 1) % 3)] = i + di;
            g[static_cast<size_t>((axis + 2) % 3)] = j + dj;
            return vertex(g);
          };
          if (side)
            faces.push_back({at(0, 0), at(1, 0), at(1, 1), at(0, 1)});
          else
            faces.push_back({at(0, 0), at(0, 1), at(1, 1), at(1, 0)});
        }
  Eigen::MatrixXd V(static_cast<Eigen::Index>(P.size()), 3);
  for (size_t i = 0; i < P.size(); ++i) V.row(static_cast<Eigen::Index>(i)) = P[i].transpose();
  return polygon_mesh(std::move(V), faces);
}

/// `n` points filling a blob that follows the cage's bumps at 80% of its radius.
Mesh blob_character(long n, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Mesh m;
  m.V.resize(n, 3);
  for (long i = 0; i < n; ++i) {
    Eigen::Vector3d d(g(rng), g(rng), g(rng));
    d.normalize();
    const double r = 0.8 * (1.0 + 0.1 * bump(d)) * std::cbrt(u(rng));
    m.V.row(i) = (r * d).transpose();
  }
  m.F.resize(0, 3);
  return m;
}

Eigen::MatrixXd random_pose(const Mesh& cage, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  Eigen::MatrixXd P = cage.V;
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    for (int d = 0; d < 3; ++d) P(i, d) += u(rng);
  return P;
}

/// One bind into `out`: its status, wall seconds, process CPU seconds (all threads) and kernel seconds.
struct BindSample {
  Status status;
  double seconds = 0, cpu = 0, system = 0;
};

/// The parameters of the types that take them (--grid ...).
CoordParams g_params;

BindSample bind_once(const Mesh& character, const Mesh& cage, CoordKind kind, int threads, Binding& out) {
  BindOptions opt;
  opt.threads = threads;
  opt.params = g_params;
  BindSample r;
  const auto t0 = Clock::now();
  const double c0 = cpu_seconds(), k0 = system_seconds();
  r.status = cagelab::bind(character, cage, kind, out, {}, opt);
  r.seconds = seconds_since(t0);
  r.cpu = cpu_seconds() - c0;
  r.system = system_seconds() - k0;
  return r;
}

struct BindTimes {
  std::vector<double> seconds;  // [0] is the first bind of this scene
  std::vector<double> cpu;      // process CPU seconds of each bind (all threads)
  std::vector<double> system;   // of which in the kernel
  Status status;
};

BindTimes time_bind(const Mesh& character, const Mesh& cage, CoordKind kind, int threads, int repeat,
                    Binding* keep = nullptr) {
  BindTimes t;
  for (int r = 0; r < repeat; ++r) {
    Binding b;
    const BindSample one = bind_once(character, cage, kind, threads, b);
    t.status = one.status;
    t.seconds.push_back(one.seconds);
    t.cpu.push_back(one.cpu);
    t.system.push_back(one.system);
    if (!t.status) return t;
    if (keep && r == repeat - 1) *keep = std::move(b);
  }
  return t;
}

/// Runs `fn` in a forked child, a fresh address space whose heap holds none of the parent's freed
/// pages, and returns the two numbers it gives; false when the child could not run or `fn` failed.
template <class Fn>
bool in_fresh_process(Fn&& fn, double& a, double& b) {
  int fd[2];
  if (::pipe(fd) != 0) return false;
  std::fflush(stdout);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd[0]);
    ::close(fd[1]);
    return false;
  }
  if (pid == 0) {
    ::close(fd[0]);
    app::release_freed_memory();  // the parent's freed heap pages: a new process would not have them
    double r[2] = {0.0, 0.0};
    const bool ok = fn(r[0], r[1]);
    if (!ok) r[0] = -1.0;
    const bool sent = ::write(fd[1], r, sizeof r) == static_cast<ssize_t>(sizeof r);
    ::_exit(sent ? 0 : 1);
  }
  ::close(fd[1]);
  double r[2] = {-1.0, 0.0};
  const bool got = ::read(fd[0], r, sizeof r) == static_cast<ssize_t>(sizeof r);
  ::close(fd[0]);
  int wstatus = 0;
  ::waitpid(pid, &wstatus, 0);
  if (!got || r[0] < 0) return false;
  a = r[0];
  b = r[1];
  return true;
}

/// One bind, the first in a fresh process: wall and kernel seconds.
bool cold_bind(const Mesh& character, const Mesh& cage, CoordKind kind, int threads, double& seconds, double& system) {
  return in_fresh_process(
      [&](double& wall, double& sys) {
        Binding b;
        const BindSample one = bind_once(character, cage, kind, threads, b);
        wall = one.seconds, sys = one.system;
        return static_cast<bool>(one.status);
      },
      seconds, system);
}

/// The page-fault share of a cold bind: allocating a weight matrix of rows×cols doubles the way a bind
/// does (huge pages advised) in a fresh process and writing it once on `threads` threads, nothing
/// computed. Wall and kernel seconds.
bool first_touch(long rows, long cols, int threads, double& seconds, double& system) {
  return in_fresh_process(
      [&](double& wall, double& sys) {
        const double sys0 = system_seconds();
        const auto t0 = Clock::now();
        Eigen::MatrixXd W;
        resize_uninitialized_huge(W, rows, cols);
        const long n = W.size(), nt = resolve_thread_count(threads);
        std::vector<std::thread> pool;
        for (long t = 0; t < nt; ++t)
          pool.emplace_back([&, t] { std::fill(W.data() + n * t / nt, W.data() + n * (t + 1) / nt, 1.0); });
        for (auto& th : pool) th.join();
        wall = seconds_since(t0), sys = system_seconds() - sys0;
        return W(rows - 1, cols - 1) == 1.0;
      },
      seconds, system);
}

double ns_per_pair(double seconds, int threads, long nv, long nf) {
  return seconds * threads * 1e9 / (static_cast<double>(nv) * static_cast<double>(nf));
}

struct Scene {
  std::string name;
  Mesh character, cage;
};

/// The outside-the-cage check of a scene's points (the weights file rows are in stream_bench.cpp).
void bench_outside_check(const Scene& s, int threads) {
  std::printf("\ncage check (not counted in the peak memory above)\n");
  const auto t0 = Clock::now();
  const long outside = count_outside(s.character.V, s.cage, nullptr, threads);
  const double tc = seconds_since(t0);
  std::printf("  outside-the-cage check (generalized winding number), %s: %.3f s (%ld outside)\n", s.name.c_str(), tc,
              outside);
}

/// One scene, every type of the table: bind (cold and warm), deformation and drag timings, with the
/// targets of the closed-form kernels.
/// A bind time target of one type as a multiple of another's on the same scene.
struct RelativeTarget {
  CoordKind kind, reference;
  double ratio;
  bool quad_scene;  ///< checked on cages with quads only
};

const std::vector<RelativeTarget>& relative_targets() {
  static const std::vector<RelativeTarget> t = {
      {CoordKind::Somigliana, CoordKind::Green, 3.0, false},
      {CoordKind::MaxEntropy, CoordKind::MeanValue, 5.0, false},
      {CoordKind::MaxLikelihood, CoordKind::MeanValue, 5.0, false},
      {CoordKind::QuadMeanValue, CoordKind::MeanValue, 5.0, true},
      {CoordKind::TriquadGreen, CoordKind::Green, 5.0, true},
  };
  return t;
}

/// Drag time targets: a type's 5-handle drag as a multiple of a reference type's on the same scene.
const std::vector<RelativeTarget>& drag_targets() {
  static const std::vector<RelativeTarget> t = {{CoordKind::Somigliana, CoordKind::Green, 5.0, false}};
  return t;
}

void bench_scene(const Scene& s, int threads, int repeat, bool with_targets, bool quick) {
  const long nv = s.character.vertex_count(), nc = s.cage.vertex_count(), nf = s.cage.face_count();
  std::map<CoordKind, double> warm_best, drag_best;
  std::printf("\n%s: %ld vertices, cage %ld vertices / %ld faces, %d threads\n", s.name.c_str(), nv, nc, nf, threads);
  for (const CoordType& type : coord_types()) {
    const CoordKind kind = type.kind;
    if (type.on_grid && kind != CoordKind::Harmonic) {
      std::printf("  %-8s (optimised on the grid: timed in the grid section)\n", type.token);
      continue;
    }
    if (type.on_grid && (nv > 50000 || nc > 200)) {
      std::printf(
          "  %-8s (a grid solve per cage vertex: timed on scenes of at most 50k vertices and 200 cage "
          "vertices)\n",
          type.token);
      continue;
    }
    // Targets of the closed-form kernels on this machine; the grid types have none.
    const bool mvc = kind == CoordKind::MeanValue;
    const bool targets = with_targets && (kind == CoordKind::MeanValue || kind == CoordKind::Green);
    Binding b;
    const BindTimes t = time_bind(s.character, s.cage, kind, threads, type.on_grid ? (quick ? 1 : 2) : repeat, &b);
    if (!t.status) {
      std::printf("  %-8s bind failed: %s\n", coord_kind_name(kind), t.status.message.c_str());
      continue;
    }
    std::vector<double> warm(t.seconds.begin() + 1, t.seconds.end()), warm_cpu(t.cpu.begin() + 1, t.cpu.end());
    if (warm.empty()) warm = t.seconds, warm_cpu = t.cpu;
    const double wb = best(warm), wm = median(warm), first = t.seconds.front();
    warm_best[kind] = wb;
    const double ns = ns_per_pair(wb, threads, nv, nf), ns_med = ns_per_pair(wm, threads, nv, nf);
    const double ns_cpu = ns_per_pair(best(warm_cpu), 1, nv, nf);  // CPU seconds already sum the threads
    const double ns_target = mvc ? 12.0 : 15.0;
    if (type.on_grid)  // its cost is the grid solve, not vertex-face pairs
      std::printf("  %-8s bind first %.3f s, best %.3f s (grid %d)", coord_kind_name(kind), first, best(t.seconds),
                  g_params.grid());
    else
      std::printf("  %-8s bind first %.3f s, warm best %.3f s median %.3f s; %.2f ns/pair/thread (median %.2f)",
                  coord_kind_name(kind), first, wb, wm, ns, ns_med);
    if (targets) {
      std::printf("  [<= %.0f ns: %s]", ns_target, verdict(ns <= ns_target));
      if (nv >= 200000 && nc >= 500) {
        const double s_target = mvc ? 1.5 : 2.0;
        std::printf(" [<= %.1f s: %s]", s_target, verdict(wb <= s_target));
        // A cold bind is timed twice. On memory the system had just in use (a child that only wrote as
        // many bytes exited right before): a fresh process, fresh page tables, cold caches, the binding's
        // own cold cost. And on memory as a new process usually gets it on a virtual machine that hands
        // freed memory back to its host (free page reporting: within a few seconds here), which the host
        // must back again at the first touch of every page, whatever the page size; the first touch alone
        // of as many bytes, after the same wait, shows that share.
        const long cols = vertex_columns(kind, s.cage) + face_columns(kind, s.cage);
        const double mb = static_cast<double>(nv) * static_cast<double>(cols) * 8.0 / 1e6;
        const double warm_system = median(std::vector<double>(t.system.begin() + 1, t.system.end()));
        const auto host_takes_back = [] { std::this_thread::sleep_for(std::chrono::seconds(4)); };
        double cold = 0, cold_system = 0, touch = 0, touch_system = 0;
        host_takes_back();
        if (first_touch(nv, cols, threads, touch, touch_system))
          std::printf(
              "\n        first touch alone of %.0f MB in a fresh process, nothing computed: %.3f s, kernel time %.2f s",
              mb, touch, touch_system);
        if (cold_bind(s.character, s.cage, kind, threads, cold, cold_system))
          std::printf(
              "\n        cold (fresh process, on the memory that first touch just freed) %.3f s, kernel time %.2f s"
              " [cold - warm %.3f s <= 0.2 s: %s]",
              cold, cold_system, cold - wb, verdict(cold - wb <= 0.2));
        host_takes_back();
        if (cold_bind(s.character, s.cage, kind, threads, cold, cold_system))
          std::printf(
              "\n        cold (fresh process, after the same wait) %.3f s, kernel time %.2f s; warm kernel time"
              " %.2f s [cold - warm %.3f s <= 0.2 s: %s]",
              cold, cold_system, warm_system, cold - wb, verdict(cold - wb <= 0.2));
      }
    }
    // Targets relative to a reference type bound on the same scene (quad types: on a quad cage, the
    // reference binding its triangles).
    for (const RelativeTarget& r : relative_targets())
      if (with_targets && r.kind == kind && warm_best.count(r.reference) && (!r.quad_scene || s.cage.has_quads())) {
        const double ratio = wb / warm_best[r.reference];
        std::printf("  [%.2fx %s <= %.0fx: %s]", ratio, coord_kind_name(r.reference), r.ratio,
                    verdict(ratio <= r.ratio));
      }
    if (!type.on_grid)
      std::printf(
          "\n        CPU time: %.2f ns/pair (best warm; the threads' CPU seconds, so waiting for a core does not "
          "count)",
          ns_cpu);
    if (targets) std::printf("  [<= %.0f ns: %s]", ns_target, verdict(ns_cpu <= ns_target));
    std::printf("\n");
    if (!t.status.warnings.empty()) std::printf("        (%s)\n", t.status.warnings.front().c_str());

    const Eigen::MatrixXd P = random_pose(s.cage, 3);
    std::vector<double> dd, df, dm;
    for (int r = 0; r < std::max(3, repeat); ++r) {
      const auto t0 = Clock::now();
      const Eigen::MatrixXd D = b.deform(P);
      dd.push_back(seconds_since(t0));
      if (D.rows() != nv) std::printf("  deform failed\n");
    }
    // The viewer's pose keeps two float copies of the binding: timed when they fit beside it.
    const double pose_gb = 8.0 * static_cast<double>(nv) * static_cast<double>(b.W().cols() + b.Psi().cols()) / 1e9;
    if (pose_gb > 6.0) {
      std::printf(
          "        deform (double weights) best %.2f ms; re-pose and drag not timed (the viewer's float "
          "copies would take %.1f GB more)\n",
          1e3 * best(dd), pose_gb);
      continue;
    }
    PosedCharacter pose(b, threads);
    for (int r = 0; r < std::max(10, repeat); ++r) {
      const auto t0 = Clock::now();
      pose.set_pose(r % 2 ? P : s.cage.V);
      df.push_back(seconds_since(t0));
    }
    Eigen::MatrixXd Q = P;
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> pick(0, static_cast<int>(nc) - 1);
    for (int r = 0; r < 50; ++r) {
      std::vector<int> moved;
      for (int k = 0; k < 5; ++k) moved.push_back(pick(rng));
      for (int j : moved) Q.row(j) += Eigen::RowVector3d(0.001, -0.002, 0.0015);
      const auto t0 = Clock::now();
      pose.move_handles(moved, Q);
      dm.push_back(seconds_since(t0));
    }
    std::printf(
        "        deform (double weights) best %.2f ms median %.2f ms; re-pose (float) best %.2f ms median %.2f ms",
        1e3 * best(dd), 1e3 * median(dd), 1e3 * best(df), 1e3 * median(df));
    if (targets && mvc && nv >= 200000 && nc >= 500) std::printf(" [<= 14 ms: %s]", verdict(best(df) <= 0.014));
    std::printf("; 5-handle drag best %.3f ms median %.3f ms", 1e3 * best(dm), 1e3 * median(dm));
    if (targets && nv >= 200000) std::printf(" [<= 2 ms: %s]", verdict(best(dm) <= 0.002));
    drag_best[kind] = best(dm);
    for (const RelativeTarget& r : drag_targets())
      if (with_targets && r.kind == kind && drag_best.count(r.reference)) {
        const double ratio = best(dm) / drag_best[r.reference];
        std::printf(" [%s's drag %.3f ms: %.2fx <= %.0fx: %s]", coord_kind_name(r.reference),
                    1e3 * drag_best[r.reference], ratio, r.ratio, verdict(ratio <= r.ratio));
      }
    std::printf("\n");
  }
  std::printf("  peak memory so far: %.0f MB\n", peak_rss_mb());
}

/// Resident memory of this process now, in MB.
double current_rss_mb() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

/// Bind time targets of the types optimised on the grid: a multiple of harmonic coordinates' bind on the
/// same grid, and seconds at grid 64 (on the generated blob only: the real pairs differ in size).
struct GridTarget {
  CoordKind kind;
  double ratio, seconds_at_64;
};

/// One row of the grid section's summary: a pair on a grid, each grid type's bind seconds (0: not run).
struct GridRow {
  std::string pair;
  int grid = 0;
  long inside = 0;
  std::map<CoordKind, double> seconds;
};

/// The grid types (coord_types.h: on_grid) on each of `grids`: one bind each in a fresh process, its wall
/// time and its peak memory above the process's at the start; the optimised types against harmonic.
/// Each grid's line gives its nodes and how many lie inside the cage (a thin character has few).
void bench_grid_types(const std::string& name, const Mesh& character, const Mesh& cage, int threads,
                      const std::vector<int>& grids, bool absolute_targets, std::vector<GridRow>& rows) {
  const std::vector<GridTarget> targets = {{CoordKind::BoundedBiharmonic, 5.0, 10.0},
                                           {CoordKind::LocalBarycentric, 10.0, 20.0}};
  std::printf("\ngrid types, %s: %ld vertices, cage %ld vertices, %d threads (one bind each, in a fresh process)\n",
              name.c_str(), character.vertex_count(), cage.vertex_count(), threads);
  const CoordParams saved = g_params;
  for (int grid : grids) {
    g_params[CoordParamId::Grid] = grid;
    GridRow row{name, grid, 0, {}};
    {
      Status result;
      harmonic_detail::HarmonicSystem sys;
      if (harmonic_detail::harmonic_system(cage, grid, sys, result, {}, threads)) {
        row.inside = sys.unknowns();
        std::printf("  grid %3d: %d x %d x %d nodes, %ld inside the cage (%.1f%%)\n", grid, sys.g.n[0], sys.g.n[1],
                    sys.g.n[2], row.inside,
                    100.0 * static_cast<double>(row.inside) / static_cast<double>(sys.g.size()));
      }
    }
    // The optimised types keep several copies of the fields (#inside nodes × #C doubles): skip what would
    // not fit in this machine's memory.
    const double fields_gb = 8.0 * static_cast<double>(row.inside) * static_cast<double>(cage.vertex_count()) / 1e9;
    double harmonic = 0;
    for (const CoordType& type : coord_types()) {
      if (!type.on_grid) continue;
      if (type.kind != CoordKind::Harmonic &&
          8.0 * fields_gb > 0.6 * static_cast<double>(app::available_memory_bytes()) / 1e9) {
        std::printf("  grid %3d %-8s not run (about %.0f GB of fields)\n", grid, type.token, 8.0 * fields_gb);
        continue;
      }
      double seconds = 0, peak = 0;
      const bool ok = in_fresh_process(
          [&](double& wall, double& mb) {
            app::reset_peak_memory();
            const double base = current_rss_mb();
            Binding b;
            const BindSample one = bind_once(character, cage, type.kind, threads, b);
            wall = one.seconds;
            mb = app::peak_memory_mb() - base;
            return static_cast<bool>(one.status);
          },
          seconds, peak);
      if (!ok) {
        std::printf("  grid %3d %-8s bind failed\n", grid, type.token);
        continue;
      }
      row.seconds[type.kind] = seconds;
      if (type.kind == CoordKind::Harmonic) harmonic = seconds;
      std::printf("  grid %3d %-8s bind %8.3f s, peak memory %6.0f MB", grid, type.token, seconds, peak);
      for (const GridTarget& t : targets)
        if (t.kind == type.kind) {
          if (harmonic > 0)
            std::printf("  [%.2fx harmonic <= %.0fx: %s]", seconds / harmonic, t.ratio,
                        verdict(seconds <= t.ratio * harmonic));
          if (grid == 64 && absolute_targets)
            std::printf(" [<= %.0f s: %s]", t.seconds_at_64, verdict(seconds <= t.seconds_at_64));
        }
      std::printf("\n");
      std::fflush(stdout);
    }
    rows.push_back(std::move(row));
  }
  g_params = saved;
}

/// The grid section's summary: per pair and grid, harmonic's bind and the optimised types' against it.
void print_grid_summary(const std::vector<GridRow>& rows) {
  std::printf("\ngrid types, summary (bind seconds; bbw <= 5x and lbc <= 10x harmonic on the same grid)\n");
  int pass = 0, miss = 0;
  for (const GridRow& r : rows) {
    const auto at = [&](CoordKind k) {
      const auto it = r.seconds.find(k);
      return it == r.seconds.end() ? 0.0 : it->second;
    };
    const double h = at(CoordKind::Harmonic);
    std::printf("  %-44s grid %3d %8ld inside  harmonic %8.3f s", r.pair.c_str(), r.grid, r.inside, h);
    for (const auto& [kind, ratio] :
         {std::pair{CoordKind::BoundedBiharmonic, 5.0}, std::pair{CoordKind::LocalBarycentric, 10.0}}) {
      const double t = at(kind);
      if (h > 0 && t > 0) {
        const bool ok = t <= ratio * h;
        (ok ? pass : miss) += 1;
        std::printf("  %s %8.3f s %6.2fx %s", coord_kind_name(kind), t, t / h, verdict(ok));
      } else {
        std::printf("  %s %8s %7s %s", coord_kind_name(kind), "-", "", "    ");
      }
    }
    std::printf("\n");
  }
  std::printf("  %d PASS, %d MISS\n", pass, miss);
}

/// The pairs of the grid section besides the blob: the shared characters in their published cages, and
/// cages of `cage_sizes` vertices generated around the ogre (none when the shared data is absent).
std::vector<Scene> grid_pairs(bool quick, const std::vector<long>& cage_sizes, int threads) {
  const std::string data = std::string(CAGELAB_ASSETS_DIR) + "/../../shared/data/";
  std::vector<Scene> pairs;
  if (!std::filesystem::exists(data)) {
    std::printf("(../shared/data not found: the grid section times the generated blob only)\n");
    return pairs;
  }
  struct Named {
    const char *name, *mesh, *cage;
  };
  std::vector<Named> shared = {{"arm (shared data)", "arm/arm.obj", "arm/arm_cage.obj"}};
  if (!quick) {
    shared.push_back({"manhead (shared data)", "manhead/ManHead.obj", "manhead/manhead_cage_tri.obj"});
    shared.push_back({"spikybox (shared data)", "spikybox/SpikyBox.obj", "spikybox/spikybox_cage_tri.obj"});
    shared.push_back({"ogre (shared data)", "ogre/Ogre.obj", "ogre/ogre_cage_tri.obj"});
  }
  for (const Named& n : shared) {
    Scene s{n.name, {}, {}};
    const Status a = read_mesh(data + n.mesh, s.character), b = a ? read_mesh(data + n.cage, s.cage) : a;
    if (a && b)
      pairs.push_back(std::move(s));
    else
      std::printf("(%s: %s)\n", n.name, (a ? b : a).message.c_str());
  }
  Mesh ogre;
  if (cage_sizes.empty() || !read_mesh(data + "ogre/Ogre.obj", ogre)) return pairs;
  for (long n : cage_sizes) {
    CageGenOptions opt;
    opt.vertices = n;
    opt.threads = threads;
    Scene s{"ogre in a generated " + std::to_string(n) + "-vertex cage", ogre, {}};
    const Status g = cagelab::generate_cage(ogre, opt, s.cage);
    if (g) {
      s.name = "ogre in a generated cage of " + std::to_string(s.cage.vertex_count()) + " vertices";
      pairs.push_back(std::move(s));
    } else {
      std::printf("(cage of %ld vertices around the ogre: %s)\n", n, g.message.c_str());
    }
  }
  return pairs;
}

int run_csv(const std::string& mesh_path, const std::string& cage_path, const std::string& coords, int threads,
            int repeat) {
  Mesh character, cage;
  Status s = read_mesh(mesh_path, character);
  if (!s) return std::fprintf(stderr, "cagelab-bench: %s\n", s.message.c_str()), 1;
  s = read_mesh(cage_path, cage);
  if (!s) return std::fprintf(stderr, "cagelab-bench: %s\n", s.message.c_str()), 1;
  CoordKind kind;
  if (!parse_coord_kind(coords, kind) || kind == CoordKind::None)
    return std::fprintf(stderr, "cagelab-bench: --coords must be %s, not '%s'\n", coord_tokens().c_str(),
                        coords.c_str()),
           1;
  const int nt = resolve_thread_count(threads);
  std::printf(
      "coords,vertices,cage_vertices,cage_faces,threads,run,cold,seconds,ns_per_pair,cpu_seconds,cpu_ns_per_pair,peak_"
      "mb\n");
  for (int r = 0; r < repeat; ++r) {
    Binding b;
    const BindSample one = bind_once(character, cage, kind, nt, b);
    const double sec = one.seconds, cpu = one.cpu;
    if (!one.status) return std::fprintf(stderr, "cagelab-bench: %s\n", one.status.message.c_str()), 1;
    std::printf("%s,%ld,%ld,%ld,%d,%d,%d,%.6f,%.3f,%.6f,%.3f,%.0f\n", coord_kind_name(kind), character.vertex_count(),
                cage.vertex_count(), cage.face_count(), nt, r, r == 0 ? 1 : 0, sec,
                ns_per_pair(sec, nt, character.vertex_count(), cage.face_count()), cpu,
                ns_per_pair(cpu, 1, character.vertex_count(), cage.face_count()), peak_rss_mb());
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  app::keep_freed_memory_for_reuse();  // as the viewer does
  CLI::App app{"cagelab-bench: binding and deformation timings of every coordinate type"};
  std::string mesh, cage, coords = "mvc";
  int threads = 0, repeat = 0;
  bool csv = false, quick = false;
  std::vector<int> grids;
  app.add_option("--mesh", mesh, "Character mesh (.obj .off .ply) for a single-pair run");
  app.add_option("--cage", cage, "Closed triangle cage for a single-pair run");
  app.add_option("--coords", coords, coord_tokens() + " (single-pair run)");
  app::add_coord_param_options(&app, g_params);
  app.add_option("--threads", threads, "Worker threads (0 = all cores)")->check(CLI::Range(0, 1024));
  app.add_option("--repeat", repeat, "Binds per measurement (default 5, 3 with --quick)")->check(CLI::Range(1, 1000));
  app.add_flag("--csv", csv, "Print one CSV row per bind (single-pair run)");
  app.add_flag("--quick", quick, "Small scenes only, a few seconds");
  std::vector<std::string> only;
  app.add_option("--only", only,
                 "Run only these parts: binds (every type, and the cage check), grids (the grid types on the "
                 "--grids), streaming (mesh and weights files, one-pose commands), cage (generation), fit (posing by "
                 "the character); default: all")
      ->check(CLI::IsMember({"binds", "grids", "streaming", "cage", "fit"}));
  app.add_option("--grids", grids, "Grids of the grid types' section (default 32,64,128; 16,32 with --quick)")
      ->delimiter(',')
      ->check(CLI::Range(8, 256));
  CLI11_PARSE(app, argc, argv);

  if (!mesh.empty() || !cage.empty() || csv) {
    if (mesh.empty() || cage.empty()) {
      std::fprintf(stderr, "cagelab-bench: a single-pair run needs both --mesh and --cage\n");
      return 1;
    }
    return run_csv(mesh, cage, coords, threads, repeat > 0 ? repeat : 5);
  }

  const int nt = resolve_thread_count(threads);
  if (repeat <= 0) repeat = quick ? 3 : 5;
  std::printf("cagelab-bench: %d threads, %d binds per measurement (wall clock; targets for this 2-core machine)\n", nt,
              repeat);
  const Mesh cage160 = uv_cage(13, 13);  // 158 vertices, 312 faces
  const Mesh cage500 = uv_cage(21, 25);  // 502 vertices, 1000 faces
  if (grids.empty()) grids = quick ? std::vector<int>{16, 32} : std::vector<int>{32, 64, 128};
  const auto grid_section = [&] {
    const long n = quick ? 5000 : 50000;
    std::vector<GridRow> rows;
    bench_grid_types("generated blob " + std::to_string(n / 1000) + "k in 158-vertex cage", blob_character(n), cage160,
                     nt, grids, true, rows);
    for (const Scene& p : grid_pairs(quick, quick ? std::vector<long>{} : std::vector<long>{50, 150, 400}, nt))
      bench_grid_types(p.name, p.character, p.cage, nt, grids, false, rows);
    print_grid_summary(rows);
  };
  const auto part = [&](const char* name) {
    return only.empty() || std::find(only.begin(), only.end(), name) != only.end();
  };
  std::vector<Scene> scenes;
  if (quick) {
    scenes.push_back({"generated blob 5k in 160-vertex cage", blob_character(5000), cage160});
    scenes.push_back({"generated blob 10k in 500-vertex cage", blob_character(10000), cage500});
    scenes.push_back({"generated blob 5k in a cage of 96 quads", blob_character(5000), quad_cage(4)});
  } else {
    scenes.push_back({"generated blob 200k in 500-vertex cage", blob_character(200000), cage500});
    scenes.push_back({"generated blob 50k in a cage of 216 non-planar quads", blob_character(50000), quad_cage(6)});
    for (long n : {10000L, 50000L, 200000L})
      for (const Mesh* c : {&cage160, &cage500}) {
        if (n == 200000 && c == &cage500) continue;
        scenes.push_back({"generated blob " + std::to_string(n / 1000) + "k in " + std::to_string(c->vertex_count()) +
                              "-vertex cage",
                          blob_character(n), *c});
      }
    const std::string ogre = std::string(CAGELAB_ASSETS_DIR) + "/../../shared/data/ogre/";
    Scene s{"ogre (shared data)", {}, {}};
    if (std::filesystem::exists(ogre + "Ogre.obj") && read_mesh(ogre + "Ogre.obj", s.character).ok &&
        read_mesh(ogre + "ogre_cage_tri.obj", s.cage).ok)
      scenes.push_back(std::move(s));
    else
      std::printf("(../shared/data/ogre not found: skipped)\n");
    Scene q{"ogre in its cage of 103 quads and 26 triangles (shared data)", {}, {}};
    if (std::filesystem::exists(ogre + "Ogre.obj") && read_mesh(ogre + "Ogre.obj", q.character).ok &&
        read_mesh(ogre + "Ogre_Cage.obj", q.cage).ok)
      scenes.push_back(std::move(q));
  }
  if (part("binds")) {
    for (const Scene& s : scenes) bench_scene(s, nt, repeat, true, quick);
    std::printf("\npeak memory (ru_maxrss): %.0f MB\n", peak_rss_mb());
    bench_outside_check(scenes.front(), nt);
  }
  if (part("grids")) grid_section();
  // One pose of a 640k-vertex character in a cage of 780 faces, stored and streamed.
  if (part("streaming"))
    app::bench_streaming(blob_character(quick ? 20000 : 640000), quick ? cage160 : uv_cage(14, 30), nt, quick,
                         [](const auto& measure, double& a, double& b) { return in_fresh_process(measure, a, b); });
  // Posing by the character: the fit error on the shared data, and a drag step in a 402-vertex cage.
  if (part("fit")) app::bench_fit_pose(blob_character(quick ? 5000 : 20000), uv_cage(21, 20), nt, quick);
  // A 150-vertex cage of generated characters of 50k and 200k vertices (10k with --quick), last: it
  // resets the peak memory count to measure its own.
  if (part("cage")) app::bench_cage_generation(nt, quick);
  return 0;
}
