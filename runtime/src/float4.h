// Four floats in one SSE / NEON register (GCC and Clang vector extensions), for the per-vertex xyz math
// of the runtime's loops (lane 3 is padding whatever it holds); private to the runtime's sources.
// Element-wise operators, so a target with FMA contracts a * b - c the way it contracts the scalar
// expression; a plain struct of four floats where the extensions are missing.
#pragma once

#include <cstring>

#include "simd_dispatch.h"

namespace oris::runtime::detail {

#if defined(__GNUC__) || defined(__clang__)
typedef float Float4 __attribute__((vector_size(16)));
// The same at any float's alignment, for loads and stores (a vector of floats aliases floats only,
// unlike memcpy's bytes, so pointers held in memory need not be reloaded after each store).
typedef float Float4Unaligned __attribute__((vector_size(16), aligned(4)));

// (y, z, x, w) of a.
ORIS_ALWAYS_INLINE Float4 yzx(Float4 a) { return __builtin_shufflevector(a, a, 1, 2, 0, 3); }
#else
struct Float4 {
  float v[4];
  float& operator[](int i) { return v[i]; }
  float operator[](int i) const { return v[i]; }
};
inline Float4 operator+(Float4 a, Float4 b) { return {{a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]}}; }
inline Float4 operator-(Float4 a, Float4 b) { return {{a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3]}}; }
inline Float4 operator*(Float4 a, Float4 b) { return {{a[0] * b[0], a[1] * b[1], a[2] * b[2], a[3] * b[3]}}; }
inline Float4 yzx(Float4 a) { return {{a[1], a[2], a[0], a[3]}}; }
#endif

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

// (b - a) x (c - a) in lanes 0..2 (lane 3: a function of the lanes 3 only). Lane i is
// e1[i+1] e2[i+2] - e1[i+2] e2[i+1] (indices mod 3), from one product and one multiply-subtract.
ORIS_ALWAYS_INLINE Float4 triangle_normal(Float4 a, Float4 b, Float4 c) {
  const Float4 e1 = b - a, e2 = c - a;
  return yzx(e1 * yzx(e2) - yzx(e1) * e2);
}

}  // namespace oris::runtime::detail
