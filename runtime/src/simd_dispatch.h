// Run-time choice between an AVX2 + FMA build of a hot loop and the baseline (SSE2 on x86-64) build,
// standard C++ plus GCC/Clang attributes; private to the runtime's sources.
//
//   ORIS_TARGET_AVX2_FMA  on a function definition: compile it for AVX2 + FMA (empty where unsupported)
//   ORIS_ALWAYS_INLINE    on the shared loop body, so each caller compiles it for its own target
//   ORIS_NOINLINE         on the two builds, so neither is folded into a caller of the other target
//   oris::runtime::detail::cpu_has_avx2_fma()  true when the running CPU has AVX2 and FMA (false where
//                                              ORIS_TARGET_AVX2_FMA is empty)
//
// The choice depends only on the CPU, so every thread of a process computes the same bits. The AVX2
// build contracts a * b + c into one FMA (one rounding), so its results can differ from the baseline
// build's in the last bit; within one process they never mix for one loop.
#pragma once

#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__)) && \
    !defined(ORIS_NO_SIMD_DISPATCH)
#define ORIS_SIMD_DISPATCH 1
#define ORIS_TARGET_AVX2_FMA __attribute__((target("avx2,fma")))
#else
#define ORIS_SIMD_DISPATCH 0
#define ORIS_TARGET_AVX2_FMA
#endif

#if defined(__GNUC__) || defined(__clang__)
#define ORIS_ALWAYS_INLINE inline __attribute__((always_inline))
#define ORIS_NOINLINE __attribute__((noinline))
#else
#define ORIS_ALWAYS_INLINE inline
#define ORIS_NOINLINE
#endif

namespace oris::runtime::detail {

inline bool cpu_has_avx2_fma() {
#if ORIS_SIMD_DISPATCH
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  }();
  return has;
#else
  return false;
#endif
}

}  // namespace oris::runtime::detail
