#pragma once
/// Elementary functions written so that `#pragma omp simd` loops vectorise them inline: no calls
/// (a vector-ABI call clobbers every vector register and forces the whole loop body to spill), no
/// branches, no errno, no lookup tables, and as few divisions as possible (a vector division or
/// square root costs as much as a dozen fused multiply-adds, and they dominate the kernels).
/// Accuracy, for finite arguments: log_ratio ≤ 2 ulp, atan2 ≤ 4 ulp and half_angle ≤ 3 ulp (checked against
/// the standard functions by the core tests). Vectorising `std::sqrt` additionally needs
/// -fno-math-errno, which the core target sets (it changes no result, unlike -ffast-math, which the
/// kernels must not use).
#include <cmath>
#include <cstdint>
#include <cstring>

namespace cagelab::simd {

namespace detail {

/// Splits a positive normal double into m in [1, 2) and its exponent.
inline double mantissa(double x, std::int64_t& e) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  e = static_cast<std::int64_t>((bits >> 52) & 0x7ff) - 1023;
  bits = (bits & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL;
  double m;
  std::memcpy(&m, &bits, sizeof m);
  return m;
}

/// asin(y) − y for |y| ≤ sin(π/16) and atan(t) − t for |t| ≤ tan(π/16): their Taylor series to
/// degree 25 (truncation below 1e-18 relative), in z = y² or t².
inline double asin_tail(double y, double z) {
  double p = 6.44721031188964875e-03;
  p = p * z + 7.31252587359884545e-03;
  p = p * z + 8.39033580961681506e-03;
  p = p * z + 9.76160952919407840e-03;
  p = p * z + 1.15518008961397051e-02;
  p = p * z + 1.39648437500000007e-02;
  p = p * z + 1.73527644230769239e-02;
  p = p * z + 2.23721590909090919e-02;
  p = p * z + 3.03819444444444441e-02;
  p = p * z + 4.46428571428571438e-02;
  p = p * z + 7.49999999999999972e-02;
  p = p * z + 1.66666666666666657e-01;
  return y * z * p;
}
inline double atan_tail(double t, double z) {
  double p = 4.0e-02;
  p = p * z - 4.34782608695652162e-02;
  p = p * z + 4.76190476190476164e-02;
  p = p * z - 5.26315789473684181e-02;
  p = p * z + 5.88235294117647051e-02;
  p = p * z - 6.66666666666666657e-02;
  p = p * z + 7.69230769230769273e-02;
  p = p * z - 9.09090909090909116e-02;
  p = p * z + 1.11111111111111105e-01;
  p = p * z - 1.42857142857142849e-01;
  p = p * z + 2.00000000000000011e-01;
  p = p * z - 3.33333333333333315e-01;
  return t * z * p;
}

/// The multiple β = kπ/8 (k = 0…4) nearest to the angle in [0, π/2] of the direction (c, s), c, s ≥ 0,
/// found by comparing s with c·tan of the odd multiples of π/16; its cosine and sine, and β as a
/// double plus the (tiny) rest in `lo`.
inline double nearest_eighth(double s, double c, double& cb, double& sb, double& lo) {
  const bool b1 = s > 0.19891236737965800691 * c, b2 = s > 0.66817863791929891999 * c;
  const bool b3 = s > 1.49660576266548901760 * c, b4 = s > 5.02733949212584810451 * c;
  cb = b4 ? 0.0 : b3 ? 0.38268343236508977173 : b2 ? 0.70710678118654752440 : b1 ? 0.92387953251128675613 : 1.0;
  sb = b4 ? 1.0 : b3 ? 0.92387953251128675613 : b2 ? 0.70710678118654752440 : b1 ? 0.38268343236508977173 : 0.0;
  lo = b4 ? 6.12323399573676603587e-17 : b3 ? 4.59242549680257421875e-17 : b2 ? 3.06161699786838301793e-17
     : b1 ? 1.53080849893419150897e-17 : 0.0;
  return b4 ? 1.57079632679489661923 : b3 ? 1.17809724509617246442 : b2 ? 0.78539816339744830962
         : b1 ? 0.39269908169872415481 : 0.0;
}

}  // namespace detail

/// log(n / q) for positive normal n and q, with one division: n and q are split into mantissas and
/// exponents, the mantissa ratio m is brought into [√½, √2) by a power of two, and
/// log m = 2 atanh(s) with s = (m − 1)/(m + 1) = (mn − mq)/(mn + mq), whose numerator is exact.
inline double log_ratio(double n, double q) {
  std::int64_t en, eq;
  double mn = detail::mantissa(n, en);
  const double mq = detail::mantissa(q, eq);
  const bool low = mn < 0.70710678118654752440 * mq, high = mn >= 1.41421356237309504880 * mq;
  mn = low ? mn + mn : (high ? 0.5 * mn : mn);
  const double k = static_cast<double>(en - eq) + (low ? -1.0 : (high ? 1.0 : 0.0));
  const double s = (mn - mq) / (mn + mq), z = s * s, w = z * z;
  // fdlibm's e_log coefficients: 2 atanh(s) = 2s + s·R(z).
  const double t1 = w * (3.999999999940941908e-01 + w * (2.222219843214978396e-01 + w * 1.531383769920937332e-01));
  const double t2 = z * (6.666666666666735130e-01 +
                         w * (2.857142874366239149e-01 + w * (1.818357216161805012e-01 + w * 1.479819860511658591e-01)));
  return k * 6.93147180369123816490e-01 + ((2.0 * s + s * (t1 + t2)) + k * 1.90821492927058770002e-10);
}

/// atan2(y, x) in [−π, π]; atan2(±0, x < 0) = ±π like the standard function, atan2(0, 0) = 0. One
/// division: the direction is rotated back by the nearest multiple of π/8, leaving |t| ≤ tan(π/16).
inline double atan2(double y, double x) {
  const double ax = std::fabs(x), ay = std::fabs(y);
  double cb, sb, lo;
  const double beta = detail::nearest_eighth(ay, ax, cb, sb, lo);
  const double xr = ax * cb + ay * sb, yr = ay * cb - ax * sb;
  const double t = yr / (xr > 0 ? xr : 1.0), z = t * t;
  double a = beta + (t + (detail::atan_tail(t, z) + lo));
  a = x < 0 ? (3.14159265358979323846 + 1.2246467991473531772e-16) - a : a;  // π − a
  return std::copysign(a, y);
}

/// The angle a in [0, π/2] whose sine and cosine are (s, c), s, c ≥ 0, s² + c² = 1 to rounding (the
/// half angles of mean value coordinates come this way). No division: a = β + asin(s cos β − c sin β)
/// with β the nearest multiple of π/8, so that the argument is at most sin(π/16).
inline double half_angle(double s, double c) {
  double cb, sb, lo;
  const double beta = detail::nearest_eighth(s, c, cb, sb, lo);
  const double y = s * cb - c * sb;
  return beta + (y + (detail::asin_tail(y, y * y) + lo));
}

}  // namespace cagelab::simd
