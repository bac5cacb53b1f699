#pragma once
// GCC 12's own AVX-512 intrinsics (avx512fintrin.h) build their undefined
// vectors as `__m512 __Y = __Y;`, which -Wmaybe-uninitialized and
// -Wuninitialized then report wherever Eigen's AVX-512 kernels are inlined
// (GCC bug 105593, fixed in GCC 13): hundreds of false warnings per
// translation unit. The build force-includes this header with GCC 12 and
// AVX-512 (CMakeLists.txt), so that the intrinsics are first read here with
// those two warnings off for their own lines only: every other line of
// midhmi and of its consumers keeps them.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ < 13 && defined(__AVX512F__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#endif
