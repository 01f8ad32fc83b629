#pragma once
/// Weight files.
///
/// Dense layout (the original CageLab's): one line per character vertex (mesh order), values
/// separated by spaces (a trailing space is accepted), no header.
///   - types without face terms (mean value, harmonic): #C values per line, one per cage vertex (W, #V×#C);
///   - types with face terms (Green): #C φ values and then #CF ψ values per line (W = Phi #V×#C, Psi
///     #V×#CF), so a saved binding reloads to the same deformation (the original tool dropped ψ).
/// The reader tells the two apart by the column count (coord_types.h says which types have face terms)
/// and rejects any other shape with a clear `file:line:` message. Values are written at full precision (shortest text
/// that reads back to the same double), so write → read is bit for bit.
///
/// Sparse layout (../data/arm/arm_cage_cageWeights.txt): one `cage_vertex mesh_vertex weight` triple
/// per line, zero-based indices; missing pairs are 0. Indices are range-checked and a pair that
/// appears twice is rejected (naming both lines). read_weights() recognises it by its three columns
/// when three is not a valid dense width for the cage.
///
/// Parsing uses std::from_chars on several threads: a 200k × 500 file (10^8 numbers) reads in seconds.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <istream>
#include <string>
#include <thread>
#include <vector>

#include "precompiled.h"
#include "binding_layout.h"
#include "coord_types.h"
#include "io/atomic_write.h"
#include "io/text_parse.h"
#include "mesh.h"
#include "status.h"
#include "value_limits.h"

