#pragma once
/// Animation files in the original CageLab format (text):
///
///   k 0.000000                      one `k <time>` line per keyframe (seconds), first
///   k 1.500000
///   c 0 0.000000 0.000000 0.000000  then, for every keyframe i and every cage vertex in order,
///   c 0 ...                         `c <i> <dx> <dy> <dz>`: the displacement from the rest cage
///
/// so a file holds K `k` lines and K × #C `c` lines. Keyframe i is the i-th `k` line; the vertex of a
/// `c` line is its position among the `c` lines of the same keyframe. Blank lines and `#` comments are
/// ignored; \n, \r\n and \r line ends are accepted. Keyframes may come in any time order and are
/// sorted on load.
///
///   KeyframeTrack track;
///   Status s = read_animation("walk.txt", cage.V, track);   // on failure track is unchanged
///   s = write_animation("walk.txt", track, cage.V);         // 6 decimals, like the original
///
/// The interpolation is not part of the format: a read keeps `out.interpolation()`.
#include <Eigen/Core>
#include <cstdio>
#include <istream>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "precompiled.h"
#include "io/atomic_write.h"
#include "io/text_parse.h"
#include "keyframe_track.h"
#include "status.h"
#include "value_limits.h"

namespace cagelab {

struct AnimationWriteOptions {
  /// false: 6 fixed decimals, as the original wrote; true: the shortest text that reads back to the
  /// same double.
  bool full_precision = false;
};

namespace io_detail {

/// Parses a whole animation file held in `data`. `name` is used in messages.
CAGELAB_INLINE Status parse_animation(std::string_view data, const std::string& name, const Eigen::MatrixXd& rest_cage,
                                      KeyframeTrack& out);

inline void append_fixed6(std::string& b, double v) {
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, "%.6f", v);
  b.append(buf, static_cast<size_t>(n > 0 ? n : 0));
}

}  // namespace io_detail

/// Reads an animation for the cage whose rest pose is `rest_cage` (#C×3) from a stream; `name` is
/// used in messages. Keyframe poses are rest_cage + displacement. Fails with a `name:line:` message,
/// leaving `out` unchanged, for malformed lines, non-finite or negative times, repeated times,
/// keyframe indices out of range, a file made for a cage of another vertex count, or missing lines.
CAGELAB_INLINE Status read_animation(std::istream& in, const std::string& name, const Eigen::MatrixXd& rest_cage,
                                     KeyframeTrack& out);

/// As above, from the file at `path`.
CAGELAB_INLINE Status read_animation(const std::string& path, const Eigen::MatrixXd& rest_cage, KeyframeTrack& out);

/// Writes `track` as displacements from `rest_cage` (#C×3, the track's cage) to a stream. Fails for an
/// empty track, a rest cage of another size, or (at 6 decimals) two keyframe times that would print
/// the same.
CAGELAB_INLINE Status write_animation(std::ostream& os, const std::string& name, const KeyframeTrack& track,
                                      const Eigen::MatrixXd& rest_cage, const AnimationWriteOptions& options = {});

/// Writes `track` to `path` atomically (the old file is left intact when anything fails).
CAGELAB_INLINE Status write_animation(const std::string& path, const KeyframeTrack& track,
                                      const Eigen::MatrixXd& rest_cage, const AnimationWriteOptions& options = {});

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_ANIMATION_IO)

