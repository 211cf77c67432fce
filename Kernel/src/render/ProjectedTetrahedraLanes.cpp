// TetViz kernel: the projected-tetrahedra renderer's lane code
// (ProjectedTetrahedra.h): the segments of a batch of pixels and their
// emission-absorption integrals over the transfer function's pieces, eight
// pixels at a time with AVX-512, four with AVX2 + FMA or the baseline
// (picked at run time).

// The vector lane type below is passed only between inlined functions, so
// the ABI note on passing it by value does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

#include "ProjectedTetrahedraInternal.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>

// The batch loops of the renderer are compiled three times where the
// compiler can (GCC/Clang, x86-64): eight lanes for AVX-512 (F, VL, DQ, BW),
// four for AVX2 + FMA and four for the baseline, each a function with its
// own target attribute, picked once at run time (__builtin_cpu_supports).
// (Not target_clones: GCC 12 scalarizes the 512-bit masked selects in such
// clones.)
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__) && !defined(TETVIZ_NO_SIMD_CLONES)
#define TETVIZ_SIMD_DISPATCH 1
#define TETVIZ_TARGET_AVX512 __attribute__((target("avx512f,avx512vl,avx512dq,avx512bw,avx2,fma")))
#define TETVIZ_TARGET_AVX2 __attribute__((target("avx2,fma")))
#include <immintrin.h>
#endif

namespace tetviz
{
namespace projected
{
namespace
{

// N doubles, and their comparison masks (GCC/Clang vector extensions: one
// AVX-512 register for N = 8 in the AVX-512 code, one AVX2 register for
// N = 4 in the AVX2 code, two SSE2 registers in the baseline; the same
// arithmetic on every lane as the scalar code).
template <int N>
struct LaneTypes
{
  typedef double V __attribute__((vector_size(8 * N)));
  typedef long long M __attribute__((vector_size(8 * N)));
};

#define TETVIZ_LANE_TARGET
#define TETVIZ_LANE_N 4
#define TETVIZ_LANE_NS base
#define TETVIZ_LANE_ISA 0
#include "ProjectedTetrahedraLanesBody.h"
#undef TETVIZ_LANE_TARGET
#undef TETVIZ_LANE_N
#undef TETVIZ_LANE_NS
#undef TETVIZ_LANE_ISA
#ifdef TETVIZ_SIMD_DISPATCH
#define TETVIZ_LANE_TARGET TETVIZ_TARGET_AVX2
#define TETVIZ_LANE_N 4
#define TETVIZ_LANE_NS avx2
#define TETVIZ_LANE_ISA 1
#include "ProjectedTetrahedraLanesBody.h"
#undef TETVIZ_LANE_TARGET
#undef TETVIZ_LANE_N
#undef TETVIZ_LANE_NS
#undef TETVIZ_LANE_ISA
#define TETVIZ_LANE_TARGET TETVIZ_TARGET_AVX512
#define TETVIZ_LANE_N 8
#define TETVIZ_LANE_NS avx512
#define TETVIZ_LANE_ISA 2
#include "ProjectedTetrahedraLanesBody.h"
#undef TETVIZ_LANE_TARGET
#undef TETVIZ_LANE_N
#undef TETVIZ_LANE_NS
#undef TETVIZ_LANE_ISA
#endif

/// 2: AVX-512 (F, VL, DQ, BW), 1: AVX2 + FMA, 0: baseline; the environment
/// variable TETVIZ_SIMD=avx2|base caps it (for comparisons).
int cpuInstructionSet()
{
#ifdef TETVIZ_SIMD_DISPATCH
  static const int isa = [] {
    __builtin_cpu_init();
    int level = 0;
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
    {
      level = 1;
      if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
        __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw"))
      {
        level = 2;
      }
    }
    if (const char* e = std::getenv("TETVIZ_SIMD"))
    {
      if (std::strcmp(e, "avx2") == 0)
        level = std::min(level, 1);
      else if (std::strcmp(e, "base") == 0)
        level = 0;
    }
    return level;
  }();
  return isa;
#else
  return 0;
#endif
}

} // namespace

// Called from the other files (m a multiple of kLanes = 8).
template <bool Parallel>
void batchSegments(PixelBatch& b, int m, const TetPlanes& tp, double zNear, double termT, int isa)
{
#ifdef TETVIZ_SIMD_DISPATCH
  switch (isa)
  {
    case 2:
      avx512::laneSegments<Parallel>(b, m, tp, zNear, termT);
      return;
    case 1:
      avx2::laneSegments<Parallel>(b, m, tp, zNear, termT);
      return;
    default:
      break;
  }
#endif
  base::laneSegments<Parallel>(b, m, tp, zNear, termT);
}
template void batchSegments<false>(PixelBatch& b, int m, const TetPlanes& tp, double zNear, double termT, int isa);
template void batchSegments<true>(PixelBatch& b, int m, const TetPlanes& tp, double zNear, double termT, int isa);

void batchPieces(PixelBatch& b, int m, const PieceLines& pl, double invUnit, Id& pieces, int isa)
{
#ifdef TETVIZ_SIMD_DISPATCH
  switch (isa)
  {
    case 2:
      avx512::lanePieces(b, m, pl, invUnit, pieces);
      return;
    case 1:
      avx2::lanePieces(b, m, pl, invUnit, pieces);
      return;
    default:
      break;
  }
#endif
  base::lanePieces(b, m, pl, invUnit, pieces);
}

} // namespace projected

int projectedTetrahedraInstructionSet(int requested)
{
  const int cpu = projected::cpuInstructionSet();
  return requested < 0 ? cpu : std::min(requested, cpu);
}
} // namespace tetviz
