#include "internal/nearest_rotation.h"

#include <cmath>
#include <utility>

namespace orient::internal {
namespace {

// Diagonalises the symmetric 4×4 matrix a in place by cyclic Jacobi rotations, accumulating
// the eigenvectors as the columns of v. Quadratic convergence: a handful of sweeps.
void JacobiEigen(double a[4][4], double v[4][4]) {
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) v[r][c] = r == c ? 1 : 0;
  }
  for (int sweep = 0; sweep < 50; ++sweep) {
    double off = 0, diag = 0;
    for (int r = 0; r < 4; ++r) {
      diag += a[r][r] * a[r][r];
      for (int c = r + 1; c < 4; ++c) off += a[r][c] * a[r][c];
    }
    if (off <= 1e-34 * diag || off == 0) return;
    for (int p = 0; p < 3; ++p) {
      for (int q = p + 1; q < 4; ++q) {
        if (a[p][q] == 0) continue;
        // The rotation (c, s) that zeroes a[p][q] (Golub & Van Loan, Algorithm 8.4.1).
        const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const double t = (theta >= 0 ? 1 : -1) / (std::fabs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 4; ++k) {  // columns p, q
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 4; ++k) {  // rows p, q
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 4; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
    }
  }
}

}  // namespace

bool NearestRotation(const double* m_in, Quat* q) {
  // The nearest rotation of c·M is that of M for any c > 0: scale by the largest element so
  // that neither K nor the Jacobi sweeps' squares overflow or underflow.
  double largest = 0;
  for (int i = 0; i < 9; ++i) largest = std::fmax(largest, std::fabs(m_in[i]));
  if (largest == 0) return false;
  double m[9];
  for (int i = 0; i < 9; ++i) m[i] = m_in[i] / largest;
  // K with qᵀKq = tr(R(q)ᵀ M), in the order (w, x, y, z).
  double k[4][4] = {
      {m[0] + m[4] + m[8], m[7] - m[5], m[2] - m[6], m[3] - m[1]},
      {m[7] - m[5], m[0] - m[4] - m[8], m[1] + m[3], m[2] + m[6]},
      {m[2] - m[6], m[1] + m[3], -m[0] + m[4] - m[8], m[5] + m[7]},
      {m[3] - m[1], m[2] + m[6], m[5] + m[7], -m[0] - m[4] + m[8]},
  };
  double scale = 0;
  for (auto& row : k) {
    for (double e : row) scale = std::fmax(scale, std::fabs(e));
  }
  if (scale == 0) return false;
  double v[4][4];
  JacobiEigen(k, v);
  int best = 0, second = -1;
  for (int i = 1; i < 4; ++i) {
    if (k[i][i] > k[best][best]) best = i;
  }
  for (int i = 0; i < 4; ++i) {
    if (i != best && (second < 0 || k[i][i] > k[second][second])) second = i;
  }
  if (k[best][best] - k[second][second] <= 1e-12 * scale) return false;
  Quat r{v[0][best], v[1][best], v[2][best], v[3][best]};
  *q = Canonical(Normalized(r, Norm4(r.w, r.x, r.y, r.z)));
  return true;
}

}  // namespace orient::internal
