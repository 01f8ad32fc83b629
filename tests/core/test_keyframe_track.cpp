#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "cagelab/keyframe_track.h"
#include "test_util.h"

using cagelab::Interpolation;
using cagelab::KeyframeTrack;

namespace {

using cagelab_test::max_abs;

/// A pose of `n` vertices that depends on a seed, not affinely related to other seeds.
Eigen::MatrixXd pose(long n, double seed) {
  Eigen::MatrixXd P(n, 3);
  for (long i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) P(i, a) = std::sin(1.3 * seed + 0.7 * i + 2.1 * a) + 0.1 * seed * seed;
  return P;
}

/// Non-uniform keyframe times for the spline tests.
const double kTimes[] = {0.0, 0.4, 1.5, 1.9, 3.2, 5.0};

KeyframeTrack make_track(Interpolation interp, long n = 5) {
  KeyframeTrack t;
  t.set_interpolation(interp);
  int seed = 0;
  for (double time : kTimes) REQUIRE(t.add(time, pose(n, seed++)));
  return t;
}

}  // namespace

TEST_CASE("keyframes stay sorted; bad times and poses are refused", "[anim]") {
  KeyframeTrack t;
  REQUIRE(t.add(2.0, pose(4, 0)));
  size_t idx = 99;
  REQUIRE(t.add(0.5, pose(4, 1), &idx));
  CHECK(idx == 0);
  REQUIRE(t.add(1.0, pose(4, 2), &idx));
  CHECK(idx == 1);
  CHECK(t.cage_vertex_count() == 4);
  CHECK(t.keyframe(0).time == 0.5);
  CHECK(t.keyframe(1).time == 1.0);
  CHECK(t.keyframe(2).time == 2.0);
  CHECK(t.duration() == 2.0);

  const auto before = t.keyframes();
  CHECK_FALSE(t.add(1.0, pose(4, 3)));         // duplicate
  CHECK_FALSE(t.add(1.0 + 1e-8, pose(4, 3)));  // closer than the file precision
  CHECK_FALSE(t.add(std::nan(""), pose(4, 3)));
  CHECK_FALSE(t.add(std::numeric_limits<double>::infinity(), pose(4, 3)));
  CHECK_FALSE(t.add(-1.0, pose(4, 3)));
  CHECK_FALSE(t.add(3.0, pose(5, 3)));  // another cage
  CHECK_FALSE(t.add(3.0, Eigen::MatrixXd(4, 2)));
  Eigen::MatrixXd bad = pose(4, 3);
  bad(2, 1) = std::nan("");
  CHECK_FALSE(t.add(3.0, bad));
  CHECK_FALSE(t.set_pose(0, bad));
  CHECK_FALSE(t.set_time(0, 2.0));  // onto another keyframe
  CHECK_FALSE(t.set_time(7, 4.0));
  CHECK_FALSE(t.remove(3));
  REQUIRE(t.size() == before.size());
  for (size_t i = 0; i < t.size(); ++i) {
    CHECK(t.keyframe(i).time == before[i].time);
    CHECK(t.keyframe(i).pose == before[i].pose);
  }

  // Moving a keyframe past others re-sorts and says where it went.
  const Eigen::MatrixXd first = t.keyframe(0).pose;
  REQUIRE(t.set_time(0, 3.0, &idx));
  CHECK(idx == 2);
  CHECK(t.keyframe(2).time == 3.0);
  CHECK(t.keyframe(2).pose == first);
  CHECK(t.duration() == 3.0);
  REQUIRE(t.set_time(2, 3.0));  // to its own time: allowed
  REQUIRE(t.remove(0));
  CHECK(t.size() == 2);
  CHECK(t.keyframe(0).time == 2.0);
  CHECK(t.find(3.0) == 1);
  CHECK(t.find(2.5) == -1);
}

TEST_CASE("frame counts include both ends and survive floating point", "[anim]") {
  CHECK(cagelab::frame_count_for(3.0, 10) == 31);
  CHECK(cagelab::frame_count_for(3.0, 30) == 91);
  CHECK(cagelab::frame_count_for(0.29, 100) == 30);  // 0.29 * 100 = 28.999999999999996
  CHECK(cagelab::frame_count_for(0.7, 10) == 8);
  CHECK(cagelab::frame_count_for(1.05, 10) == 11);  // 10.5 frames of time: 0 … 1.0 s
  CHECK(cagelab::frame_count_for(0.0, 30) == 1);
  CHECK(cagelab::frame_count_for(1.0, 0) == 0);
  CHECK(cagelab::frame_count_for(1.0, -5) == 0);
  CHECK(cagelab::frame_count_for(std::nan(""), 30) == 0);
  // Every time 0.01 … 10 s at common rates: the last frame time never passes the duration by more
  // than rounding, and one more frame would.
  for (double fps : {10.0, 24.0, 25.0, 30.0, 60.0}) {
    for (int c = 1; c <= 1000; ++c) {
      const double d = c / 100.0;
      const long n = cagelab::frame_count_for(d, fps);
      INFO("duration " << d << " fps " << fps);
      REQUIRE(cagelab::frame_time(n - 1, fps) <= d * (1 + 1e-9));
      REQUIRE(cagelab::frame_time(n, fps) > d * (1 + 1e-12));
    }
  }
  KeyframeTrack t;
  CHECK(t.frame_count(30) == 0);
  REQUIRE(t.add(0.0, pose(3, 0)));
  REQUIRE(t.add(3.0, pose(3, 1)));
  CHECK(t.frame_count(10) == 31);
}

