#include "app/bench/stream_bench.h"

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <utility>

#include "cagelab/bind.h"
#include "cagelab/stream_bind.h"
#include "app/state/memory_policy.h"
#include "cagelab/io/read_mesh.h"
#include "cagelab/io/write_mesh.h"
#include "cagelab/weights_io.h"

namespace cagelab::app {

bool reset_peak_memory() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  return static_cast<bool>(out);
}

/// Peak resident memory of this process since the last reset_peak_memory, in MB (VmHWM).
double peak_memory_mb() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmHWM:") {
      double kb = 0;
      in >> kb;
      return kb / 1024.0;
    }
    std::getline(in, key);
  }
  return -1.0;
}

namespace {

using StreamClock = std::chrono::steady_clock;

double stream_seconds_since(StreamClock::time_point t0) {
  return std::chrono::duration<double>(StreamClock::now() - t0).count();
}

/// User + system CPU seconds of this process.
double stream_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// A closed-ish surface of about `n` vertices (a grid of rings) with coordinates at full precision:
/// the kind of text a scanned character is.
Mesh stream_bench_surface(long n) {
  const long w = 800, h = std::max(2L, n / w);
  Mesh m;
  m.V.resize(w * h, 3);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (long i = 0; i < m.V.size(); ++i) m.V.data()[i] = u(rng);
  m.F.resize(2 * w * (h - 1), 3);
  long f = 0;
  for (long j = 0; j + 1 < h; ++j)
    for (long i = 0; i < w; ++i) {
      const int a = int(j * w + i), b = int(j * w + (i + 1) % w), c = a + int(w), d = b + int(w);
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
  return m;
}

struct Rate {
  double mb = 0, wall = 0, cpu = 0;
};

template <class Fn>
Rate timed(double mb, Fn&& fn) {
  Rate r;
  r.mb = mb;
  const double c0 = stream_cpu_seconds();
  const auto t0 = StreamClock::now();
  if (!fn()) return Rate{};
  r.wall = stream_seconds_since(t0);
  r.cpu = stream_cpu_seconds() - c0;
  return r;
}

/// "68 MB: 0.25 s, 270 MB/s (CPU 0.24 s)".
void print_rate(const char* what, const Rate& r) {
  std::printf("%s %.2f s, %.0f MB/s (CPU %.2f s, %.0f MB per CPU second)", what, r.wall, r.mb / r.wall, r.cpu,
              r.mb / r.cpu);
}

void bench_mesh_files(const std::filesystem::path& dir, bool quick) {
  const Mesh m = stream_bench_surface(quick ? 40000 : 640000);
  const std::pair<const char*, const char*> formats[] = {{".obj", "OBJ"}, {".off", "OFF"}, {".ply", "ascii PLY"}};
  for (const auto& [ext, label] : formats) {
    const std::string path = (dir / (std::string("surface") + ext)).string();
    WriteOptions ascii;
    ascii.binary_ply = false;
    const Rate w = timed(0, [&] { return write_mesh(path, m, ascii).ok; });
    const double mb = double(std::filesystem::file_size(path)) / 1e6;
    Rate r;
    Mesh back;
    for (int k = 0; k < 3; ++k) {  // the best of three reads (the file is in the page cache)
      const Rate one = timed(mb, [&] { return read_mesh(path, back).ok; });
      if (one.wall > 0 && (r.wall == 0 || one.wall < r.wall)) r = one;
    }
    const bool same = back.V == m.V && back.F == m.F;
    std::printf("  %s, %ld vertices (%.0f MB): ", label, m.vertex_count(), mb);
    print_rate("write", Rate{mb, w.wall, w.cpu});
    std::printf("; ");
    print_rate("read", r);
    std::printf("%s [read >= 200 MB/s: %s]\n", same ? "" : " READ BACK DIFFERENT",
                r.wall > 0 && mb / r.wall >= 200 ? "PASS" : "MISS");
  }
}

void bench_weights_file(const std::filesystem::path& dir, long rows, long cols, int threads) {
  Eigen::MatrixXd W(rows, cols);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0, 1e-2);
  for (long i = 0; i < W.size(); ++i) W.data()[i] = u(rng);
  const std::string path = (dir / "weights.txt").string();
  const Rate w = timed(0, [&] { return write_weights(path, W, Eigen::MatrixXd(), threads).ok; });
  const double mb = double(std::filesystem::file_size(path)) / 1e6;
  WeightsFile back;
  const Rate r = timed(mb, [&] { return read_weights(path, rows, cols, 0, back, CoordKind::None, threads).ok; });
  std::printf("  weights %ld x %ld (%.0f MB of text): ", rows, cols, mb);
  print_rate("write", Rate{mb, w.wall, w.cpu});
  std::printf("; ");
  print_rate("read", r);
  std::printf("%s [read >= 400 MB/s: %s]\n", back.W == W ? "" : " READ BACK DIFFERENT",
              r.wall > 0 && mb / r.wall >= 400 ? "PASS" : "MISS");
}

void bench_one_pose(const Mesh& character, const Mesh& cage, int threads, const ChildRunner& in_child) {
  const CoordKind kind = CoordKind::Green;
  Eigen::MatrixXd pose = cage.V;
  for (Eigen::Index i = 0; i < pose.rows(); ++i) pose.row(i) *= 1.0 + 0.05 * std::sin(double(i));
  BindOptions options;
  options.threads = threads;
  const double weights_mb = binding_bytes(kind, character.vertex_count(), cage.vertex_count(), cage.face_count()) / 1e6;
  std::printf("  one pose, %s, %ld vertices in a cage of %ld vertices / %ld faces (%.0f MB of weights):\n",
              coord_kind_label(kind), character.vertex_count(), cage.vertex_count(), cage.face_count(), weights_mb);
  // Each in a fresh process, its peak memory counted from there: seconds and peak MB.
  const auto stored = [&](double& seconds, double& peak) {
    reset_peak_memory();
    const auto t0 = StreamClock::now();
    Binding b;
    if (!cagelab::bind(character, cage, kind, b, {}, options)) return false;
    const Eigen::MatrixXd V = b.deform(pose, threads);
    seconds = stream_seconds_since(t0);
    peak = peak_memory_mb();
    return V.rows() == character.vertex_count();
  };
  const auto warm_bind = [&](double& seconds, double& peak) {  // a second bind, on the first one's memory
    Binding b;
    if (!cagelab::bind(character, cage, kind, b, {}, options)) return false;
    b = Binding();
    const auto t0 = StreamClock::now();
    if (!cagelab::bind(character, cage, kind, b, {}, options)) return false;
    seconds = stream_seconds_since(t0);
    peak = 0;
    return true;
  };
  const auto streamed = [&](double& seconds, double& peak) {
    reset_peak_memory();
    const auto t0 = StreamClock::now();
    Eigen::MatrixXd V;
    if (!cagelab::deform_streaming(character, cage, kind, pose, V, {}, options)) return false;
    seconds = stream_seconds_since(t0);
    peak = peak_memory_mb();
    return V.rows() == character.vertex_count();
  };
  double stored_s = 0, stored_mb = 0, warm_s = 0, unused = 0, streamed_s = 0, streamed_mb = 0;
  const bool stored_ok = in_child(stored, stored_s, stored_mb);
  const bool warm_ok = stored_ok && in_child(warm_bind, warm_s, unused);
  if (stored_ok)
    std::printf("    stored weights: bind + deform %.2f s, peak %.0f MB\n", stored_s, stored_mb);
  else
    std::printf("    stored weights: failed (out of memory?)\n");
  if (warm_ok) std::printf("    warm bind (the second in a process) %.2f s\n", warm_s);
  if (!in_child(streamed, streamed_s, streamed_mb)) {
    std::printf("    streamed: failed\n");
    return;
  }
  std::printf("    streamed: deform %.2f s, peak %.0f MB [peak <= 1 GB: %s]", streamed_s, streamed_mb,
              streamed_mb <= 1024 ? "PASS" : "MISS");
  if (warm_ok)
    std::printf(" [%.2fx the warm bind <= 2x: %s]", streamed_s / warm_s, streamed_s <= 2.0 * warm_s ? "PASS" : "MISS");
  std::printf("\n");
}

}  // namespace

void bench_streaming(const Mesh& character, const Mesh& cage, int threads, bool quick, const ChildRunner& in_child) {
  namespace fs = std::filesystem;
  std::printf("\nfiles and one-pose commands (wall clock; CPU time beside it: waiting for a core does not count)\n");
  const fs::path dir = fs::temp_directory_path() / ("cagelab-bench-stream-" + std::to_string(::getpid()));
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    std::printf("  cannot create %s: skipped\n", dir.string().c_str());
    return;
  }
  bench_mesh_files(dir, quick);
  // About 1 GB and 2 GB of text (a few MB with --quick).
  bench_weights_file(dir, quick ? 10000 : 50000, 1000, threads);
  if (!quick) bench_weights_file(dir, 200000, 500, threads);
  fs::remove_all(dir, ec);
  bench_one_pose(character, cage, threads, in_child);
}

}  // namespace cagelab::app