namespace cagelab {

struct WeightsFile {
  /// The kind the caller asked for, or the table's first type of the file's shape (mean value for #C
  /// columns, Green for #C+#CF columns).
  CoordKind kind = CoordKind::None;
  Eigen::MatrixXd W;    ///< #V×#C (Phi for Green)
  Eigen::MatrixXd Psi;  ///< #V×#CF for Green; 0×0 otherwise
};

/// The columns a weights file holds per character vertex for one coordinate type: W's, then Psi's.
struct WeightsLayout {
  CoordKind kind;
  long vertex_cols, face_cols;
};

/// The layout of every type of the table for `cage` (binding_layout.h), in table order.
inline std::vector<WeightsLayout> weights_layouts(const Mesh& cage) {
  std::vector<WeightsLayout> l;
  for (const CoordType& t : coord_types())
    l.push_back({t.kind, vertex_columns(t.kind, cage), face_columns(t.kind, cage)});
  return l;
}

namespace io_detail {

inline int worker_count(int threads, size_t work) {
  int t = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (work < 4096) t = 1;
  return std::max(1, t);
}

/// Start offsets of every line (\n, \r\n or \r endings), plus data.size() as a final sentinel.
/// Trailing blank lines are dropped. Scans in parallel for big files.
inline std::vector<size_t> line_starts(std::string_view d, int threads = 0) {
  const int nt = worker_count(threads, d.size() / 256);
  std::vector<std::vector<size_t>> parts(static_cast<size_t>(nt));
  // Each part collects the starts that follow a line end found in its byte range.
  auto scan = [&](int t) {
    const size_t b = d.size() * static_cast<size_t>(t) / static_cast<size_t>(nt);
    const size_t e = d.size() * static_cast<size_t>(t + 1) / static_cast<size_t>(nt);
    std::vector<size_t>& out = parts[static_cast<size_t>(t)];
    out.reserve((e - b) / 32 + 1);
    const char* base = d.data();
    if (!std::memchr(base + b, '\r', e - b)) {
      for (size_t p = b; p < e;) {
        const void* nl = std::memchr(base + p, '\n', e - p);
        if (!nl) break;
        p = static_cast<size_t>(static_cast<const char*>(nl) - base) + 1;
        out.push_back(p);
      }
    } else {
      for (size_t p = b; p < e; ++p) {
        const char c = base[p];
        if (c == '\n' || (c == '\r' && (p + 1 >= d.size() || base[p + 1] != '\n'))) out.push_back(p + 1);
      }
    }
  };
  if (nt == 1) {
    scan(0);
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < nt; ++t) pool.emplace_back(scan, t);
    for (auto& th : pool) th.join();
  }
  size_t total = 1;
  for (const auto& part : parts) total += part.size();
  std::vector<size_t> starts;
  starts.reserve(total + 1);
  if (!d.empty()) starts.push_back(0);
  for (const auto& part : parts) starts.insert(starts.end(), part.begin(), part.end());
  if (!starts.empty() && starts.back() == d.size()) starts.pop_back();
  // Drop trailing blank lines.
  auto blank = [&](size_t i) {
    const size_t b = starts[i], e = i + 1 < starts.size() ? starts[i + 1] : d.size();
    for (size_t k = b; k < e; ++k)
      if (!is_space(d[k]) && d[k] != '\n' && d[k] != '\r') return false;
    return true;
  };
  while (!starts.empty() && blank(starts.size() - 1)) starts.pop_back();
  starts.push_back(d.size());
  return starts;
}

inline std::string_view line_at(std::string_view d, const std::vector<size_t>& starts, size_t i) {
  size_t b = starts[i], e = starts[i + 1];
  while (e > b && (d[e - 1] == '\n' || d[e - 1] == '\r')) --e;
  return d.substr(b, e - b);
}

inline long count_tokens(std::string_view line) {
  Tokens t(line);
  std::string_view tok;
  long n = 0;
  while (t.next(tok)) ++n;
  return n;
}

/// Asks for transparent huge pages on a big, not yet touched buffer: first-touch page faults on
/// hundreds of MB of weights cost seconds with 4 KB pages and milliseconds with 2 MB pages.
inline void advise_huge_pages(void* p, size_t bytes) {
#ifdef MADV_HUGEPAGE
  const uintptr_t huge = uintptr_t(1) << 21;
  const uintptr_t b = (reinterpret_cast<uintptr_t>(p) + huge - 1) & ~(huge - 1);
  const uintptr_t e = (reinterpret_cast<uintptr_t>(p) + bytes) & ~(huge - 1);
  if (e > b) (void)::madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

/// Parses `rows` lines of exactly `cols` values each into W (first nw columns) and Psi (the rest),
/// in parallel. Reports the first bad line.
inline Status parse_dense_rows(std::string_view d, const std::vector<size_t>& starts, const std::string& name,
                               long rows, long nw, long npsi, Eigen::MatrixXd& W, Eigen::MatrixXd& Psi, int threads) {
  const long cols = nw + npsi;
  const int nt = worker_count(threads, static_cast<size_t>(rows) * static_cast<size_t>(cols));
  struct Err {
    long line = -1;
    std::string what;
  };
  std::vector<Err> errs(static_cast<size_t>(nt));
  std::atomic<long> first_bad{std::numeric_limits<long>::max()};
  const long block = 64;  // rows parsed into a small row-major buffer, then stored column-wise
  auto work = [&](int t) {
    const long r0 = rows * t / nt, r1 = rows * (t + 1) / nt;
    std::vector<double> buf(static_cast<size_t>(block * cols));
    for (long b0 = r0; b0 < r1; b0 += block) {
      if (first_bad.load(std::memory_order_relaxed) < b0) return;  // an earlier line already failed
      const long b1 = std::min(r1, b0 + block);
      for (long r = b0; r < b1; ++r) {
        const std::string_view line = line_at(d, starts, static_cast<size_t>(r));
        Tokens tk(line);
        std::string_view tok;
        long c = 0;
        double* row = buf.data() + (r - b0) * cols;
        auto fail = [&](std::string what) {
          errs[static_cast<size_t>(t)] = {r + 1, std::move(what)};
          long cur = first_bad.load();
          while (r < cur && !first_bad.compare_exchange_weak(cur, r)) {
          }
        };
        while (tk.next(tok)) {
          if (c >= cols) {
            fail("more than " + std::to_string(cols) + " values");
            return;
          }
          double x = 0;
          const NumberError e = parse_double(tok, x);
          if (e == NumberError::NotFinite) {
            fail("value " + quote_token(tok) + " is not finite");
            return;
          }
          if (e != NumberError::None) {
            fail("malformed number " + quote_token(tok));
            return;
          }
          if (!within_limit(x, kMaxWeight)) {
            fail(too_large_text("value", x, kMaxWeight));
            return;
          }
          row[c++] = x;
        }
        if (c != cols) {
          fail(std::to_string(c) + " values, expected " + std::to_string(cols));
          return;
        }
      }
      const long nr = b1 - b0;
      for (long c = 0; c < nw; ++c) {
        double* dst = W.data() + c * W.rows() + b0;
        for (long r = 0; r < nr; ++r) dst[r] = buf[static_cast<size_t>(r * cols + c)];
      }
      for (long c = 0; c < npsi; ++c) {
        double* dst = Psi.data() + c * Psi.rows() + b0;
        for (long r = 0; r < nr; ++r) dst[r] = buf[static_cast<size_t>(r * cols + nw + c)];
      }
    }
  };
  if (nt == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < nt; ++t) pool.emplace_back(work, t);
    for (auto& th : pool) th.join();
  }
  const Err* best = nullptr;
  for (const Err& e : errs)
    if (e.line > 0 && (!best || e.line < best->line)) best = &e;
  if (best) return Status::error_at(name, best->line, best->what);
  return Status::success();
}

inline Status parse_sparse_weights(std::string_view d, const std::vector<size_t>& starts, const std::string& name,
                                   long n_vertices, long n_cage_vertices, Eigen::MatrixXd& out) {
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n_vertices, n_cage_vertices);
  std::vector<bool> seen(static_cast<size_t>(n_vertices) * static_cast<size_t>(n_cage_vertices), false);
  const size_t nlines = starts.size() - 1;
  auto parse_line = [&](size_t i, long long& ci, long long& vi, double& w) -> Status {
    const long ln = static_cast<long>(i + 1);
    const std::string_view line = line_at(d, starts, i);
    Tokens tk(line);
    std::string_view a, b, c, extra;
    if (!tk.next(a) || !tk.next(b) || !tk.next(c) || tk.next(extra))
      return Status::error_at(name, ln, "expected 'cage_vertex mesh_vertex weight'");
    if (!parse_long(a, ci)) return Status::error_at(name, ln, "malformed cage vertex index " + quote_token(a));
    if (!parse_long(b, vi)) return Status::error_at(name, ln, "malformed mesh vertex index " + quote_token(b));
    const NumberError e = parse_double(c, w);
    if (e == NumberError::NotFinite) return Status::error_at(name, ln, "weight " + quote_token(c) + " is not finite");
    if (e != NumberError::None) return Status::error_at(name, ln, "malformed weight " + quote_token(c));
    if (!within_limit(w, kMaxWeight)) return Status::error_at(name, ln, too_large_text("weight", w, kMaxWeight));
    if (ci < 0 || ci >= n_cage_vertices)
      return Status::error_at(name, ln,
                              "cage vertex " + std::to_string(ci) + " out of range (" +
                                  std::to_string(n_cage_vertices) + " cage vertices)");
    if (vi < 0 || vi >= n_vertices)
      return Status::error_at(
          name, ln,
          "mesh vertex " + std::to_string(vi) + " out of range (" + std::to_string(n_vertices) + " vertices)");
    return Status::success();
  };
  for (size_t i = 0; i < nlines; ++i) {
    long long ci = 0, vi = 0;
    double w = 0;
    Status s = parse_line(i, ci, vi, w);
    if (!s) return s;
    const size_t key = static_cast<size_t>(vi) * static_cast<size_t>(n_cage_vertices) + static_cast<size_t>(ci);
    if (seen[key]) {
      long first = 0;  // find the earlier line (rare path)
      for (size_t k = 0; k < i && !first; ++k) {
        long long c2 = 0, v2 = 0;
        double w2 = 0;
        if (parse_line(k, c2, v2, w2) && c2 == ci && v2 == vi) first = static_cast<long>(k + 1);
      }
      return Status::error_at(name, static_cast<long>(i + 1),
                              "pair (cage vertex " + std::to_string(ci) + ", mesh vertex " + std::to_string(vi) +
                                  ") already given on line " + std::to_string(first));
    }
    seen[key] = true;
    W(vi, ci) = w;
  }
  out = std::move(W);
  return Status::success();
}

