// Four floats in one SSE / NEON register (GCC and Clang vector extensions), for the per-vertex xyz math
// of the runtime's loops (lane 3 is padding whatever it holds); private to the runtime's sources.
// Element-wise operators, so a target with FMA contracts a * b - c the way it contracts the scalar
// expression; a plain struct of four floats where the extensions are missing.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "simd_dispatch.h"

#if ORIS_SIMD_DISPATCH
#include <xmmintrin.h>
#endif

namespace oris::runtime::detail {

#if defined(__GNUC__) || defined(__clang__)
typedef float Float4 __attribute__((vector_size(16)));
// The same at any float's alignment, for loads and stores (a vector of floats aliases floats only,
// unlike memcpy's bytes, so pointers held in memory need not be reloaded after each store).
typedef float Float4Unaligned __attribute__((vector_size(16), aligned(4)));

typedef int32_t Int4 __attribute__((vector_size(16)));  // lane masks: -1 (true) or 0

// Lanes (a, b)[I...] (0..3: a's lanes, 4..7: b's).
template <int I0, int I1, int I2, int I3>
ORIS_ALWAYS_INLINE Float4 shuffle(Float4 a, Float4 b) {
  return __builtin_shufflevector(a, b, I0, I1, I2, I3);
}
ORIS_ALWAYS_INLINE Int4 less_equal(Float4 a, Float4 b) { return a <= b; }
ORIS_ALWAYS_INLINE Int4 greater(Float4 a, Float4 b) { return a > b; }
ORIS_ALWAYS_INLINE Float4 select(Int4 mask, Float4 yes, Float4 no) { return mask ? yes : no; }
ORIS_ALWAYS_INLINE Float4 splat(float x) { return Float4{x, x, x, x}; }
#else
struct Float4 {
  float v[4];
  float& operator[](int i) { return v[i]; }
  float operator[](int i) const { return v[i]; }
};
inline Float4 operator+(Float4 a, Float4 b) { return {{a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]}}; }
inline Float4 operator-(Float4 a, Float4 b) { return {{a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3]}}; }
inline Float4 operator*(Float4 a, Float4 b) { return {{a[0] * b[0], a[1] * b[1], a[2] * b[2], a[3] * b[3]}}; }
struct Int4 {
  int32_t v[4];
  int32_t operator[](int i) const { return v[i]; }
};
inline Int4 operator&(Int4 a, Int4 b) { return {{a[0] & b[0], a[1] & b[1], a[2] & b[2], a[3] & b[3]}}; }
template <int I0, int I1, int I2, int I3>
inline Float4 shuffle(Float4 a, Float4 b) {
  const auto lane = [&](int i) { return i < 4 ? a[i] : b[i - 4]; };
  return {{lane(I0), lane(I1), lane(I2), lane(I3)}};
}
inline Int4 less_equal(Float4 a, Float4 b) { return {{-(a[0] <= b[0]), -(a[1] <= b[1]), -(a[2] <= b[2]), -(a[3] <= b[3])}}; }
inline Int4 greater(Float4 a, Float4 b) { return {{-(a[0] > b[0]), -(a[1] > b[1]), -(a[2] > b[2]), -(a[3] > b[3])}}; }
inline Float4 select(Int4 m, Float4 yes, Float4 no) {
  return {{m[0] ? yes[0] : no[0], m[1] ? yes[1] : no[1], m[2] ? yes[2] : no[2], m[3] ? yes[3] : no[3]}};
}
inline Float4 splat(float x) { return {{x, x, x, x}}; }
inline Float4 operator/(Float4 a, Float4 b) { return {{a[0] / b[0], a[1] / b[1], a[2] / b[2], a[3] / b[3]}}; }
#endif

// (y, z, x, w) of a.
ORIS_ALWAYS_INLINE Float4 yzx(Float4 a) { return shuffle<1, 2, 0, 3>(a, a); }

// Square root of each lane (IEEE, as std::sqrt).
ORIS_ALWAYS_INLINE Float4 sqrt4(Float4 a) {
#if ORIS_SIMD_DISPATCH
  return Float4(_mm_sqrt_ps(__m128(a)));
#else
  Float4 r = a;
  for (int i = 0; i < 4; ++i) r[i] = std::sqrt(a[i]);
  return r;
#endif
}

