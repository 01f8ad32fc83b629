#pragma once
/// Streamed binding: the coordinates of a character computed block of vertices after block, each block
/// used (posed, or written to a weights file) and dropped, so that the whole W (#V×#C) and Psi
/// (#V×#CF) are never held. Memory is O(#V + threads × block × (#C + #CF)) beside what the type's
/// own set-up needs (a grid type's solution on its grid); every row equals the whole bind's bit for bit.
///
///   Eigen::MatrixXd V_posed;
///   Status s = deform_streaming(character, cage, CoordKind::Green, C_posed, V_posed, progress, options);
///   s = write_weights_streaming("w.txt", character, cage, CoordKind::Green, progress, options);
///
/// Point-wise types (on_grid false in coord_types.h) bind each block as a character of its own through
/// bind(): their kernels compute every row from that vertex alone, in lanes and blocks that the stream
/// block is a multiple of. The grid types (harmonic, bounded biharmonic, local barycentric) solve their
/// grid once (solve_coordinate_grid) and only interpolate per block.
#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include "precompiled.h"
#include "bind.h"
#include "binding.h"
#include "coord_types.h"
#include "coords/harmonic.h"
#include "coords/parallel_blocks.h"
#include "io/atomic_write.h"
#include "mesh.h"
#include "progress.h"
#include "status.h"
#include "weights_io.h"

namespace cagelab {

/// Rows per streamed block: a multiple of the kernels' row blocks, SIMD lanes and Eigen packets (64),
/// so that a block's rows are computed exactly as in a whole bind.
inline constexpr long kStreamBlock = 2048;

/// Called once per block of character rows [r0, r1), on any worker thread (`worker` in [0, threads)),
/// with the binding of those rows alone (vertex_count() == r1 - r0). A failed Status stops the stream.
using BlockConsumer = std::function<Status(long r0, long r1, const Binding& rows, int worker)>;

namespace stream_detail {

/// Warnings of many blocks as one list: a warning that recurs with other numbers (per-block counts
/// such as "12 of 2048 character vertices lie outside") is kept once with each number summed. A list
/// of vertex indices in parentheses ("(3, 9, 14, ...)": the first few of those a kernel names) holds
/// rows of the block: they are moved to the character's rows and merged, the first five kept, as a
/// whole bind lists them.
class WarningSum {
 public:
  void add(const std::vector<std::string>& warnings, long r0) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const std::string& w : warnings) {
      std::string shape;
      std::vector<long long> numbers, indices;
      bool more = false;
      for (size_t i = 0; i < w.size();) {
        if (w[i] == '(' && index_list(w, i + 1, indices, more, r0, i)) {
          shape += '\x02';
        } else if (w[i] >= '0' && w[i] <= '9') {
          long long x = 0;
          while (i < w.size() && w[i] >= '0' && w[i] <= '9') x = x * 10 + (w[i++] - '0');
          numbers.push_back(x);
          shape += '\x01';
        } else {
          shape += w[i++];
        }
      }
      auto it = std::find_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.shape == shape; });
      if (it == entries_.end()) {
        entries_.push_back({shape, numbers, indices, more});
      } else {
        for (size_t k = 0; k < numbers.size(); ++k) it->numbers[k] += numbers[k];
        it->indices.insert(it->indices.end(), indices.begin(), indices.end());
        it->more = it->more || more;
      }
    }
  }
  /// The merged warnings of a stream over `total` rows: "N of M character vertices" says M = total,
  /// whichever blocks had the warning.
  std::vector<std::string> text(long total) const {
    std::vector<std::string> out;
    for (const Entry& e : entries_) {
      std::vector<long long> idx = e.indices;
      std::sort(idx.begin(), idx.end());
      std::string list = "(";
      for (size_t k = 0; k < std::min<size_t>(5, idx.size()); ++k) list += (k ? ", " : "") + std::to_string(idx[k]);
      list += (e.more || idx.size() > 5 ? ", ...)" : ")");
      std::string w;
      size_t k = 0;
      for (size_t i = 0; i < e.shape.size(); ++i) {
        const char c = e.shape[i];
        if (c == '\x01') {
          const bool of_total = i >= 4 && e.shape.compare(i - 4, 4, " of ") == 0 &&
                                e.shape.compare(i + 1, 19, " character vertices") == 0;
          w += std::to_string(of_total ? total : e.numbers[k]);
          ++k;
        } else {
          w += c == '\x02' ? list : std::string(1, c);
        }
      }
      out.push_back(w);
    }
    return out;
  }

 private:
  struct Entry {
    std::string shape;  // the text with every number replaced by \x01, an index list by \x02
    std::vector<long long> numbers;
    std::vector<long long> indices;  // of the index list, in the character's rows
    bool more = false;               // a block's list ended with "..."
  };
  /// Reads "3, 9, 14)" or "3, 9, 14, ...)" from w[b]: true, with the indices (plus r0) and `end` past
  /// the ")"; false (nothing read) for anything else in parentheses.
  static bool index_list(const std::string& w, size_t b, std::vector<long long>& out, bool& more, long r0,
                         size_t& end) {
    std::vector<long long> got;
    bool dots = false;
    size_t i = b;
    while (i < w.size()) {
      if (w.compare(i, 4, "...)") == 0) {
        dots = true;
        i += 3;
        break;
      }
      if (!(w[i] >= '0' && w[i] <= '9')) return false;
      long long x = 0;
      while (i < w.size() && w[i] >= '0' && w[i] <= '9') x = x * 10 + (w[i++] - '0');
      got.push_back(x + r0);
      if (i < w.size() && w[i] == ')') break;
      if (w.compare(i, 2, ", ") != 0) return false;
      i += 2;
    }
    if (i >= w.size() || w[i] != ')' || got.empty()) return false;
    out.insert(out.end(), got.begin(), got.end());
    more = more || dots;
    end = i + 1;
    return true;
  }
  std::mutex mutex_;
  std::vector<Entry> entries_;
};

