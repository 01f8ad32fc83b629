#include "app/bench/fit_bench.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "cagelab/bind.h"
#include "cagelab/fit_pose.h"
#include "cagelab/io/read_mesh.h"

namespace cagelab::app {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

/// This thread's CPU time in ms: unlike the wall clock, it does not count waiting for a core.
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

/// `n` distinct vertices of `truth` at their positions there, drawn with `seed`.
std::vector<PosePin> random_pins(const Eigen::MatrixXd& truth, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<long> pick(0, truth.rows() - 1);
  std::vector<PosePin> pins;
  while (static_cast<long>(pins.size()) < std::min<long>(n, truth.rows())) {
    const long v = pick(rng);
    if (std::none_of(pins.begin(), pins.end(), [&](const PosePin& p) { return p.vertex == v; }))
      pins.push_back({v, truth.row(v)});
  }
  return pins;
}

void fit_error_rows(const std::string& name, const std::string& dir, const std::string& mesh,
                    const std::string& cage_file, const std::string& pose_file, int threads, int seeds) {
  Mesh character, cage, pose;
  if (!read_mesh(dir + mesh, character) || !read_mesh(dir + cage_file, cage) || !read_mesh(dir + pose_file, pose)) {
    std::printf("  %-10s (not readable: skipped)\n", name.c_str());
    return;
  }
  Binding b;
  BindOptions bo;
  bo.threads = threads;
  if (!cagelab::bind(character, cage, CoordKind::MeanValue, b, {}, bo)) {
    std::printf("  %-10s (bind failed: skipped)\n", name.c_str());
    return;
  }
  const Eigen::MatrixXd truth = b.deform(pose.V);
  const double diag = bbox_diagonal(character.V);
  for (PosePrior prior : {PosePrior::Laplacian, PosePrior::Arap}) {
    FitPoseOptions o;
    o.prior = prior;
    std::vector<double> err, ms;
    for (int seed = 0; seed < seeds; ++seed) {
      const std::vector<PosePin> pins = random_pins(truth, 30, static_cast<unsigned>(seed));
      Eigen::MatrixXd P;
      const auto t0 = Clock::now();
      if (!fit_pose(b, pins, {}, o, P)) return;
      ms.push_back(ms_since(t0));
      err.push_back(100.0 * (b.deform(P, threads) - truth).rowwise().norm().mean() / diag);
    }
    double mean = 0;
    for (double e : err) mean += e / static_cast<double>(err.size());
    std::sort(ms.begin(), ms.end());
    std::printf(
        "  %-10s %4ld cage vertices  %-9s mean error %.3f%% of the diagonal (worst draw %.3f%%)  solve %.1f ms\n",
        name.c_str(), cage.vertex_count(), prior == PosePrior::Arap ? "arap" : "laplacian", mean,
        *std::max_element(err.begin(), err.end()), ms[ms.size() / 2]);
  }
}

}  // namespace

void bench_fit_pose(const Mesh& character, const Mesh& cage, int threads, bool quick) {
  std::printf(
      "\nfit-pose: 30 random character vertices at their positions under a published cage pose (mean "
      "value coordinates), the whole truth's mean vertex error over %d draws (target: at most 1%%)\n",
      quick ? 2 : 8);
  const std::string data = std::string(CAGELAB_ASSETS_DIR) + "/../../shared/data/";
  if (!std::filesystem::is_directory(data)) {
    std::printf("  (../shared/data not found: skipped)\n");
  } else {
    const int seeds = quick ? 2 : 8;
    fit_error_rows("ogre", data + "ogre/", "Ogre.obj", "Ogre_Cage.obj", "Ogre_Cage_Deformed.obj", threads, seeds);
    fit_error_rows("manhead", data + "manhead/", "ManHead.obj", "ManHead_Cage.obj", "ManHead_Cage_Deformed.obj",
                   threads, seeds);
    fit_error_rows("spikybox", data + "spikybox/", "SpikyBox.obj", "SpikyBox_Cage.obj", "SpikyBox_Cage_Deformed.obj",
                   threads, seeds);
  }

  // A drag: 30 pins, one of them moved a little per step, each step warm-started from the last pose.
  Binding b;
  BindOptions bo;
  bo.threads = threads;
  if (!cagelab::bind(character, cage, CoordKind::MeanValue, b, {}, bo)) return;
  const Eigen::MatrixXd rest = b.deform(cage.V);
  const std::vector<PosePin> pins = random_pins(rest, 30, 1);
  std::vector<long> vertices;
  Eigen::MatrixXd T(static_cast<long>(pins.size()), 3);
  for (size_t k = 0; k < pins.size(); ++k) {
    vertices.push_back(pins[k].vertex);
    T.row(static_cast<long>(k)) = pins[k].target;
  }
  const FitPoseOptions o = FitPoseOptions::drag();
  FitPoseSolver solver;
  const auto t0 = Clock::now();
  if (!solver.setup(b, vertices, {}, o)) return;
  const double setup_ms = ms_since(t0);
  const double step = 0.004 * bbox_diagonal(cage.V);
  Eigen::MatrixXd P = cage.V;
  std::vector<double> ms, cpu;
  int iterations = 0;
  const int steps = quick ? 30 : 100;
  for (int s = 0; s < steps; ++s) {
    T.row(0) += Eigen::RowVector3d(step, 0.5 * step, 0);
    const auto t1 = Clock::now();
    const double c1 = thread_cpu_ms();
    if (!solver.solve(T, P, P)) return;
    cpu.push_back(thread_cpu_ms() - c1);
    ms.push_back(ms_since(t1));
    iterations += solver.last_iterations();
  }
  std::sort(ms.begin(), ms.end());
  std::sort(cpu.begin(), cpu.end());
  std::printf(
      "  drag step, %ld-vertex cage, %ld vertices, 30 pins: median %.2f ms, slowest %.2f ms (thread CPU "
      "time: median %.2f, slowest %.2f ms; %.1f iterations per step; target: at most 10 ms); new pin set "
      "(factor) %.1f ms\n",
      cage.vertex_count(), character.vertex_count(), ms[ms.size() / 2], ms.back(), cpu[cpu.size() / 2], cpu.back(),
      static_cast<double>(iterations) / steps, setup_ms);
}

}  // namespace cagelab::app
