#include "orient/client/convert_stream.h"

#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "orient/base/status_macros.h"
#include "orient/client/status.h"

namespace orient::client {

namespace {

// kDataLoss: the response to request `sequence` holds `got` of `what` where `want` were due.
absl::Status Lost(uint64_t sequence, absl::string_view what, uint64_t want, uint64_t got) {
  return absl::DataLossError(absl::StrCat("ConvertStream: the response to request ", sequence,
                                          " holds ", got, " ", what, " where ", want,
                                          " were expected"));
}

}  // namespace

bool DerivesItems(const v1::ConversionInfo& info) {
  absl::string_view to = info.to();
  to = to.substr(0, to.find('@'));  // the frame names no item
  const std::vector<absl::string_view> items = absl::StrSplit(to, '+');
  for (size_t i = 1; i < items.size(); ++i) {
    for (absl::string_view word : absl::StrSplit(items[i], ':')) {
      if (word == "derived") return true;
    }
  }
  return false;
}

ConvertStream::ConvertStream(std::shared_ptr<v1::OrientService::Stub> stub,
                             std::unique_ptr<grpc::ClientContext> context)
    : stub_(std::move(stub)), context_(std::move(context)) {
  call_ = stub_->ConvertStream(context_.get());
}

std::unique_ptr<ConvertStream> ConvertStream::Open(std::shared_ptr<v1::OrientService::Stub> stub,
                                                   std::unique_ptr<grpc::ClientContext> context) {
  return std::unique_ptr<ConvertStream>(new ConvertStream(std::move(stub), std::move(context)));
}

ConvertStream::~ConvertStream() {
  if (!ended_) {
    context_->TryCancel();
    v1::ConvertStreamResponse ignored;
    while (call_->Read(&ignored)) {
    }
    call_->Finish();
  }
}

absl::StatusOr<uint64_t> ConvertStream::Send(v1::ConvertStreamRequest request) {
  uint64_t sequence;
  {
    absl::MutexLock lock(&mu_);
    if (send_closed_) {
      return absl::FailedPreconditionError("ConvertStream::Send after CloseSend");
    }
    sequence = next_sequence_++;
    request.set_sequence(sequence);
    const bool sets_spec = request.has_from() || request.has_to();
    // The first request's options decide for the whole stream (later ones are rejected).
    if (sequence == 1) {
      resampling_ = request.options().resample_hz() > 0;
      mean_ = request.options().resample_method() == v1::RESAMPLE_METHOD_MEAN;
    }
    pending_.push_back(Pending{sequence, static_cast<uint64_t>(request.batch().values_size()),
                               request.batch().timestamps_ns_size(), sets_spec, resampling_});
  }
  // Recorded before the write, so that the response can never arrive first.
  if (!call_->Write(request)) {
    return absl::UnavailableError(
        absl::StrCat("ConvertStream: request ", sequence,
                     " could not be sent: the stream has ended (Read gives the reason)"));
  }
  return sequence;
}

void ConvertStream::CloseSend() {
  {
    absl::MutexLock lock(&mu_);
    if (send_closed_) return;
    send_closed_ = true;
  }
  call_->WritesDone();
}

void ConvertStream::Cancel() { context_->TryCancel(); }

uint64_t ConvertStream::sent() const {
  absl::MutexLock lock(&mu_);
  return next_sequence_ - 1;
}

uint64_t ConvertStream::answered() const {
  absl::MutexLock lock(&mu_);
  return answered_;
}

absl::Status ConvertStream::Check(const v1::ConvertStreamResponse& response) {
  if (end_of_stream_) {
    return absl::DataLossError(absl::StrCat("ConvertStream: a response with sequence ",
                                            response.sequence(),
                                            " arrived after the end-of-stream response"));
  }
  if (response.end_of_stream()) return CheckEnd(response);
  Pending expected;
  {
    absl::MutexLock lock(&mu_);
    if (pending_.empty()) {
      return absl::DataLossError(absl::StrCat(
          "ConvertStream: response with sequence ", response.sequence(),
          " arrived, but every request sent (", next_sequence_ - 1, ") was already answered"));
    }
    expected = pending_.front();
    if (response.sequence() != expected.sequence) {
      const bool later =
          response.sequence() > expected.sequence && response.sequence() < next_sequence_;
      return absl::DataLossError(absl::StrCat(
          "ConvertStream: request ", expected.sequence, " (", expected.values,
          " values) got no response: the next response ",
          later ? "answered request " : "carried the unknown sequence ", response.sequence()));
    }
    pending_.pop_front();
    ++answered_;
  }
  if (response.has_conversion()) {
    input_width_ = response.conversion().input_width();
    output_width_ = response.conversion().output_width();
    derives_ = DerivesItems(response.conversion());
  } else if (expected.sets_spec || input_width_ == 0) {
    return absl::InternalError(
        absl::StrCat("ConvertStream: the response to request ", expected.sequence,
                     " carries no ConversionInfo, although the request set the specs"));
  }
  if (input_width_ == 0 || output_width_ == 0) {
    return absl::InternalError(absl::StrCat("ConvertStream: the server reported a width of 0 (",
                                            input_width_, " in, ", output_width_, " out)"));
  }
  const v1::BatchResult& result = response.result();
  const uint64_t n = expected.values / input_width_;
  if (result.sample_count() != n) {
    return Lost(expected.sequence, "samples", n, result.sample_count());
  }
  // Resampling: any number of grid outputs, each with its timestamp. Derived: the outputs of
  // the samples before, each with its timestamp. Otherwise one per sample.
  uint64_t outputs = n;
  uint64_t timestamps = expected.timestamps;
  if (expected.resampling) {
    outputs = timestamps = result.output_count();
  } else if (derives_) {
    owed_ += n;
    outputs = timestamps = result.output_count();
    if (outputs > owed_) return Lost(expected.sequence, "outputs", owed_, outputs);
    owed_ -= outputs;
  } else if (result.output_count() != 0 && result.output_count() != n) {
    return Lost(expected.sequence, "outputs", n, result.output_count());
  }
  ORIENT_RETURN_IF_ERROR(CheckOutputs(result, expected.sequence, outputs, timestamps));
  for (const v1::SampleError& e : result.errors()) {
    if (e.index() >= n) {
      return absl::InternalError(absl::StrCat("ConvertStream: the response to request ",
                                              expected.sequence, " reports an error for sample ",
                                              e.index(), " of ", n));
    }
  }
  return absl::OkStatus();
}

absl::Status ConvertStream::CheckEnd(const v1::ConvertStreamResponse& response) {
  uint64_t last;
  bool resampling;
  {
    absl::MutexLock lock(&mu_);
    if (!pending_.empty()) {
      return absl::DataLossError(absl::StrCat("ConvertStream: request ", pending_.front().sequence,
                                              " got no response before the end-of-stream one"));
    }
    if (!send_closed_ || !(mean_ || derives_)) {
      return absl::InternalError(absl::StrCat(
          "ConvertStream: an end-of-stream response ",
          send_closed_ ? "in a stream that holds no output back" : "before CloseSend"));
    }
    last = next_sequence_ - 1;
    resampling = resampling_;
  }
  if (response.sequence() != last) {
    return absl::DataLossError(
        absl::StrCat("ConvertStream: the end-of-stream response carries "
                     "sequence ",
                     response.sequence(), ", not the last request's, ", last));
  }
  const v1::BatchResult& result = response.result();
  if (result.sample_count() != 0 || result.errors_size() != 0) {
    return absl::InternalError(
        "ConvertStream: the end-of-stream response reports input samples, of no request");
  }
  const uint64_t outputs = result.output_count();
  if (derives_ && !resampling) {
    if (outputs > owed_) return Lost(last, "outputs", owed_, outputs);
    owed_ -= outputs;
  }
  ORIENT_RETURN_IF_ERROR(CheckOutputs(result, last, outputs, outputs));
  end_of_stream_ = true;
  return absl::OkStatus();
}

absl::Status ConvertStream::CheckOutputs(const v1::BatchResult& result, uint64_t sequence,
                                         uint64_t outputs, uint64_t timestamps) const {
  if (static_cast<uint64_t>(result.values_size()) != outputs * output_width_) {
    return Lost(sequence, "values", outputs * output_width_, result.values_size());
  }
  if (result.gimbal_lock_size() != 0 &&
      static_cast<uint64_t>(result.gimbal_lock_size()) != outputs) {
    return Lost(sequence, "gimbal-lock flags", outputs, result.gimbal_lock_size());
  }
  if (static_cast<uint64_t>(result.timestamps_ns_size()) != timestamps) {
    return Lost(sequence, "timestamps", timestamps, result.timestamps_ns_size());
  }
  const uint64_t statuses = derives_ ? outputs : 0;
  if (static_cast<uint64_t>(result.derived_status_size()) != statuses) {
    return Lost(sequence, "derived statuses", statuses, result.derived_status_size());
  }
  return absl::OkStatus();
}

absl::Status ConvertStream::End(absl::Status status) {
  if (!status.ok()) {
    // Our own verdict: stop the call, then collect it.
    context_->TryCancel();
    v1::ConvertStreamResponse ignored;
    while (call_->Read(&ignored)) {
    }
    call_->Finish();
  }
  ended_ = true;
  final_status_ = status;
  return status;
}

absl::StatusOr<bool> ConvertStream::Read(v1::ConvertStreamResponse* response) {
  if (ended_) {
    if (final_status_.ok()) return false;
    return final_status_;
  }
  if (call_->Read(response)) {
    absl::Status checked = Check(*response);
    if (!checked.ok()) return End(std::move(checked));
    return true;
  }
  absl::Status status = FromGrpcStatus(call_->Finish());
  ended_ = true;
  if (!status.ok()) {
    final_status_ = status;
    return status;
  }
  absl::MutexLock lock(&mu_);
  if (!pending_.empty()) {
    uint64_t values = 0;
    for (const Pending& p : pending_) values += p.values;
    final_status_ = absl::DataLossError(
        absl::StrCat("ConvertStream: the stream ended OK after ", answered_, " of ",
                     next_sequence_ - 1, " responses: requests ", pending_.front().sequence, " to ",
                     pending_.back().sequence, " (", values, " values) were never answered"));
    return final_status_;
  }
  if (owed_ > 0) {
    final_status_ = absl::DataLossError(
        absl::StrCat("ConvertStream: the stream ended OK owing the outputs of its last ", owed_,
                     " samples (derived items come one sample behind; the end-of-stream response ",
                     end_of_stream_ ? "held too few" : "never came", ")"));
    return final_status_;
  }
  final_status_ = absl::OkStatus();
  return false;
}

}  // namespace orient::client
