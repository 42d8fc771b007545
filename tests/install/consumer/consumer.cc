// A program of someone else's, built against an installed Orient (tests/install): it converts
// a sample in process with Orient::core, then asks a running orientd for the same conversion
// with Orient::client and checks its health.
//
//   orient_consumer 127.0.0.1:50051
//   core 90,0,0
//   client 90,0,0
//   health SERVING
#include <cmath>
#include <cstdio>
#include <vector>

#include "absl/types/span.h"
#include "orient/client/orient_client.h"
#include "orient/core/orient.h"

namespace {

bool IsYaw90(absl::Span<const double> ypr) {
  return ypr.size() == 3 && std::abs(ypr[0] - 90) < 1e-9 && std::abs(ypr[1]) < 1e-9 &&
         std::abs(ypr[2]) < 1e-9;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: orient_consumer HOST:PORT\n");
    return 2;
  }
  const std::vector<double> level_facing_north = {1, 0, 0, 0};  // quat@ned

  absl::StatusOr<orient::Converter> converter =
      orient::Converter::Create("quat@ned", "ypr:deg@ros");
  if (!converter.ok()) {
    std::fprintf(stderr, "core: %s\n", converter.status().ToString().c_str());
    return 1;
  }
  std::vector<double> out(converter->output_width());
  std::vector<orient::SampleStatus> status(1);
  absl::Status converted =
      converter->ConvertBatch(level_facing_north, absl::MakeSpan(out), absl::MakeSpan(status));
  if (!converted.ok() || !status[0].ok() || !IsYaw90(out)) {
    std::fprintf(stderr, "core: wrong conversion: %s\n", converted.ToString().c_str());
    return 1;
  }
  std::printf("core %g,%g,%g\n", out[0], out[1], out[2]);

  absl::StatusOr<orient::client::OrientClient> client =
      orient::client::OrientClient::Create(argv[1]);
  if (!client.ok()) {
    std::fprintf(stderr, "client: %s\n", client.status().ToString().c_str());
    return 1;
  }
  absl::StatusOr<orient::v1::ConvertResponse> response =
      client->Convert("quat@ned", "ypr:deg@ros", level_facing_north);
  if (!response.ok()) {
    std::fprintf(stderr, "client: %s\n", response.status().ToString().c_str());
    return 1;
  }
  const auto& values = response->result().values();
  if (!IsYaw90(absl::MakeConstSpan(values.data(), values.size()))) {
    std::fprintf(stderr, "client: wrong answer: %s\n", response->ShortDebugString().c_str());
    return 1;
  }
  std::printf("client %g,%g,%g\n", values[0], values[1], values[2]);

  auto health = client->Health();
  if (!health.ok()) {
    std::fprintf(stderr, "health: %s\n", health.status().ToString().c_str());
    return 1;
  }
  std::printf("health %s\n", std::string(orient::client::ServingStatusName(*health)).c_str());
  return *health == grpc::health::v1::HealthCheckResponse::SERVING ? 0 : 1;
}
