#pragma once
// The CPU's vector paths. Debian builds for plain x86-64 (SSE2), so the per-pixel loops are also built
// for AVX2 (a function attribute, no build flag) and the one taken is chosen at run time: AVX2 where
// the CPU has it and set_cpu_vector has not turned it off. Both give the same bytes and floats: the
// loops compute ridge_impl.hpp's expressions lane by lane, and the AVX2 target has no fused
// multiply-add to contract them into. Other architectures take the plain loops.
#if defined(__GNUC__) && defined(__x86_64__)
#define LANEMAP_HAVE_AVX2_PATH 1
#define LANEMAP_TARGET_AVX2 __attribute__((target("avx2")))
#else
#define LANEMAP_HAVE_AVX2_PATH 0
#define LANEMAP_TARGET_AVX2
#endif

namespace lanemap::loc::vector_path {

/// Whether the AVX2 loops run now (the CPU has AVX2 and they are not turned off).
bool avx2();

} // namespace lanemap::loc::vector_path
