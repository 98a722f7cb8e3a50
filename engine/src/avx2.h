// Helpers of the AVX2 kernels (pair_kernel_avx2.cpp, grain_kernel_avx2.cpp): each compiled
// for AVX2 alone and inlined into a kernel that is, so that no other file needs the flag.
#pragma once

#include <immintrin.h>

#include <cstdint>
#include <cstring>

namespace ovallab::detail::avx2 {

using V = __m256d;
#define OVALLAB_AVX2 __attribute__((target("avx2"), always_inline)) inline

// rows a, b, c, d (one per lane) into columns: a = field 0 of the four lanes, ...
OVALLAB_AVX2 void transpose(V& a, V& b, V& c, V& d) {
  const V t0 = _mm256_unpacklo_pd(a, b), t1 = _mm256_unpackhi_pd(a, b);
  const V t2 = _mm256_unpacklo_pd(c, d), t3 = _mm256_unpackhi_pd(c, d);
  a = _mm256_permute2f128_pd(t0, t2, 0x20);
  b = _mm256_permute2f128_pd(t1, t3, 0x20);
  c = _mm256_permute2f128_pd(t0, t2, 0x31);
  d = _mm256_permute2f128_pd(t1, t3, 0x31);
}

// four doubles at p0..p3 + offset, as rows, transposed
OVALLAB_AVX2 void gather4(const double* p0, const double* p1, const double* p2, const double* p3, V& a, V& b,
                          V& c, V& d) {
  a = _mm256_loadu_pd(p0);
  b = _mm256_loadu_pd(p1);
  c = _mm256_loadu_pd(p2);
  d = _mm256_loadu_pd(p3);
  transpose(a, b, c, d);
}

OVALLAB_AVX2 V lt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
OVALLAB_AVX2 V le(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_LE_OQ); }
OVALLAB_AVX2 V gt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
OVALLAB_AVX2 V ge(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GE_OQ); }
OVALLAB_AVX2 V pick(V no, V yes, V mask) { return _mm256_blendv_pd(no, yes, mask); }
OVALLAB_AVX2 V all_ones() { return _mm256_castsi256_pd(_mm256_set1_epi64x(-1)); }
OVALLAB_AVX2 V neg(V a) { return _mm256_xor_pd(a, _mm256_set1_pd(-0.0)); }
OVALLAB_AVX2 V absv(V a) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), a); }
// four bytes as four 64-bit lanes
OVALLAB_AVX2 __m256i bytes4(const std::uint8_t* p) {
  std::int32_t w;
  std::memcpy(&w, p, 4);
  return _mm256_cvtepu8_epi64(_mm_cvtsi32_si128(w));
}
OVALLAB_AVX2 V eq(__m256i a, std::int64_t k) { return _mm256_castsi256_pd(_mm256_cmpeq_epi64(a, _mm256_set1_epi64x(k))); }

}  // namespace ovallab::detail::avx2