/// "4 (one per cage vertex) or 9 (Green: 4 phi + 5 psi)": the widths the layouts accept, for messages.
inline std::string expected_widths(const std::vector<WeightsLayout>& layouts, long n_cage_vertices) {
  std::vector<std::pair<long, std::string>> widths;  // width -> description, in table order
  for (const WeightsLayout& l : layouts) {
    const long w = l.vertex_cols + l.face_cols;
    auto it = std::find_if(widths.begin(), widths.end(), [&](const auto& x) { return x.first == w; });
    if (l.face_cols == 0 && l.vertex_cols == n_cage_vertices) {
      if (it == widths.end()) widths.emplace_back(w, "one per cage vertex");
      continue;
    }
    const std::string part = std::string(coord_kind_label(l.kind));
    const std::string split = ": " + std::to_string(l.vertex_cols) + " phi + " + std::to_string(l.face_cols) + " psi";
    if (it == widths.end())
      widths.emplace_back(w, part + split);
    else if (it->second.find(part) == std::string::npos && it->second != "one per cage vertex") {
      const size_t colon = it->second.find(':');
      it->second.insert(colon, " / " + part);
    }
  }
  std::string s;
  for (size_t k = 0; k < widths.size(); ++k)
    s += (k ? " or " : "") + std::to_string(widths[k].first) + " (" + widths[k].second + ")";
  return s;
}

