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

TEST_CASE("atan2 matches the standard function within 2 ulp in all quadrants", "[simd]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> scale(-300, 300);
  double worst = 0;
  for (int i = 0; i < 2000000; ++i) {
    const double y = std::ldexp(u(rng), i % 3 == 0 ? scale(rng) : 0),
                 x = std::ldexp(u(rng), i % 5 == 0 ? scale(rng) : 0);
    worst = std::max(worst, ulps(cagelab::simd::atan2(y, x), std::atan2(y, x)));
  }
  CHECK(worst <= 2.0);
  CHECK(cagelab::simd::atan2(0.0, 0.0) == 0.0);
  CHECK(cagelab::simd::atan2(0.0, -1.0) == std::atan2(0.0, -1.0));
  CHECK(cagelab::simd::atan2(-0.0, -1.0) == std::atan2(-0.0, -1.0));
  CHECK(cagelab::simd::atan2(1.0, 0.0) == Approx(M_PI / 2).epsilon(1e-16));
  CHECK(cagelab::simd::atan2(1e-300, 1.0) == 1e-300);
}

TEST_CASE("the first-quadrant atan2 agrees with the standard one within 2 ulp", "[simd]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, M_PI / 2);
  double worst = 0;
  for (int i = 0; i < 2000000; ++i) {
    const double a = i % 4 == 0 ? std::ldexp(u(rng), -(i % 200)) : u(rng);
    const double s = std::sin(a), c = std::cos(a);
    worst = std::max(worst, ulps(cagelab::simd::atan2_first_quadrant(s, c), std::atan2(s, c)));
  }
  CHECK(worst <= 2.0);
  CHECK(cagelab::simd::atan2_first_quadrant(0.0, 1.0) == 0.0);
  CHECK(cagelab::simd::atan2_first_quadrant(1.0, 0.0) == Approx(M_PI / 2).epsilon(1e-16));
}

TEST_CASE("log matches the standard function within 1 ulp", "[simd]") {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  std::uniform_int_distribution<int> scale(-1000, 1000);
  double worst = 0;
  for (int i = 0; i < 2000000; ++i) {
    const double x = std::ldexp(u(rng), i % 2 ? scale(rng) : 0);
    worst = std::max(worst, ulps(cagelab::simd::log(x), std::log(x)));
  }
  CHECK(worst <= 1.0);
  CHECK(cagelab::simd::log(1.0) == 0.0);
}

TEST_CASE("exp matches the standard function within 2 ulp and flushes below -708 to 0", "[simd]") {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-708.0, 709.0), small(-1.0, 1.0);
  double worst = 0;
  for (int i = 0; i < 2000000; ++i) {
    const double x = i % 2 ? u(rng) : small(rng);
    worst = std::max(worst, ulps(cagelab::simd::exp(x), std::exp(x)));
  }
  CHECK(worst <= 2.0);
  CHECK(cagelab::simd::exp(0.0) == 1.0);
  CHECK(cagelab::simd::exp(-709.0) == 0.0);
  CHECK(cagelab::simd::exp(-1e300) == 0.0);
}