CAGELAB_INLINE Status io_detail::parse_animation(std::string_view data, const std::string& name,
                                                 const Eigen::MatrixXd& rest_cage, KeyframeTrack& out) {
  const long nc = static_cast<long>(rest_cage.rows());
  if (nc == 0 || rest_cage.cols() != 3)
    return Status::error(name + ": cannot read an animation without a cage (the rest cage is empty)");
  if (!rest_cage.allFinite()) return Status::error(name + ": the rest cage has non-finite coordinates");

  struct KeyLine {
    double time;
    long line;
  };
  std::vector<KeyLine> keys;
  std::vector<Eigen::MatrixXd> disp;   // per keyframe, #C×3
  std::vector<long> filled;            // `c` lines seen per keyframe
  std::vector<long> first_extra_line;  // line of the first `c` line beyond #C, per keyframe
  long c_lines = 0;
  long last_line = 0;

  LineCursor cur(data);
  std::string_view line;
  while (cur.next(line)) {
    const long ln = cur.line();
    last_line = ln;
    Tokens tok(line);
    std::string_view tag;
    if (!tok.next(tag) || tag[0] == '#') continue;
    if (tag == "k") {
      if (c_lines > 0)
        return Status::error_at(name, ln, "keyframe line after displacement lines (all 'k <time>' lines come first)");
      std::string_view t;
      if (!tok.next(t)) return Status::error_at(name, ln, "missing time after 'k'");
      double time = 0;
      const NumberError e = parse_double(t, time);
      if (e == NumberError::NotFinite)
        return Status::error_at(name, ln, "keyframe time " + quote_token(t) + " is not finite");
      if (e != NumberError::None)
        return Status::error_at(name, ln, "keyframe time " + quote_token(t) + " is not a number");
      if (!tok.at_end()) return Status::error_at(name, ln, "unexpected " + quote_token(tok.rest()) + " after the time");
      if (time < 0) return Status::error_at(name, ln, "keyframe time " + quote_token(t) + " is negative");
      if (time > kMaxKeyframeTime)
        return Status::error_at(name, ln, too_large_text("keyframe time", time, kMaxKeyframeTime));
      for (size_t j = 0; j < keys.size(); ++j)
        if (std::abs(keys[j].time - time) < kMinKeyframeGap)
          return Status::error_at(name, ln,
                                  "keyframe time " + quote_token(t) + " repeats line " + std::to_string(keys[j].line));
      keys.push_back({time, ln});
    } else if (tag == "c") {
      if (keys.empty()) return Status::error_at(name, ln, "displacement line before any 'k <time>' line");
      if (disp.empty()) {
        disp.assign(keys.size(), Eigen::MatrixXd::Zero(nc, 3));
        filled.assign(keys.size(), 0);
        first_extra_line.assign(keys.size(), 0);
      }
      std::string_view it;
      long long k = 0;
      if (!tok.next(it)) return Status::error_at(name, ln, "missing keyframe index after 'c'");
      if (!parse_long(it, k))
        return Status::error_at(name, ln, "keyframe index " + quote_token(it) + " is not an integer");
      if (k < 0 || k >= static_cast<long long>(keys.size()))
        return Status::error_at(
            name, ln,
            "keyframe index " + std::to_string(k) + " out of range (" + std::to_string(keys.size()) + " keyframes)");
      double d[3];
      for (int a = 0; a < 3; ++a) {
        std::string_view v;
        if (!tok.next(v))
          return Status::error_at(
              name, ln, "expected 'c <keyframe> <dx> <dy> <dz>' (only " + std::to_string(a) + " displacement values)");
        const NumberError e = parse_double(v, d[a]);
        if (e == NumberError::NotFinite)
          return Status::error_at(name, ln, "displacement " + quote_token(v) + " is not finite");
        if (e != NumberError::None)
          return Status::error_at(name, ln, "displacement " + quote_token(v) + " is not a number");
      }
      if (!tok.at_end()) return Status::error_at(name, ln, "unexpected " + quote_token(tok.rest()) + " after dx dy dz");
      ++c_lines;
      long& n = filled[static_cast<size_t>(k)];
      if (n < nc) {
        for (int a = 0; a < 3; ++a) {
          // The pose, not only the displacement, must stay in range (value_limits.h).
          const double p = rest_cage(n, a) + d[a];
          if (!within_limit(p, kMaxCoordinate))
            return Status::error_at(
                name, ln,
                too_large_text("keyframe " + std::to_string(k) + ": cage vertex " + std::to_string(n) + " coordinate",
                               p, kMaxCoordinate));
          disp[static_cast<size_t>(k)](n, a) = d[a];
        }
      } else if (n == nc) {
        first_extra_line[static_cast<size_t>(k)] = ln;
      }
      ++n;
    } else {
      return Status::error_at(
          name, ln, "unknown line " + quote_token(line) + " (expected 'k <time>' or 'c <keyframe> <dx> <dy> <dz>')");
    }
  }
  if (keys.empty()) return Status::error(name + ": no keyframes (an animation file starts with 'k <time>' lines)");
  if (c_lines == 0)
    return Status::error_at(
        name, last_line,
        "no displacement lines ('c <keyframe> <dx> <dy> <dz>') for the " + std::to_string(keys.size()) + " keyframes");
  // A file made for another cage: every keyframe has the same, wrong, number of lines.
  const long K = static_cast<long>(keys.size());
  bool uniform = true;
  for (long n : filled) uniform = uniform && n == filled[0];
  if (uniform && filled[0] != nc)
    return Status::error(name + ": the animation is for a cage of " + std::to_string(filled[0]) + " vertices (" +
                         std::to_string(c_lines) + " displacement lines for " + std::to_string(K) +
                         " keyframes); this cage has " + std::to_string(nc));
  for (long k = 0; k < K; ++k) {
    if (filled[static_cast<size_t>(k)] > nc)
      return Status::error_at(name, first_extra_line[static_cast<size_t>(k)],
                              "keyframe " + std::to_string(k) + " has " +
                                  std::to_string(filled[static_cast<size_t>(k)]) +
                                  " displacement lines; the cage has " + std::to_string(nc) + " vertices");
    if (filled[static_cast<size_t>(k)] < nc)
      return Status::error_at(name, last_line,
                              "keyframe " + std::to_string(k) + " has only " +
                                  std::to_string(filled[static_cast<size_t>(k)]) + " of " + std::to_string(nc) +
                                  " displacement lines (missing lines at the end of the file?)");
  }

  KeyframeTrack track(nc);
  track.set_interpolation(out.interpolation());
  for (long k = 0; k < K; ++k) {
    const Eigen::MatrixXd pose = rest_cage + disp[static_cast<size_t>(k)];
    if (!pose.allFinite())
      return Status::error_at(name, keys[static_cast<size_t>(k)].line,
                              "keyframe " + std::to_string(k) + " moves a cage vertex to a non-finite position");
    Status s = track.add(keys[static_cast<size_t>(k)].time, pose);
    if (!s) return Status::error_at(name, keys[static_cast<size_t>(k)].line, s.message);
  }
  out = std::move(track);
  return Status::success();
}

