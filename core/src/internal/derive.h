// What a stream derives from its own samples (docs/conventions.md §9): angular velocity from
// successive orientations, and the mean orientation of a window.
//
// Quaternions are (w, x, y, z), unit, active (body-to-world), all in one frame; rates are body
// rates in that frame's body axes, rad/s; times are seconds relative to the sample estimated.
#ifndef ORIENT_CORE_INTERNAL_DERIVE_H_
#define ORIENT_CORE_INTERNAL_DERIVE_H_

namespace orient::internal {

// The rotation vector of a unit quaternion along the shorter arc (angle in [0, π]).
void LogMap(const double* q, double* r);

// The body rate at q_k from two other samples q_1 at t_1 and q_2 at t_2 (t_1 ≠ t_2, both ≠ 0,
// either side or the same side of 0): the derivative at 0 of the quadratic through (t_1, r_1),
// (0, 0), (t_2, r_2), r_i = log(q_k⁻¹ ⊗ q_i). Centred (t_1 < 0 < t_2) its error is
// −(t_1·t_2/6)·r‴(0), second order for uneven steps too.
void QuadraticRate(const double* qk, const double* q1, double t1, const double* q2, double t2,
                   double* omega);

// The first-order rate from one other sample: r_1 / t_1.
void LinearRate(const double* qk, const double* q1, double t1, double* omega);

// The chordal L2 mean of the quaternions whose sum of outer products is m (4×4, row-major,
// symmetric): the unit eigenvector of m's largest eigenvalue (Markley et al. 2007), w ≥ 0.
void ChordalMean(const double* m, double* q);

}  // namespace orient::internal

#endif  // ORIENT_CORE_INTERNAL_DERIVE_H_