CAGELAB_INLINE Status parse_weights(std::string_view d, const std::string& name, long n_vertices, long n_cage_vertices,
                                    const std::vector<WeightsLayout>& layouts, WeightsFile& out, CoordKind hint,
                                    int threads);

/// The layouts of a cage known by its counts only: #C vertex columns, and #CF face columns for the
/// types with face terms (as for a cage of triangles, one column per face).
inline std::vector<WeightsLayout> count_layouts(long n_cage_vertices, long n_cage_faces) {
  Mesh counts;  // only the counts matter to the layouts
  counts.V = Eigen::MatrixXd::Zero(n_cage_vertices, 3);
  counts.F = Eigen::MatrixXi::Zero(std::max(0L, n_cage_faces), 3);
  return weights_layouts(counts);
}

CAGELAB_INLINE Status parse_weights(std::string_view d, const std::string& name, long n_vertices, long n_cage_vertices,
                                    long n_cage_faces, WeightsFile& out, CoordKind hint, int threads);

/// Appends rows [r0, r1) of the dense layout: W's values, then Psi's (when not empty), one space
/// between values, shortest round-trip text, one line per row.
inline void append_weight_rows(std::string& s, const Eigen::MatrixXd& W, const Eigen::MatrixXd& Psi, long r0, long r1) {
  const long nw = W.cols(), npsi = Psi.size() > 0 ? Psi.cols() : 0;
  for (long r = r0; r < r1; ++r) {
    for (long c = 0; c < nw; ++c) {
      if (c) s += ' ';
      append_double(s, W(r, c));
    }
    for (long c = 0; c < npsi; ++c) {
      s += ' ';
      append_double(s, Psi(r, c));
    }
    s += '\n';
  }
}

}  // namespace io_detail

