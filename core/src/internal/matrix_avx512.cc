#include "internal/matrix_avx512.h"

#include <cstdint>
#include <utility>

#include "internal/kernels.h"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(ORIENT_NO_TARGET_CLONES)
#define ORIENT_MATRIX_AVX512 1
#include <immintrin.h>
#endif

namespace orient::internal {

#ifdef ORIENT_MATRIX_AVX512

namespace {

// Eight samples' matrices are 72 consecutive values, nine vectors of eight. Value p of
// them is element p % 9 of sample p / 9. Vector j mixes (at most) samples j·8/9 and the
// next: Gather holds, per lane, the element's place in the pair of transposed samples
// (0–7 the first, 8–15 the second), and Last marks the lanes of element 8 (not in the 8×8
// transpose) with the sample they take it from.
struct StorePlan {
  int64_t gather[9][8];
  int64_t last[9][8];
  uint8_t last_mask[9];
  int first_sample[9];
};

constexpr StorePlan MakeStorePlan() {
  StorePlan plan{};
  for (int j = 0; j < 9; ++j) {
    const int l0 = j * 8 / 9 < 7 ? j * 8 / 9 : 6;  // the pair (l0, l0 + 1) stays in 0..7
    plan.first_sample[j] = l0;
    plan.last_mask[j] = 0;
    for (int i = 0; i < 8; ++i) {
      const int p = 8 * j + i, l = p / 9, c = p % 9;
      plan.gather[j][i] = c < 8 ? 8 * (l - l0) + c : 0;
      plan.last[j][i] = l;
      if (c == 8) plan.last_mask[j] |= static_cast<uint8_t>(1u << i);
    }
  }
  return plan;
}

constexpr StorePlan kPlan = MakeStorePlan();

// The masked forms with every lane set are the plain instructions; the plain intrinsics
// start from _mm512_undefined_pd, which GCC 12 reports as maybe uninitialised.
constexpr __mmask8 kAll = 0xFF;

__attribute__((target("avx512f"))) inline void Transpose8(const __m512d r[8], __m512d s[8]) {
  __m512d a[8], b[8];
  for (int k = 0; k < 4; ++k) {
    a[2 * k] = _mm512_mask_unpacklo_pd(r[2 * k], kAll, r[2 * k], r[2 * k + 1]);
    a[2 * k + 1] = _mm512_mask_unpackhi_pd(r[2 * k], kAll, r[2 * k], r[2 * k + 1]);
  }
  const __m512i lo = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
  const __m512i hi = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
  for (int h = 0; h < 2; ++h) {  // rows 0–3, then rows 4–7
    const __m512d* p = a + 4 * h;
    b[4 * h + 0] = _mm512_permutex2var_pd(p[0], lo, p[2]);
    b[4 * h + 1] = _mm512_permutex2var_pd(p[1], lo, p[3]);
    b[4 * h + 2] = _mm512_permutex2var_pd(p[0], hi, p[2]);
    b[4 * h + 3] = _mm512_permutex2var_pd(p[1], hi, p[3]);
  }
  for (int k = 0; k < 4; ++k) {
    s[k] = _mm512_mask_shuffle_f64x2(b[k], kAll, b[k], b[k + 4], 0x44);
    s[k + 4] = _mm512_mask_shuffle_f64x2(b[k], kAll, b[k], b[k + 4], 0xEE);
  }
}

}  // namespace

bool HaveMatrixAvx512() {
  static const bool have = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") != 0;
  }();
  return have;
}

__attribute__((target("avx512f"))) void EncodeMatrixAvx512(const QuatTile& t, int n, double vsign,
                                                           bool colmajor, double* out) {
  const __m512d vs = _mm512_set1_pd(vsign), one = _mm512_set1_pd(1.0);
  const __m512d two = _mm512_set1_pd(2.0);
  int l = 0;
  for (; l + 8 <= n; l += 8, out += 72) {
    const __m512d w = _mm512_load_pd(t.w + l);
    const __m512d x = _mm512_mul_pd(vs, _mm512_load_pd(t.x + l));
    const __m512d y = _mm512_mul_pd(vs, _mm512_load_pd(t.y + l));
    const __m512d z = _mm512_mul_pd(vs, _mm512_load_pd(t.z + l));
    const __m512d xx = _mm512_mul_pd(x, x), yy = _mm512_mul_pd(y, y);
    const __m512d zz = _mm512_mul_pd(z, z);
    // ((w·w + x·x) + y·y) + z·z, as the scalar formula.
    const __m512d n2 = _mm512_add_pd(_mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(w, w), xx), yy), zz);
    const __m512d s = _mm512_div_pd(two, n2);
    const __m512d xy = _mm512_mul_pd(x, y), xz = _mm512_mul_pd(x, z);
    const __m512d yz = _mm512_mul_pd(y, z);
    const __m512d wx = _mm512_mul_pd(w, x), wy = _mm512_mul_pd(w, y);
    const __m512d wz = _mm512_mul_pd(w, z);
    __m512d m[9];  // row-major
    m[0] = _mm512_sub_pd(one, _mm512_mul_pd(s, _mm512_add_pd(yy, zz)));
    m[1] = _mm512_mul_pd(s, _mm512_sub_pd(xy, wz));
    m[2] = _mm512_mul_pd(s, _mm512_add_pd(xz, wy));
    m[3] = _mm512_mul_pd(s, _mm512_add_pd(xy, wz));
    m[4] = _mm512_sub_pd(one, _mm512_mul_pd(s, _mm512_add_pd(xx, zz)));
    m[5] = _mm512_mul_pd(s, _mm512_sub_pd(yz, wx));
    m[6] = _mm512_mul_pd(s, _mm512_sub_pd(xz, wy));
    m[7] = _mm512_mul_pd(s, _mm512_add_pd(yz, wx));
    m[8] = _mm512_sub_pd(one, _mm512_mul_pd(s, _mm512_add_pd(xx, yy)));
    if (colmajor) {
      std::swap(m[1], m[3]);
      std::swap(m[2], m[6]);
      std::swap(m[5], m[7]);
    }
    __m512d sample[8];
    Transpose8(m, sample);
    for (int j = 0; j < 9; ++j) {
      const int l0 = kPlan.first_sample[j];
      __m512d v =
          _mm512_permutex2var_pd(sample[l0], _mm512_loadu_si512(kPlan.gather[j]), sample[l0 + 1]);
      v = _mm512_mask_permutexvar_pd(v, kPlan.last_mask[j], _mm512_loadu_si512(kPlan.last[j]),
                                     m[8]);
      _mm512_storeu_pd(out + 8 * j, v);
    }
  }
  for (; l < n; ++l, out += 9) {  // the last samples of the tile, one by one
    double r[9];
    QuatToMatrix({t.w[l], vsign * t.x[l], vsign * t.y[l], vsign * t.z[l]}, r);
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) out[colmajor ? 3 * b + a : 3 * a + b] = r[3 * a + b];
    }
  }
}

#else  // no AVX-512 build: never chosen

bool HaveMatrixAvx512() { return false; }
void EncodeMatrixAvx512(const QuatTile&, int, double, bool, double*) {}

#endif

}  // namespace orient::internal
