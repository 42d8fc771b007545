// Record items: the vectors, angular velocities and covariances of a sample that change frame
// with its orientation (docs/conventions.md §8).
//
// A RecordPlan is a pair of specs flattened once, item by item: its offsets in the input and
// output records, the axis change of its axes word as a signed permutation (det folded in for
// axial components), its unit factor, and whether it is re-expressed between body and world
// axes by the sample's rotation R. Conventions as codec.h: R is the active (body-to-world)
// rotation of the sample in `to`'s frame, whatever `passive` either spec holds.
#ifndef ORIENT_CORE_INTERNAL_RECORD_H_
#define ORIENT_CORE_INTERNAL_RECORD_H_

#include <vector>

#include "absl/status/statusor.h"
#include "orient/core/frames.h"
#include "orient/core/output.h"
#include "orient/core/spec.h"

namespace orient::internal {

enum class Reexpress : uint8_t { kNone, kToWorld, kToBody };

struct ItemPlan {
  ItemKind kind = ItemKind::kVector;
  int in_offset = 0;   // within the items of an input record (after its orientation)
  int out_offset = 0;  // within the items of an output record
  int dim = 3;         // 3, or 6 for cov6
  // The axis change: component r of the result is sign[r] · component perm[r] of the input.
  int perm[6] = {0, 1, 2, 3, 4, 5};
  double sign[6] = {1, 1, 1, 1, 1, 1};
  double scale = 1;  // the unit change: of the values (angvel), squared for its cov
  Reexpress reexpress = Reexpress::kNone;
  bool copy = false;  // identity map, scale 1, not re-expressed
};

// A derived item of `to` (docs/conventions.md §9): the stream computes the body rate in `to`'s
// body axes, rad/s, and writes it here, re-expressed and scaled.
struct DerivedPlan {
  int out_offset = 0;  // within the items of an output record
  ItemAxes axes = ItemAxes::kBody;
  double scale = 1;  // rad/s to its unit
};

struct RecordPlan {
  bool has_orientation = true;
  int in_orientation = 0;  // the orientation's values in and out (0 without one)
  int out_orientation = 0;
  int in_width = 0;  // whole records
  int out_width = 0;
  std::vector<ItemPlan> items;
  std::vector<DerivedPlan> derived;  // to's derived items, after the others
  bool needs_rotation = false;       // some item is re-expressed
  bool has_covariance = false;       // some item is a cov or cov6, checked sample by sample
};

struct QuatTile;

// True if a spec needs the record path: it has items, or no orientation.
inline bool IsRecord(const Spec& s) { return !s.has_orientation || !s.items.empty(); }

// Plans the items from `from` to `to` through `change` (null: the same frame). Errors
// (kInvalidArgument) name both specs: item lists that differ in orientation, kind or order;
// an item re-expressed in a record without an orientation.
absl::StatusOr<RecordPlan> MakeRecordPlan(const Spec& from, const Spec& to,
                                          const FrameChange* change);

// Checks one sample's items (`items`: its values after the orientation): finite, and each
// covariance symmetric and positive semi-definite within kCovarianceTolerance unless its first
// element is −1. False with *st set (value_index in the whole record) for a bad one.
bool CheckItems(const RecordPlan& p, const double* items, SampleStatus* st);

// Writes one good sample's items from `in` to `out` (each its record's values after the
// orientation); derived items get NaN, for the stream to fill (WriteDerived). `r`: R row-major when
// p.needs_rotation, else unused. Covariances come out exactly symmetric; one whose first element is
// −1 is copied and flagged in st->flags.
void ConvertItems(const RecordPlan& p, const double* in, const double* r, double* out,
                  SampleStatus* st);

// Writes the derived items of one output record (`out`: its values after the orientation) from
// the body rate `omega` (to's body axes, rad/s; NaN where not computable) and R.
void WriteDerived(const RecordPlan& p, const double* omega, const double* r, double* out);

// The tile forms the batch path takes: m ≤ kTile records `stride` values apart (`items` and
// `out` point at the first record's items). CheckItemsTile checks the good samples' items;
// ConvertItemsTile writes every sample's items, R from the tile's quaternions (unit, to's
// frame), without looking at statuses (a bad sample's outputs are overwritten after).
void CheckItemsTile(const RecordPlan& p, const double* items, size_t stride, int m,
                    SampleStatus* st);
void ConvertItemsTile(const RecordPlan& p, const double* in, size_t in_stride, const QuatTile& t,
                      int m, double* out, size_t out_stride, SampleStatus* st);

// Copies m groups of w values `from_stride` apart to `to_stride` apart (a tile's orientations
// out of and into its records); w = 3, 4 and 9 are unrolled.
void CopyGroups(int w, const double* from, size_t from_stride, int m, double* to, size_t to_stride);

// The smallest eigenvalue of a symmetric n×n matrix (n ≤ 6, row-major; its upper triangle is
// read), by cyclic Jacobi: for messages and tests.
double SmallestEigenvalue(const double* m, int n);

}  // namespace orient::internal

#endif  // ORIENT_CORE_INTERNAL_RECORD_H_
