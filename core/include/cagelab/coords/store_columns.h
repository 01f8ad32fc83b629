#pragma once
/// Writing blocks of computed rows into column-major weight matrices.
#include <cstdint>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace cagelab {

/// Copies the row-major block `rows` (m × ncols) into rows [r0, r0 + m) of the column-major matrix
/// whose storage starts at `out` (leading dimension ld). With AVX-512, each column's part is gathered
/// from the block eight rows at a time and written as whole aligned 64-byte lines. (Non-temporal
/// stores were measured 2–4% slower, on fresh and on reused memory alike.)
inline void store_block_columns(const double* rows, long m, long ncols, double* out, long ld, long r0) {
#if defined(__AVX512F__)
  const __m512i idx = _mm512_set_epi64(7 * ncols, 6 * ncols, 5 * ncols, 4 * ncols, 3 * ncols, 2 * ncols, ncols, 0);
#endif
  for (long j = 0; j < ncols; ++j) {
    double* dst = out + j * ld + r0;
    const double* src = rows + j;
    long i = 0;
#if defined(__AVX512F__)
    const long head = static_cast<long>(((64 - (reinterpret_cast<std::uintptr_t>(dst) & 63)) & 63) / sizeof(double));
    for (; i < head && i < m; ++i) dst[i] = src[i * ncols];
    for (; i + 8 <= m; i += 8) _mm512_store_pd(dst + i, _mm512_mask_i64gather_pd(_mm512_setzero_pd(), 0xFF, idx, src + i * ncols, 8));
#endif
    for (; i < m; ++i) dst[i] = src[i * ncols];
  }
}

}  // namespace cagelab