/// Reads a weights file for a character of `n_vertices` vertices and a cage of `n_cage_vertices`
/// vertices and `n_cage_faces` faces, of the type `hint` (None: the first type of the table with the
/// file's width); a three-column sparse file is read as described above. Fails with `file:line:` for
/// any other shape, a wrong line count, NaN/inf, values beyond ±kMaxWeight (value_limits.h) or
/// garbage; `out` is then unchanged. The counts stand for a cage of triangles (one face column per
/// face for types with face terms); give the cage itself (the overload below) for layouts that depend
/// on its quads.

CAGELAB_INLINE Status read_weights(const std::string& path, long n_vertices, long n_cage_vertices, long n_cage_faces,
                                   WeightsFile& out, CoordKind hint = CoordKind::None, int threads = 0);

/// The same for the layouts of `cage` (weights_layouts()): the widths of every type for this cage.
CAGELAB_INLINE Status read_weights(const std::string& path, long n_vertices, const Mesh& cage, WeightsFile& out,
                                   CoordKind hint = CoordKind::None, int threads = 0);

/// The same from a stream; `name` prefixes every message.
CAGELAB_INLINE Status read_weights(std::istream& in, const std::string& name, long n_vertices, long n_cage_vertices,
                                   long n_cage_faces, WeightsFile& out, CoordKind hint = CoordKind::None,
                                   int threads = 0);

/// Reads the sparse `cage_vertex mesh_vertex weight` layout into W (#V×#C, missing pairs 0).
/// Indices are checked; a pair given twice is an error. `W` is unchanged on failure.
CAGELAB_INLINE Status read_sparse_weights(const std::string& path, long n_vertices, long n_cage_vertices,
                                          Eigen::MatrixXd& W);

/// Writes weights in the dense layout: row i holds W.row(i) and then, when Psi is not empty,
/// Psi.row(i). Full precision (bit-exact round trip), atomic (see io/atomic_write.h).
CAGELAB_INLINE Status write_weights(std::ostream& os, const std::string& name, const Eigen::MatrixXd& W,
                                    const Eigen::MatrixXd& Psi = Eigen::MatrixXd(), int threads = 0);

/// Writes a weights file atomically; the old file is unchanged on failure.
CAGELAB_INLINE Status write_weights(const std::string& path, const Eigen::MatrixXd& W,
                                    const Eigen::MatrixXd& Psi = Eigen::MatrixXd(), int threads = 0);

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_WEIGHTS_IO)

