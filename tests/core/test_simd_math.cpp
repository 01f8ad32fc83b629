// The inlined elementary functions of the coordinate kernels against the standard library.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "cagelab/coords/simd_math.h"

namespace {

/// Distance between a and b in units of b's last place.
double ulps(double a, double b) {
  if (a == b) return 0.0;
  const double ulp = std::nextafter(std::fabs(b), std::numeric_limits<double>::infinity()) - std::fabs(b);
  return std::fabs(a - b) / ulp;
}

}  // namespace

TEST_CASE("atan2 matches the standard function within 4 ulp in all quadrants", "[simd]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> scale(-300, 300);
  double worst = 0;
  for (int i = 0; i < 2000000; ++i) {
    const double y = std::ldexp(u(rng), i % 3 == 0 ? scale(rng) : 0), x = std::ldexp(u(rng), i % 5 == 0 ? scale(rng) : 0);
    worst = std::max(worst, ulps(cagelab::simd::atan2(y, x), std::atan2(y, x)));
  }
  CHECK(worst <= 4.0);
  CHECK(cagelab::simd::atan2(0.0, 0.0) == 0.0);
  CHECK(cagelab::simd::atan2(0.0, -1.0) == std::atan2(0.0, -1.0));
  CHECK(cagelab::simd::atan2(-0.0, -1.0) == std::atan2(-0.0, -1.0));
  CHECK(cagelab::simd::atan2(1.0, 0.0) == Approx(M_PI / 2).epsilon(1e-16));
  CHECK(cagelab::simd::atan2(1e-300, 1.0) == 1e-300);
}

TEST_CASE("half_angle is the angle of a unit (sin, cos) pair within 3 ulp", "[simd]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, M_PI / 2);
  double worst = 0;
  for (int i = 0; i < 2000000; ++i) {
    const double a = i % 4 == 0 ? std::ldexp(u(rng), -(i % 200)) : u(rng);
    const double s = std::sin(a), c = std::cos(a);
    worst = std::max(worst, ulps(cagelab::simd::half_angle(s, c), std::atan2(s, c)));
  }
  CHECK(worst <= 3.0);
  CHECK(cagelab::simd::half_angle(0.0, 1.0) == 0.0);
  CHECK(cagelab::simd::half_angle(1.0, 0.0) == Approx(M_PI / 2).epsilon(1e-16));
}

TEST_CASE("log_ratio is log(n / q) within 2 ulp, also for ratios near 1", "[simd]") {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> scale(-1000, 1000);
  double worst = 0;
  for (int i = 0; i < 2000000; ++i) {
    const double n = std::ldexp(0.5 + u(rng), scale(rng) / (i % 2 ? 1 : 100));
    const double q = i % 7 == 0 ? n * (1.0 + 1e-9 * (u(rng) - 0.5)) : std::ldexp(0.5 + u(rng), scale(rng) / (i % 2 ? 1 : 100));
    // Reference in long double (n / q there is exact to 11 more bits; log1p keeps ratios near 1 exact).
    const long double ln = n, lq = q;
    const long double ref = std::fabs(n - q) < 0.25 * q ? std::log1p((ln - lq) / lq) : std::log(ln / lq);
    if (ref == 0) continue;
    worst = std::max(worst, ulps(cagelab::simd::log_ratio(n, q), static_cast<double>(ref)));
  }
  CHECK(worst <= 2.0);
  CHECK(cagelab::simd::log_ratio(3.0, 3.0) == 0.0);
  CHECK(cagelab::simd::log_ratio(std::exp(1.0), 1.0) == Approx(1.0).epsilon(1e-15));
}
