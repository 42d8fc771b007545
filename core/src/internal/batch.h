// The batch kernels: tiles of samples held as structure-of-arrays quaternions.
//
// A batch goes tile by tile: Decode (values → unit quaternions, validated), ChangeFrame,
// Encode (quaternions → values). The common representations (quat, euler/ypr/rpy, matrix)
// have branch-free loops the compiler vectorises, built for AVX-512, AVX2 and the x86-64
// baseline and chosen at run time (GCC target_clones); the others, and every lane the fast
// path cannot take (a bad sample, an angle beyond kSinCosMaxArgument, a matrix to
// orthonormalize), go through the scalar reference of codec.h, so results and statuses are
// the scalar path's up to the rounding of simd_math.h (a few 1e-16).
//
// Conventions as codec.h: quaternions (w, x, y, z), active, in the frame named; Decode
// applies the `from` spec's `passive`, Encode the `to` spec's.
#ifndef ORIENT_CORE_INTERNAL_BATCH_H_
#define ORIENT_CORE_INTERNAL_BATCH_H_

#include "internal/codec.h"
#include "orient/core/convert.h"
#include "orient/core/frames.h"

namespace orient::internal {

inline constexpr int kTile = 128;

struct QuatTile {
  alignas(64) double w[kTile];
  alignas(64) double x[kTile];
  alignas(64) double y[kTile];
  alignas(64) double z[kTile];
  // How many samples DecodeTile rejected; -1, not known: EncodeTile reads the statuses.
  int bad = -1;
};

// Reads n ≤ kTile samples of L from in (n·L.width values). Sets st[i] for each; a bad
// sample's quaternion is the identity (so later stages stay finite). unit = false (for a
// scale-free encoder, codec.h EncodeIsScaleFree) lets a quaternion input keep its scale, as
// Decode does. Returns the number of bad samples, also left in t->bad.
int DecodeTile(const Layout& L, const double* in, int n, bool unit, QuatTile* t, SampleStatus* st);

// Turns n quaternions of the tile from one frame to another.
void ChangeFrameTile(const FrameChange::Exact& change, int n, QuatTile* t);

// Writes n samples of L to out (n·L.width values). A sample whose status is not ok gets NaN;
// Euler outputs set st[i].gimbal_lock.
void EncodeTile(const Layout& L, const QuatTile& t, int n, double* out, SampleStatus* st);

// The name of the instruction set the kernels run with here ("avx512f", "avx2",
// "baseline"), for benchmarks and logs.
const char* KernelIsa();

}  // namespace orient::internal

#endif  // ORIENT_CORE_INTERNAL_BATCH_H_
