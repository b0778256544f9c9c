// Run-time choice between an AVX-512, an AVX2 + FMA and the baseline (SSE2 on x86-64) build of a hot
// loop, standard C++ plus GCC/Clang attributes; private to the runtime's sources. The loops are
// element-wise and the AVX2 and AVX-512 builds contract the same expressions into FMAs, so they give the
// same bits (only the lane count differs); the FMA builds can differ from the baseline build in the last
// bit. The choice depends only on the CPU (checked once, thread-safe), so every thread of a process
// computes the same bits and one loop never mixes builds within a process.
#pragma once

//   ORIS_TARGET_AVX512    on a function definition: compile it for AVX-512 (F, BW, VL, DQ) + FMA
//   ORIS_TARGET_AVX2_FMA  on a function definition: compile it for AVX2 + FMA (empty where unsupported)
//   ORIS_ALWAYS_INLINE    on the shared loop body, so each caller compiles it for its own target
//   ORIS_NOINLINE         on the two builds, so neither is folded into a caller of the other target
//   cpu_has_avx2_fma()    true when the running CPU has AVX2 and FMA (false where ORIS_TARGET_AVX2_FMA is empty)
//   cpu_has_avx512()      true when it also has AVX-512 F, BW, VL and DQ

#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__)) && \
    !defined(ORIS_NO_SIMD_DISPATCH)
#define ORIS_SIMD_DISPATCH 1
#define ORIS_TARGET_AVX2_FMA __attribute__((target("avx2,fma")))
#define ORIS_TARGET_AVX512 __attribute__((target("avx512f,avx512bw,avx512vl,avx512dq,avx2,fma")))
#else
#define ORIS_SIMD_DISPATCH 0
#define ORIS_TARGET_AVX2_FMA
#define ORIS_TARGET_AVX512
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

inline bool cpu_has_avx512() {
#if ORIS_SIMD_DISPATCH
  static const bool has = [] {
    __builtin_cpu_init();
    return cpu_has_avx2_fma() && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq");
  }();
  return has;
#else
  return false;
#endif
}

}  // namespace oris::runtime::detail