/// The character's rows [r0, r1) as a character of its own (vertices only: the kernels read no faces).
inline Mesh character_rows(const Mesh& character, long r0, long r1) {
  Mesh m;
  m.V = character.V.middleRows(r0, r1 - r0);
  m.F.resize(0, 3);
  return m;
}

}  // namespace stream_detail

/// Computes the coordinates of type `kind` of the character (#V vertices) in the cage block after
/// block of `block` rows (a multiple of 64, as kStreamBlock is, so that the kernels' row blocks, SIMD
/// lanes and Eigen packets fall on the same rows as in a whole bind) on `options.threads` threads, and
/// hands each block to `consume`. Fails like bind() (bad input, parameters out of range, an inward cage for face terms,
/// "cancelled" through `progress`, running out of memory) or with the first failure of `consume`;
/// the blocks consumed before a failure are not undone. Warnings of the blocks come back merged.
/// `on_failure`, when given, is called once, on the failing worker, when a block fails: consumers that
/// wait for each other (write_weights_streaming) stop waiting then.
CAGELAB_INLINE Status bind_streaming(const Mesh& character, const Mesh& cage, CoordKind kind,
                                     const BlockConsumer& consume, const Progress& progress = {},
                                     const BindOptions& options = {}, long block = kStreamBlock,
                                     const std::function<void()>& on_failure = {});

/// The deformed character (#V×3) of a posed cage C_posed (#C×3, the cage's faces), streamed: equal
/// bit for bit to bind() followed by Binding::deform(C_posed), without holding W. `V_posed` is left
/// untouched on failure (bad input, a pose of another shape, cancelled, out of memory).
CAGELAB_INLINE Status deform_streaming(const Mesh& character, const Mesh& cage, CoordKind kind,
                                       const Eigen::MatrixXd& C_posed, Eigen::MatrixXd& V_posed,
                                       const Progress& progress = {}, const BindOptions& options = {});

/// Writes the weights file of type `kind` for the character in the cage (the dense layout of
/// weights_io.h, byte for byte what write_weights(path, W, Psi) writes after bind()) while computing:
/// workers compute and format blocks in parallel, and the blocks are written in order, at most a few
/// per thread waiting. Atomic: on failure or cancel no file is left (an existing one is unchanged).
CAGELAB_INLINE Status write_weights_streaming(const std::string& path, const Mesh& character, const Mesh& cage,
                                              CoordKind kind, const Progress& progress = {},
                                              const BindOptions& options = {});

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_STREAM_BIND)