// p[0 .. 4), any alignment.
#if defined(__GNUC__) || defined(__clang__)
ORIS_ALWAYS_INLINE Float4 load4(const float* p) { return *reinterpret_cast<const Float4Unaligned*>(p); }
ORIS_ALWAYS_INLINE void store4(float* p, Float4 a) { *reinterpret_cast<Float4Unaligned*>(p) = a; }
#else
ORIS_ALWAYS_INLINE Float4 load4(const float* p) {
  Float4 a;
  std::memcpy(&a, p, sizeof a);
  return a;
}
ORIS_ALWAYS_INLINE void store4(float* p, Float4 a) { std::memcpy(p, &a, sizeof a); }
#endif
// (p[0], p[1], p[2], 0).
ORIS_ALWAYS_INLINE Float4 load3(const float* p) {
  Float4 a = {p[0], p[1], p[2], 0.0f};
  return a;
}
ORIS_ALWAYS_INLINE void store3(float* p, Float4 a) {
  p[0] = a[0];
  p[1] = a[1];
  p[2] = a[2];
}

// Four points (lanes 0..2 of r0..r3) as their x, y and z lanes.
ORIS_ALWAYS_INLINE void transpose3(Float4 r0, Float4 r1, Float4 r2, Float4 r3, Float4& x, Float4& y, Float4& z) {
  const Float4 xy01 = shuffle<0, 4, 1, 5>(r0, r1), xy23 = shuffle<0, 4, 1, 5>(r2, r3);  // x0 x1 y0 y1, x2 x3 y2 y3
  const Float4 z01 = shuffle<2, 6, 3, 7>(r0, r1), z23 = shuffle<2, 6, 3, 7>(r2, r3);    // z0 z1 w0 w1, z2 z3 w2 w3
  x = shuffle<0, 1, 4, 5>(xy01, xy23);
  y = shuffle<2, 3, 6, 7>(xy01, xy23);
  z = shuffle<0, 1, 4, 5>(z01, z23);
}
// x, y and z lanes of four points written as 12 packed floats out[0 .. 12) (x0 y0 z0 x1 ...).
ORIS_ALWAYS_INLINE void store_interleaved3(float* out, Float4 x, Float4 y, Float4 z) {
  const Float4 xy01 = shuffle<0, 4, 1, 5>(x, y), xy23 = shuffle<2, 6, 3, 7>(x, y);  // x0 y0 x1 y1, x2 y2 x3 y3
  store4(out, shuffle<0, 1, 4, 2>(xy01, z));                                        // x0 y0 z0 x1
  store4(out + 4, shuffle<0, 1, 4, 5>(shuffle<3, 5, 0, 0>(xy01, z), xy23));         // y1 z1 x2 y2
  store4(out + 8, shuffle<2, 6, 7, 3>(z, xy23));                                    // z2 x3 y3 z3
}

// Four vectors (x, y, z lanes) scaled to unit length; (0, 0, 1) where the length is zero or not finite.
ORIS_ALWAYS_INLINE void normalize3(Float4& x, Float4& y, Float4& z) {
  const Float4 length2 = x * x + y * y + z * z;
  const Int4 usable = greater(length2, splat(0.0f)) & less_equal(length2, splat(std::numeric_limits<float>::max()));
  const Float4 inverse = splat(1.0f) / sqrt4(select(usable, length2, splat(1.0f)));
  x = select(usable, x * inverse, splat(0.0f));
  y = select(usable, y * inverse, splat(0.0f));
  z = select(usable, z * inverse, splat(1.0f));
}

// (b - a) x (c - a) in lanes 0..2 (lane 3: a function of the lanes 3 only). Lane i is
// e1[i+1] e2[i+2] - e1[i+2] e2[i+1] (indices mod 3), from one product and one multiply-subtract.
ORIS_ALWAYS_INLINE Float4 triangle_normal(Float4 a, Float4 b, Float4 c) {
  const Float4 e1 = b - a, e2 = c - a;
  return yzx(e1 * yzx(e2) - yzx(e1) * e2);
}

}  // namespace oris::runtime::detail
