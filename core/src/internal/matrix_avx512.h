// A hand-vectorised quaternion → matrix encoder for AVX-512F: GCC 12 vectorises the formula
// but not the interleaved stores of nine values per sample (it falls back to 8-byte stores).
// Same operations, same order, same bits as QuatToMatrix (kernels.h) and EncodeMatrix
// (batch.cc); only the stores differ.
#ifndef ORIENT_CORE_INTERNAL_MATRIX_AVX512_H_
#define ORIENT_CORE_INTERNAL_MATRIX_AVX512_H_

#include "internal/batch.h"

namespace orient::internal {

// Whether this build has the kernel and this CPU can run it (checked once).
bool HaveMatrixAvx512();

// Writes R(q/|q|) of the n samples of t (x, y, z first multiplied by vsign) to out, 9 values
// per sample, row-major or column-major. Call only where HaveMatrixAvx512().
void EncodeMatrixAvx512(const QuatTile& t, int n, double vsign, bool colmajor, double* out);

}  // namespace orient::internal

#endif  // ORIENT_CORE_INTERNAL_MATRIX_AVX512_H_
