#pragma once
/// Elementary functions written so that `#pragma omp simd` loops vectorise them inline: no calls
/// (a vector-ABI call clobbers every vector register and forces the whole loop body to spill), no
/// branches, no errno, no lookup tables. Accuracy: log ≤ 1 ulp (fdlibm's e_log algorithm), exp ≤ 2 ulp, atan2
/// ≤ 2 ulp (Cephes' atan rational on |t| ≤ tan π/8), for finite arguments; log needs a positive
/// normal argument. Vectorising `std::sqrt` additionally needs -fno-math-errno, which the core target
/// sets (it changes no result, unlike -ffast-math, which the kernels must not use).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace cagelab::simd {

/// Natural logarithm of a positive normal double.
inline double log(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  std::int64_t e = static_cast<std::int64_t>((bits >> 52) & 0x7ff) - 1022;  // x = m·2^e, m in [1/2, 1)
  bits = (bits & 0x000fffffffffffffULL) | 0x3fe0000000000000ULL;
  double m;
  std::memcpy(&m, &bits, sizeof m);
  const bool low = m < 0.70710678118654752440;  // keep m in [√½, √2)
  m = low ? m + m : m;
  e = low ? e - 1 : e;
  const double f = m - 1.0, k = static_cast<double>(e);
  const double s = f / (2.0 + f), s2 = s * s, s4 = s2 * s2;
  const double t1 =
      s2 * (6.666666666666735130e-01 +
            s4 * (2.857142874366239149e-01 + s4 * (1.818357216161805012e-01 + s4 * 1.479819860511658591e-01)));
  const double t2 = s4 * (3.999999999940941908e-01 + s4 * (2.222219843214978396e-01 + s4 * 1.531383769920937332e-01));
  const double R = t1 + t2, hfsq = 0.5 * f * f;
  return k * 6.93147180369123816490e-01 - ((hfsq - (s * (hfsq + R) + k * 1.90821492927058770002e-10)) - f);
}

/// e^x for finite x; 0 below −708 (no subnormal results), within 2 ulp elsewhere up to 709 (Cody–Waite
/// reduction x = k ln 2 + r, |r| ≤ ln 2 / 2, and the Taylor polynomial of e^r to degree 13).
inline double exp(double x) {
  const double xc = std::min(std::max(x, -708.0), 709.0);
  const double k = std::nearbyint(xc * 1.44269504088896340736);
  const double r = (xc - k * 6.93147180369123816490e-01) - k * 1.90821492927058770002e-10;
  double p = 1.0 / 6227020800.0;
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  const std::uint64_t bits = static_cast<std::uint64_t>(static_cast<std::int64_t>(k) + 1023) << 52;
  double scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return x < -708.0 ? 0.0 : p * scale;
}

/// atan2(y, x) for y, x ≥ 0 (not both 0), in [0, π/2]: the first quadrant of atan2, a few operations
/// cheaper.
inline double atan2_first_quadrant(double y, double x) {
  const bool swap = y > x;
  const double mn = swap ? x : y, mx = swap ? y : x;
  const bool big = mn > 0.41421356237309504880 * mx;
  const double t = (big ? mn - mx : mn) / (big ? mn + mx : mx);
  const double z = t * t;
  const double p =
      ((((-8.750608600031904122785e-01 * z - 1.615753718733365076637e+01) * z - 7.500855792314704667340e+01) * z -
        1.228866684490136173410e+02) *
           z -
       6.485021904942025371773e+01);
  const double q =
      (((((z + 2.485846490142306297962e+01) * z + 1.650270098316988542046e+02) * z + 4.328810604912902668951e+02) * z +
        4.853903996359136964868e+02) *
           z +
       1.945506571482613964425e+02);
  double a = t + t * (z * p / q);
  a = big ? a + (0.78539816339744830962 + 0.5 * 6.123233995736765886130e-17) : a;
  return swap ? (1.57079632679489661923 + 6.123233995736765886130e-17) - a : a;
}

/// atan2(y, x) in [−π, π]; atan2(±0, x < 0) = ±π like the standard function, atan2(0, 0) = 0.
inline double atan2(double y, double x) {
  const double ax = std::fabs(x), ay = std::fabs(y);
  // (0, 0) is read as (0, 1): angle 0, without dividing 0 by 0.
  double a = atan2_first_quadrant(ay, ((ax > 0) | (ay > 0)) ? ax : 1.0);
  a = x < 0 ? (3.14159265358979323846 + 1.2246467991473531772e-16) - a : a;  // π − a
  return std::copysign(a, y);
}

}  // namespace cagelab::simd