CAGELAB_INLINE Status read_animation(std::istream& in, const std::string& name, const Eigen::MatrixXd& rest_cage,
                                     KeyframeTrack& out) {
  std::string data;
  Status s = io_detail::read_stream_to_string(in, name, data);
  if (!s) return s;
  return io_detail::parse_animation(data, name, rest_cage, out);
}

CAGELAB_INLINE Status read_animation(const std::string& path, const Eigen::MatrixXd& rest_cage, KeyframeTrack& out) {
  std::string data;
  Status s = io_detail::read_file_to_string(path, data);
  if (!s) return s;
  return io_detail::parse_animation(data, path, rest_cage, out);
}

CAGELAB_INLINE Status write_animation(std::ostream& os, const std::string& name, const KeyframeTrack& track,
                                      const Eigen::MatrixXd& rest_cage, const AnimationWriteOptions& options) {
  if (track.empty()) return Status::error(name + ": no keyframes to save");
  if (rest_cage.cols() != 3 || rest_cage.rows() != track.cage_vertex_count())
    return Status::error(name + ": the animation has " + std::to_string(track.cage_vertex_count()) +
                         " cage vertices, the cage " + std::to_string(rest_cage.rows()));
  if (!rest_cage.allFinite()) return Status::error(name + ": the rest cage has non-finite coordinates");
  auto number = [&](std::string& b, double v) {
    if (options.full_precision)
      io_detail::append_double(b, v);
    else
      io_detail::append_fixed6(b, v);
  };
  std::string b;
  std::string previous;
  for (size_t k = 0; k < track.size(); ++k) {
    std::string t;
    number(t, track.keyframe(k).time);
    if (k > 0 && t == previous)
      return Status::error(name + ": keyframes " + std::to_string(k - 1) + " and " + std::to_string(k) +
                           " would both be saved at time " + t + " (save at full precision)");
    previous = t;
    b += "k ";
    b += t;
    b += '\n';
  }
  if (!(os << b)) return Status::error(name + ": write error");
  for (size_t k = 0; k < track.size(); ++k) {
    b.clear();
    const Eigen::MatrixXd D = track.keyframe(k).pose - rest_cage;
    if (!D.allFinite())
      return Status::error(name + ": keyframe " + std::to_string(k) + " has non-finite displacements");
    for (long i = 0; i < D.rows(); ++i) {
      b += "c ";
      io_detail::append_int(b, static_cast<long long>(k));
      for (int a = 0; a < 3; ++a) {
        b += ' ';
        number(b, D(i, a));
      }
      b += '\n';
    }
    if (!(os << b)) return Status::error(name + ": write error");
  }
  return Status::success();
}

CAGELAB_INLINE Status write_animation(const std::string& path, const KeyframeTrack& track,
                                      const Eigen::MatrixXd& rest_cage, const AnimationWriteOptions& options) {
  // Check first, so a refused save reports the reason rather than a generic write error.
  std::ostringstream os;
  Status s = write_animation(os, path, track, rest_cage, options);
  if (!s) return s;
  return write_file_atomically(path, os.str());
}

#endif  // CAGELAB_COMPILE_ANIMATION_IO

}  // namespace cagelab