TEST_CASE("keyframes are hit exactly and the pose clamps outside the track", "[anim]") {
  for (Interpolation interp : {Interpolation::Linear, Interpolation::Smooth}) {
    const KeyframeTrack t = make_track(interp);
    for (const auto& k : t.keyframes()) CHECK(t.sample(k.time) == k.pose);  // bit for bit
    CHECK(t.sample(-1.0) == t.keyframe(0).pose);
    CHECK(t.sample(100.0) == t.keyframes().back().pose);
    CHECK(t.sample(std::nan("")) == t.keyframe(0).pose);
  }
  // A single keyframe holds everywhere.
  KeyframeTrack one;
  REQUIRE(one.add(1.0, pose(3, 4)));
  CHECK(one.sample(0.0) == pose(3, 4));
  CHECK(one.sample(5.0) == pose(3, 4));
  CHECK(one.frame_count(10) == 11);  // the timeline starts at 0 s
  CHECK(KeyframeTrack().sample(1.0).rows() == 0);
}

TEST_CASE("linear interpolation blends the neighbouring poses", "[anim]") {
  const KeyframeTrack t = make_track(Interpolation::Linear);
  const double a = kTimes[2], b = kTimes[3];
  for (double s : {0.1, 0.5, 0.9}) {
    const Eigen::MatrixXd expected = (1 - s) * t.keyframe(2).pose + s * t.keyframe(3).pose;
    CHECK(max_abs(t.sample(a + s * (b - a)) - expected) < 1e-12);
  }
}

TEST_CASE("smooth interpolation is C1 at interior keyframes", "[anim]") {
  const KeyframeTrack t = make_track(Interpolation::Smooth);
  const double h = 1e-6;
  for (size_t i = 1; i + 1 < t.size(); ++i) {
    const double ti = t.keyframe(i).time;
    // One-sided derivatives by second-order differences, entirely within each interval.
    const Eigen::MatrixXd left = (3 * t.sample(ti) - 4 * t.sample(ti - h) + t.sample(ti - 2 * h)) / (2 * h);
    const Eigen::MatrixXd right = (-3 * t.sample(ti) + 4 * t.sample(ti + h) - t.sample(ti + 2 * h)) / (2 * h);
    INFO("keyframe " << i);
    const double scale = std::max(1.0, max_abs(left));
    CHECK(max_abs(left - right) < 1e-4 * scale);
    CHECK(max_abs(left - t.tangent(i)) < 1e-4 * scale);
    // Linear mode, for contrast, has a kink there.
    KeyframeTrack lin = t;
    lin.set_interpolation(Interpolation::Linear);
    const Eigen::MatrixXd ll = (lin.sample(ti) - lin.sample(ti - h)) / h;
    const Eigen::MatrixXd lr = (lin.sample(ti + h) - lin.sample(ti)) / h;
    CHECK(max_abs(ll - lr) > 1e-3);
  }
  // Continuous values too: no jump just before / after a keyframe.
  for (size_t i = 1; i + 1 < t.size(); ++i) {
    const double ti = t.keyframe(i).time;
    CHECK(max_abs(t.sample(ti - 1e-9) - t.keyframe(i).pose) < 1e-6);
    CHECK(max_abs(t.sample(ti + 1e-9) - t.keyframe(i).pose) < 1e-6);
  }
}

TEST_CASE("smooth interpolation reproduces motion linear in time", "[anim]") {
  // Poses P(t) = A + t B at non-uniform times: the spline must give A + t B everywhere in between.
  const Eigen::MatrixXd A = pose(6, 1.0), B = pose(6, 2.5);
  KeyframeTrack t;
  t.set_interpolation(Interpolation::Smooth);
  for (double time : kTimes) REQUIRE(t.add(time, A + time * B));
  for (int i = 0; i <= 200; ++i) {
    const double time = 5.0 * i / 200.0;
    INFO("t = " << time);
    CHECK(max_abs(t.sample(time) - (A + time * B)) < 1e-11);
  }
}

TEST_CASE("smooth interpolation reproduces quadratic motion between interior keyframes", "[anim]") {
  const Eigen::MatrixXd A = pose(4, 0.3), B = pose(4, 1.7), Q = pose(4, 2.2);
  KeyframeTrack t;
  t.set_interpolation(Interpolation::Smooth);
  for (double time : kTimes) REQUIRE(t.add(time, A + time * B + time * time * Q));
  // Intervals whose two tangents are both parabola derivatives (not the end intervals).
  for (size_t i = 1; i + 2 < t.size(); ++i)
    for (double s : {0.25, 0.5, 0.75}) {
      const double time = kTimes[i] + s * (kTimes[i + 1] - kTimes[i]);
      CHECK(max_abs(t.sample(time) - (A + time * B + time * time * Q)) < 1e-10);
    }
}

TEST_CASE("sampling into a matrix reuses it and matches sample()", "[anim]") {
  const KeyframeTrack t = make_track(Interpolation::Smooth, 7);
  Eigen::MatrixXd out(7, 3);
  for (double time : {0.0, 0.2, 1.7, 4.99, 5.0}) {
    t.sample(time, out);
    CHECK(out == t.sample(time));
  }
}

TEST_CASE("interpolation names parse", "[anim]") {
  Interpolation i = Interpolation::Linear;
  CHECK(cagelab::parse_interpolation("smooth", i));
  CHECK(i == Interpolation::Smooth);
  CHECK(cagelab::parse_interpolation("linear", i));
  CHECK(i == Interpolation::Linear);
  CHECK_FALSE(cagelab::parse_interpolation("cubic-ish", i));
  CHECK(std::string(cagelab::interpolation_name(Interpolation::Smooth)) == "smooth");
}