CAGELAB_INLINE Status io_detail::parse_weights(std::string_view d, const std::string& name, long n_vertices,
                                               long n_cage_vertices, const std::vector<WeightsLayout>& layouts,
                                               WeightsFile& out, CoordKind hint, int threads) {
  if (n_vertices <= 0 || n_cage_vertices <= 0)
    return Status::error(name + ": cannot read weights for an empty mesh or cage");
  const std::vector<size_t> starts = line_starts(d, threads);
  const long nlines = static_cast<long>(starts.size()) - 1;
  if (nlines == 0) return Status::error(name + ": empty weights file");
  const long cols = count_tokens(line_at(d, starts, 0));
  // The hint's layout, or the first of the table with the file's width.
  const WeightsLayout* layout = nullptr;
  for (const WeightsLayout& l : layouts)
    if ((hint == CoordKind::None || l.kind == hint) && l.vertex_cols + l.face_cols == cols) {
      layout = &l;
      break;
    }
  if (!layout) {
    // Three columns starting with two integers: the sparse `cage_vertex mesh_vertex weight` layout.
    bool sparse = cols == 3;
    if (sparse) {
      Tokens first(line_at(d, starts, 0));
      std::string_view a, b;
      long long ia = 0, ib = 0;
      sparse = first.next(a) && first.next(b) && parse_long(a, ia) && parse_long(b, ib);
    }
    const WeightsLayout* scalar = nullptr;  // the sparse layout holds one weight per cage vertex
    for (const WeightsLayout& l : layouts)
      if ((hint == CoordKind::None || l.kind == hint) && l.face_cols == 0 && l.vertex_cols == n_cage_vertices) {
        scalar = &l;
        break;
      }
    if (sparse && scalar) {
      Eigen::MatrixXd W;
      Status s = parse_sparse_weights(d, starts, name, n_vertices, n_cage_vertices, W);
      if (!s) return s;
      out.kind = scalar->kind;
      out.W = std::move(W);
      out.Psi.resize(0, 0);
      return Status::success();
    }
    std::vector<WeightsLayout> wanted;
    for (const WeightsLayout& l : layouts)
      if (hint == CoordKind::None || l.kind == hint) wanted.push_back(l);
    std::string msg = std::to_string(cols) + " values per line, expected " + expected_widths(wanted, n_cage_vertices);
    if (hint != CoordKind::None) {
      for (const WeightsLayout& l : layouts)
        if (l.vertex_cols + l.face_cols == cols) {
          msg += ", the width of " + std::string(coord_kind_label(l.kind)) + " weights";
          break;
        }
    }
    return Status::error_at(name, 1, msg);
  }
  if (nlines != n_vertices)
    return Status::error(name + ": " + std::to_string(nlines) + " lines, expected " + std::to_string(n_vertices) +
                         " (one per character vertex)");
  const long nw = layout->vertex_cols, npsi = layout->face_cols;
  Eigen::MatrixXd W(n_vertices, nw), Psi(npsi > 0 ? n_vertices : 0, npsi);
  advise_huge_pages(W.data(), sizeof(double) * static_cast<size_t>(W.size()));
  advise_huge_pages(Psi.data(), sizeof(double) * static_cast<size_t>(Psi.size()));
  Status s = parse_dense_rows(d, starts, name, n_vertices, nw, npsi, W, Psi, threads);
  if (!s) return s;
  out.kind = layout->kind;
  out.W = std::move(W);
  out.Psi = std::move(Psi);
  return Status::success();
}

CAGELAB_INLINE Status io_detail::parse_weights(std::string_view d, const std::string& name, long n_vertices,
                                               long n_cage_vertices, long n_cage_faces, WeightsFile& out,
                                               CoordKind hint, int threads) {
  return parse_weights(d, name, n_vertices, n_cage_vertices, count_layouts(n_cage_vertices, n_cage_faces), out, hint,
                       threads);
}

CAGELAB_INLINE Status read_weights(const std::string& path, long n_vertices, long n_cage_vertices, long n_cage_faces,
                                   WeightsFile& out, CoordKind hint, int threads) {
  io_detail::FileView f;
  Status s = f.open(path);
  if (!s) return s;
  WeightsFile tmp;
  s = io_detail::parse_weights(f.view(), path, n_vertices, n_cage_vertices, n_cage_faces, tmp, hint, threads);
  if (s) out = std::move(tmp);
  return s;
}

CAGELAB_INLINE Status read_weights(const std::string& path, long n_vertices, const Mesh& cage, WeightsFile& out,
                                   CoordKind hint, int threads) {
  io_detail::FileView f;
  Status s = f.open(path);
  if (!s) return s;
  WeightsFile tmp;
  s = io_detail::parse_weights(f.view(), path, n_vertices, cage.vertex_count(), weights_layouts(cage), tmp, hint,
                               threads);
  if (s) out = std::move(tmp);
  return s;
}

CAGELAB_INLINE Status read_weights(std::istream& in, const std::string& name, long n_vertices, long n_cage_vertices,
                                   long n_cage_faces, WeightsFile& out, CoordKind hint, int threads) {
  std::string data;
  Status s = io_detail::read_stream_to_string(in, name, data);
  if (!s) return s;
  WeightsFile tmp;
  s = io_detail::parse_weights(data, name, n_vertices, n_cage_vertices, n_cage_faces, tmp, hint, threads);
  if (s) out = std::move(tmp);
  return s;
}

