// The hand-vectorised AVX-512 loops (the patch sampler, the residual sums) in every x86-64 build:
// compiled for AVX-512F (SHT_AVX512_TARGET) and run only where the CPU has it
// (avx512Available()), so the exported core, built for any x86-64 CPU, uses them too. Their
// results equal the scalar loops' bit for bit (test_core), so the choice never moves a box.
#pragma once

#if defined(__AVX512F__)
#define SHT_HAVE_AVX512 1
#define SHT_AVX512_TARGET
namespace sht {
namespace detail {
inline bool avx512Available() { return true; }
}  // namespace detail
}  // namespace sht
#elif defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SHT_HAVE_AVX512 1
#define SHT_AVX512_TARGET __attribute__((target("avx512f")))
namespace sht {
namespace detail {
// libgcc's (and compiler-rt's) check includes the OS's support for the 512-bit registers.
inline bool avx512Available() {
  static const bool available = __builtin_cpu_supports("avx512f");
  return available;
}
}  // namespace detail
}  // namespace sht
#else
#define SHT_HAVE_AVX512 0
#endif

#if SHT_HAVE_AVX512
#include <immintrin.h>
#endif