CAGELAB_INLINE Status bind_streaming(const Mesh& character, const Mesh& cage, CoordKind kind,
                                     const BlockConsumer& consume, const Progress& progress, const BindOptions& options,
                                     long block, const std::function<void()>& on_failure) {
  const CoordType* type = find_coord_type(kind);
  if (!type) return Status::error("bind: no coordinate kind chosen");
  const bool grid_type = type->on_grid;  // solved once, then interpolated block by block
  const long nv = character.vertex_count();
  block = std::max(1L, block);
  const int threads = resolve_thread_count(options.threads);
  BindOptions one = options;
  one.threads = 1;
  try {
    // A grid type's set-up first (the part of the progress bar it takes), then the blocks.
    double f0 = 0.0;
    Status result;
    HarmonicGrid grid;
    if (grid_type) {  // bind()'s checks, with its messages, before the solve
      Status s = binding_detail::check_bind_input(character, cage);
      for (const CoordParam& p : coord_params())
        if (s && type->takes(p.id)) {
          const std::string bad = check_coord_param(p.id, options.params[p.id]);
          if (!bad.empty()) s = Status::error("bind: " + bad);
        }
      if (!s) return s;
    }
    if (grid_type) {
      f0 = 0.9;
      const Progress setup = [&](double t) { return report(progress, f0 * t); };
      const Status s = solve_coordinate_grid(kind, cage, options.params, grid, setup, options.threads);
      if (!s) return s;
      result.warnings = s.warnings;
    }
    stream_detail::WarningSum warnings;
    std::mutex error_mutex;
    Status first_error;
    std::atomic<bool> failed{false};
    auto keep = [&](Status s) {
      {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!first_error.ok) return;
        first_error = std::move(s);
        failed.store(true);
      }
      if (on_failure) on_failure();
    };
    const Progress outer = [&](double t) { return !failed.load() && report(progress, f0 + (1.0 - f0) * t); };
    const bool done = parallel_blocks(nv, block, threads, outer, [&](long r0, long r1, int worker) {
      if (failed.load()) return;
      Binding rows;
      Status s;
      if (grid_type) {
        Eigen::MatrixXd W;
        s = harmonic_interpolate(grid, character.V.middleRows(r0, r1 - r0), W);
        if (s) {
          warnings.add(s.warnings, r0);
          s = Binding::from_weights(cage, kind, std::move(W), Eigen::MatrixXd(), rows);
        }
      } else {
        s = bind(stream_detail::character_rows(character, r0, r1), cage, kind, rows, {}, one);
        if (s) warnings.add(s.warnings, r0);
      }
      if (s) s = consume(r0, r1, rows, worker);
      if (!s) keep(std::move(s));
    });
    if (failed.load()) return first_error;
    if (!done) return Status::error("cancelled");
    for (std::string& w : warnings.text(nv)) result.warnings.push_back(std::move(w));
    return result;
  } catch (const std::bad_alloc&) {
    return Status::error("bind: out of memory");
  }
}

CAGELAB_INLINE Status deform_streaming(const Mesh& character, const Mesh& cage, CoordKind kind,
                                       const Eigen::MatrixXd& C_posed, Eigen::MatrixXd& V_posed,
                                       const Progress& progress, const BindOptions& options) {
  if (C_posed.rows() != cage.V.rows() || C_posed.cols() != 3)
    return Status::error("deform: the pose has " + std::to_string(C_posed.rows()) + " vertices but the cage has " +
                         std::to_string(cage.V.rows()));
  Eigen::MatrixXd V;
  try {
    V.resize(character.V.rows(), 3);
  } catch (const std::bad_alloc&) {
    return Status::error("deform: out of memory");
  }
  Status s = bind_streaming(
      character, cage, kind,
      [&](long r0, long r1, const Binding& rows, int) {
        V.middleRows(r0, r1 - r0) = rows.deform(C_posed, 1);
        return Status::success();
      },
      progress, options);
  if (s) V_posed.swap(V);
  return s;
}

CAGELAB_INLINE Status write_weights_streaming(const std::string& path, const Mesh& character, const Mesh& cage,
                                              CoordKind kind, const Progress& progress, const BindOptions& options) {
  const long window = 2L * resolve_thread_count(options.threads);  // formatted blocks waiting at most
  const long block = kStreamBlock / 4;                             // a few MB of text per block for ~1000 columns
  std::mutex mutex;
  std::condition_variable cv;
  std::map<long, std::string> waiting;  // formatted blocks not yet written, by block number
  long next = 0;                        // the next block to write
  bool writing = false;
  bool stopped = false;  // a block failed: the others stop waiting for it
  std::ostream* out = nullptr;
  Status inner;
  const Status s = write_file_atomically(path, [&](std::ostream& os) {
    out = &os;
    inner = bind_streaming(
        character, cage, kind,
        [&](long r0, long, const Binding& rows, int) {
          const long b = r0 / block;
          {
            std::unique_lock<std::mutex> lock(mutex);
            cv.wait(lock, [&] { return b < next + window || stopped; });
            if (stopped) return Status::success();  // the stream has failed already
          }
          std::ostringstream text;  // the block's lines, exactly as write_weights writes them
          const Status f = write_weights(text, path, rows.W(), rows.Psi(), 1);
          if (!f) return f;
          std::unique_lock<std::mutex> lock(mutex);
          waiting.emplace(b, text.str());
          if (writing) return Status::success();  // the thread writing will write this block too
          writing = true;
          bool ok = true;
          for (auto it = waiting.find(next); ok && it != waiting.end(); it = waiting.find(next)) {
            const std::string t = std::move(it->second);
            waiting.erase(it);
            lock.unlock();
            out->write(t.data(), static_cast<std::streamsize>(t.size()));
            ok = bool(*out);
            lock.lock();
            ++next;
            cv.notify_all();
          }
          writing = false;
          return ok ? Status::success() : Status::error(path + ": write error");
        },
        progress, options, block,
        [&] {
          std::lock_guard<std::mutex> lock(mutex);
          stopped = true;
          cv.notify_all();
        });
    return inner.ok && waiting.empty();
  });
  if (!inner) return inner;
  if (!s) return s;
  return inner;
}

#endif  // CAGELAB_COMPILE_STREAM_BIND

}  // namespace cagelab