CAGELAB_INLINE Status read_sparse_weights(const std::string& path, long n_vertices, long n_cage_vertices,
                                          Eigen::MatrixXd& W) {
  if (n_vertices <= 0 || n_cage_vertices <= 0)
    return Status::error(path + ": cannot read weights for an empty mesh or cage");
  io_detail::FileView f;
  Status s = f.open(path);
  if (!s) return s;
  const std::vector<size_t> starts = io_detail::line_starts(f.view());
  if (starts.size() <= 1) return Status::error(path + ": empty weights file");
  return io_detail::parse_sparse_weights(f.view(), starts, path, n_vertices, n_cage_vertices, W);
}

CAGELAB_INLINE Status write_weights(std::ostream& os, const std::string& name, const Eigen::MatrixXd& W,
                                    const Eigen::MatrixXd& Psi, int threads) {
  if (Psi.size() > 0 && Psi.rows() != W.rows())
    return Status::error(name + ": Psi has " + std::to_string(Psi.rows()) + " rows but W has " +
                         std::to_string(W.rows()));
  if (!W.allFinite() || (Psi.size() > 0 && !Psi.allFinite()))
    return Status::error(name + ": cannot write non-finite weights");
  const long rows = W.rows();
  const long nw = W.cols(), npsi = Psi.size() > 0 ? Psi.cols() : 0;
  const int nt = io_detail::worker_count(threads, static_cast<size_t>(rows) * static_cast<size_t>(nw + npsi));
  const long batch = 256 * nt;  // rows formatted in parallel, then written in order
  std::vector<std::string> parts(static_cast<size_t>(nt));
  auto format = [&](int t, long b0, long b1) {
    std::string& s = parts[static_cast<size_t>(t)];
    s.clear();
    const long r0 = b0 + (b1 - b0) * t / nt, r1 = b0 + (b1 - b0) * (t + 1) / nt;
    for (long r = r0; r < r1; ++r) {
      for (long c = 0; c < nw; ++c) {
        if (c) s += ' ';
        io_detail::append_double(s, W(r, c));
      }
      for (long c = 0; c < npsi; ++c) {
        s += ' ';
        io_detail::append_double(s, Psi(r, c));
      }
      s += '\n';
    }
  };
  for (long b0 = 0; b0 < rows; b0 += batch) {
    const long b1 = std::min(rows, b0 + batch);
    if (nt == 1) {
      format(0, b0, b1);
    } else {
      std::vector<std::thread> pool;
      for (int t = 0; t < nt; ++t) pool.emplace_back(format, t, b0, b1);
      for (auto& th : pool) th.join();
    }
    for (const std::string& s : parts) os.write(s.data(), static_cast<std::streamsize>(s.size()));
    if (!os) return Status::error(name + ": write error");
  }
  return Status::success();
}

CAGELAB_INLINE Status write_weights(const std::string& path, const Eigen::MatrixXd& W, const Eigen::MatrixXd& Psi,
                                    int threads) {
  if (Psi.size() > 0 && Psi.rows() != W.rows())
    return Status::error(path + ": Psi has " + std::to_string(Psi.rows()) + " rows but W has " +
                         std::to_string(W.rows()));
  if (!W.allFinite() || (Psi.size() > 0 && !Psi.allFinite()))
    return Status::error(path + ": cannot write non-finite weights");
  Status inner;
  Status s = write_file_atomically(path, [&](std::ostream& os) {
    inner = write_weights(os, path, W, Psi, threads);
    return inner.ok;
  });
  return s;
}

#endif  // CAGELAB_COMPILE_WEIGHTS_IO

}  // namespace cagelab
