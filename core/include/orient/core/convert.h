// Converter: the batch API. N samples from one spec to another in one call, a status per
// sample, no allocation per sample. The server's hot path.
//
//   ORIENT_ASSIGN_OR_RETURN(Converter c, Converter::Create(from, to));
//   std::vector<double> out(n * c.output_width());
//   std::vector<SampleStatus> status(n);
//   ORIENT_RETURN_IF_ERROR(c.ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(status)));
//
// Each sample goes: values in `from` → validated, unit rotation (quaternion) in from's frame
// → the frame change (frames.h) → values in `to`. Outputs follow docs/conventions.md §3
// (canonical quaternion sign, angle ranges, gimbal-lock flag). A bad sample (§4) gets its
// SampleStatus and NaN outputs; the samples around it are unaffected.
//
// A Converter is a cheap handle: copies share what never changes for its life (both specs,
// their canonical text and value names, the frame change, the kernels' layouts).
#ifndef ORIENT_CORE_CONVERT_H_
#define ORIENT_CORE_CONVERT_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "orient/core/frames.h"
#include "orient/core/output.h"
#include "orient/core/spec.h"

namespace orient {
namespace internal {
struct QuatTile;
}  // namespace internal

class Converter {
 public:
  // Errors (kInvalidArgument): a spec that fails ValidateSpec; a frame on one side only.
  static absl::StatusOr<Converter> Create(const Spec& from, const Spec& to);
  static absl::StatusOr<Converter> Create(absl::string_view from, absl::string_view to);

  const Spec& from() const;
  const Spec& to() const;
  // The canonical text of each spec (FormatSpec).
  const std::string& from_text() const;
  const std::string& to_text() const;
  int input_width() const;   // values per input sample
  int output_width() const;  // values per output sample
  // The names of one sample's values, in order (ValueNames).
  const std::vector<std::string>& input_value_names() const;
  const std::vector<std::string>& output_value_names() const;
  // True if each output carries a gimbal-lock flag (HasGimbalFlags of `to`'s orientation).
  bool has_gimbal_flags() const;
  // True if the specs are records with items (or without an orientation): each sample's items
  // change frame with it (docs/conventions.md §8).
  bool is_record() const;
  // True if `to` holds a derived item (docs/conventions.md §9): only a StreamConverter can
  // compute it; Convert, ConvertBatch and ConvertOne refuse such a converter
  // (kInvalidArgument).
  bool has_derived() const;
  // Values per input sample after its orientation (0 for an orientation alone).
  int input_item_width() const;
  // Values of the orientation in an output sample (0 for a record without one).
  int output_orientation_width() const;

  // Checks the shape of a batch: `value_count` values of whole samples and either no
  // timestamps or one per sample. Returns the sample count. Errors (kInvalidArgument) start
  // with the argument they are about, so a caller can prefix its own path:
  // "values: 5 values are not a whole number of samples of 4 (spec 'quat', values w x y z)",
  // "timestamps_ns: 3 timestamps for 2 samples; give none or one per sample".
  absl::StatusOr<size_t> CheckBatch(size_t value_count, size_t timestamp_count) const;

  // Converts one batch: `values` holds N samples of input_width(); `timestamps_ns` is empty
  // or holds N, copied to the outputs. The outputs go into `sink` (N of them, with gimbal
  // flags when has_gimbal_flags()); `report` gets a status per sample and the batch's counts
  // (no gaps: a batch alone has no timestamp order). Errors: those of CheckBatch, before any
  // sample is touched.
  absl::Status Convert(absl::Span<const double> values, absl::Span<const int64_t> timestamps_ns,
                       OutputSink* sink, BatchReport* report) const;

  // Converts in.size() / input_width() samples into `out` and `status`. Errors
  // (kInvalidArgument), before any sample is touched: those of CheckBatch; out or status of
  // the wrong size. Otherwise OK, with one SampleStatus per sample.
  absl::Status ConvertBatch(absl::Span<const double> in, absl::Span<double> out,
                            absl::Span<SampleStatus> status) const;

  // The two halves of ConvertBatch, for stream processing that works between them
  // (resampling, continuity). ToQuaternions writes, per sample, the unit quaternion
  // (w x y z, 4 values, sign as computed) of the rotation in `to`'s frame, before `to`'s
  // `passive`; FromQuaternions writes those in `to`. Same size rules as ConvertBatch (q holds
  // 4 values per sample). A bad sample's quaternion is NaN; FromQuaternions leaves the
  // error of a sample whose status is not ok and writes NaN for it. ToQuaternions of a
  // record checks its items too; FromQuaternions refuses a record (kFailedPrecondition), whose
  // items need their own values.
  absl::Status ToQuaternions(absl::Span<const double> in, absl::Span<double> q,
                             absl::Span<SampleStatus> status) const;
  absl::Status FromQuaternions(absl::Span<const double> q, absl::Span<double> out,
                               absl::Span<SampleStatus> status) const;

  struct Sample {
    std::vector<double> values;
    bool gimbal_lock = false;
  };
  // Converts one sample; a bad sample's error is returned as a status (see SampleToStatus).
  absl::StatusOr<Sample> ConvertOne(absl::Span<const double> in) const;

  // The message for a rejected sample, naming the spec, its value order, and what was wrong:
  // "quaternion norm 3e-12 is below 1e-9 (spec quat, values w x y z)". OK for a good sample.
  absl::Status SampleToStatus(const SampleStatus& s) const;

 private:
  friend class StreamConverter;  // converts batches whose shape it has checked itself
  struct Impl;
  explicit Converter(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

  // ConvertBatch, ToQuaternions and FromQuaternions for `n` samples of a checked shape.
  void ConvertChecked(const double* in, size_t n, double* out, SampleStatus* status) const;
  void ToQuaternionsChecked(const double* in, size_t n, double* q, SampleStatus* status) const;
  void FromQuaternionsChecked(const double* q, size_t n, double* out, SampleStatus* status) const;
  template <typename Sink>
  void DecodeTiles(const double* in, size_t n, SampleStatus* status, bool unit, Sink sink) const;
  // The record path (docs/conventions.md §8): the orientation gathered out of each record and
  // converted by the tile kernels, then the items by each sample's rotation.
  template <typename Sink>
  void DecodeRecordTiles(const double* in, size_t n, SampleStatus* status, Sink sink) const;
  void EncodeRecordTile(const internal::QuatTile& tile, int m, const double* items, size_t stride,
                        double* out, SampleStatus* st) const;
  void ConvertRecordChecked(const double* in, size_t n, double* out, SampleStatus* status) const;
  // FromQuaternions for records: `items` holds each sample's input values after its
  // orientation (input_item_width() of them, `stride` apart).
  void FromRecordsChecked(const double* q, const double* items, size_t stride, size_t n,
                          double* out, SampleStatus* status) const;
  absl::Status RefuseDerived() const;
  // Writes the derived items of one output record `out` from the body rate `omega` (to's body
  // axes, rad/s) and the sample's quaternion q (w x y z, to's frame, active).
  void WriteDerivedChecked(const double* omega, const double* q, double* out) const;

  std::shared_ptr<const Impl> impl_;
};

}  // namespace orient

#endif  // ORIENT_CORE_CONVERT_H_
