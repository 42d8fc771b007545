#include "tests/server/test_util.h"

#include <fstream>
#include <thread>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/types/span.h"

namespace orient::server_testing {

std::vector<double> RandomQuaternions(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> out;
  out.reserve(4 * n);
  for (int i = 0; i < n; ++i) {
    double q[4];
    double norm = 0;
    do {
      norm = 0;
      for (double& v : q) {
        v = normal(rng);
        norm += v * v;
      }
    } while (norm < 1e-6);
    norm = std::sqrt(norm);
    for (double v : q) out.push_back(v / norm);
  }
  return out;
}

v1::Spec TextSpec(absl::string_view text) {
  v1::Spec spec;
  spec.set_text(std::string(text));
  return spec;
}

Reference ConvertInProcess(absl::string_view from, absl::string_view to,
                           const std::vector<double>& values) {
  Reference ref;
  absl::StatusOr<Converter> c = Converter::Create(from, to);
  EXPECT_TRUE(c.ok()) << c.status();
  if (!c.ok()) return ref;
  const int n = static_cast<int>(values.size()) / c->input_width();
  ref.values.resize(static_cast<size_t>(n) * c->output_width());
  ref.status.resize(n);
  absl::Status s = c->ConvertBatch(values, absl::MakeSpan(ref.values), absl::MakeSpan(ref.status));
  EXPECT_TRUE(s.ok()) << s;
  return ref;
}

::testing::AssertionResult MatchesReference(const v1::BatchResult& result, const Reference& ref,
                                            int output_width, bool gimbal_flags,
                                            const std::string& label) {
  const int n = static_cast<int>(ref.status.size());
  if (static_cast<int>(result.sample_count()) != n) {
    return ::testing::AssertionFailure()
           << label << ": sample_count " << result.sample_count() << ", expected " << n;
  }
  if (result.values_size() != n * output_width) {
    return ::testing::AssertionFailure()
           << label << ": " << result.values_size() << " values, expected " << n * output_width;
  }
  for (int i = 0; i < n * output_width; ++i) {
    const double got = result.values(i);
    const double want = ref.values[i];
    const bool same = std::isnan(want) ? std::isnan(got) : std::abs(got - want) <= kValueTolerance;
    if (!same) {
      return ::testing::AssertionFailure()
             << label << ": sample " << i / output_width << " value " << i % output_width << " is "
             << got << ", reference " << want;
    }
  }
  if (gimbal_flags) {
    if (result.gimbal_lock_size() != n) {
      return ::testing::AssertionFailure()
             << label << ": " << result.gimbal_lock_size() << " gimbal flags for " << n;
    }
    for (int i = 0; i < n; ++i) {
      if (result.gimbal_lock(i) != ref.status[i].gimbal_lock) {
        return ::testing::AssertionFailure() << label << ": gimbal flag of sample " << i;
      }
    }
  } else if (result.gimbal_lock_size() != 0) {
    return ::testing::AssertionFailure() << label << ": gimbal flags for a non-Euler output";
  }
  int e = 0;
  for (int i = 0; i < n; ++i) {
    if (ref.status[i].ok()) continue;
    if (e >= result.errors_size() || static_cast<int>(result.errors(e).index()) != i) {
      return ::testing::AssertionFailure() << label << ": no error for rejected sample " << i;
    }
    if (result.errors(e).message().empty()) {
      return ::testing::AssertionFailure() << label << ": empty message for sample " << i;
    }
    ++e;
  }
  if (e != result.errors_size()) {
    return ::testing::AssertionFailure()
           << label << ": " << result.errors_size() << " errors, reference has " << e;
  }
  return ::testing::AssertionSuccess();
}

StreamRun RunStream(v1::OrientService::Stub* stub,
                    const std::vector<v1::ConvertStreamRequest>& requests, absl::Duration timeout) {
  StreamRun run;
  grpc::ClientContext context;
  SetDeadline(&context, timeout);
  std::unique_ptr<grpc::ClientReaderWriter<v1::ConvertStreamRequest, v1::ConvertStreamResponse>>
      stream = stub->ConvertStream(&context);
  std::thread reader([&] {
    v1::ConvertStreamResponse response;
    while (stream->Read(&response)) run.responses.push_back(response);
  });
  for (const v1::ConvertStreamRequest& request : requests) {
    if (!stream->Write(request)) break;  // the server ended the stream; Finish says why
  }
  stream->WritesDone();
  reader.join();
  run.status = stream->Finish();
  return run;
}

Csv ReadCsv(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  Csv csv;
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    csv.stamps.push_back(std::stoll(line.substr(0, line.find(','))));
    std::vector<double> row;
    for (absl::string_view f : absl::StrSplit(line, ',')) row.push_back(std::stod(std::string(f)));
    csv.rows.push_back(row);
  }
  return csv;
}

}  // namespace orient::server_testing
