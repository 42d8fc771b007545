#include "orient/client/orient_client.h"

#include <grpcpp/client_context.h>
#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <grpcpp/support/channel_arguments.h>

#include <algorithm>
#include <limits>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "orient/client/status.h"

namespace orient::client {
namespace {

using ServingStatus = grpc::health::v1::HealthCheckResponse::ServingStatus;

// True if `token` can follow "Bearer " in a header value: printable ASCII, no spaces.
bool IsValidToken(absl::string_view token) {
  for (char c : token) {
    if (c <= 0x20 || c >= 0x7f) return false;
  }
  return !token.empty();
}

absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> Credentials(
    const ClientOptions& options, grpc::ChannelArguments* args) {
  if (!options.tls.has_value()) return grpc::InsecureChannelCredentials();
  const TlsOptions& tls = *options.tls;
  if (tls.cert_chain_pem.empty() != tls.private_key_pem.empty()) {
    return absl::InvalidArgumentError(
        "a client certificate needs its private key and the reverse (--tls_cert with "
        "--tls_key)");
  }
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs = tls.root_certs_pem;
  ssl.pem_cert_chain = tls.cert_chain_pem;
  ssl.pem_private_key = tls.private_key_pem;
  if (!tls.server_name.empty()) args->SetSslTargetNameOverride(tls.server_name);
  return grpc::SslCredentials(ssl);
}

int ClampToInt(int64_t v) {
  return static_cast<int>(std::min<int64_t>(v, std::numeric_limits<int>::max()));
}

}  // namespace

OrientClient::OrientClient(std::shared_ptr<grpc::Channel> channel, const ClientOptions& options)
    : channel_(std::move(channel)),
      stub_(v1::OrientService::NewStub(channel_)),
      health_(grpc::health::v1::Health::NewStub(channel_)),
      options_(options) {}

absl::StatusOr<std::string> LbServiceConfig(absl::string_view lb) {
  if (lb == "pick_first") return std::string(R"({"loadBalancingConfig":[{"pick_first":{}}]})");
  if (lb == "round_robin") {
    // Health checks too: a server shutting down turns NOT_SERVING first, and round_robin
    // stops picking it before it refuses calls (orientd --shutdown_delay).
    return std::string(R"({"loadBalancingConfig":[{"round_robin":{}}],)"
                       R"("healthCheckConfig":{"serviceName":"orient.v1.OrientService"}})");
  }
  return absl::InvalidArgumentError(absl::StrCat("load-balancing policy '", lb, "' is not one of ",
                                                 absl::StrJoin(kLbPolicies, ", ")));
}

absl::StatusOr<OrientClient> OrientClient::Create(absl::string_view target,
                                                  const ClientOptions& options) {
  if (target.empty()) {
    return absl::InvalidArgumentError("server address is empty: expected HOST:PORT");
  }
  if (!options.token.empty() && !IsValidToken(options.token)) {
    return absl::InvalidArgumentError(
        "the token must be printable ASCII without spaces or line breaks");
  }
  absl::StatusOr<std::string> service_config = LbServiceConfig(options.lb);
  if (!service_config.ok()) return service_config.status();
  grpc::ChannelArguments args;
  args.SetServiceConfigJSON(*service_config);
  args.SetMaxReceiveMessageSize(ClampToInt(options.max_message_bytes));
  args.SetMaxSendMessageSize(ClampToInt(options.max_message_bytes));
  absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> credentials =
      Credentials(options, &args);
  if (!credentials.ok()) return credentials.status();
  auto channel = grpc::CreateCustomChannel(std::string(target), *credentials, args);
  return OrientClient(std::move(channel), options);
}

OrientClient OrientClient::FromChannel(std::shared_ptr<grpc::Channel> channel,
                                       const ClientOptions& options) {
  return OrientClient(std::move(channel), options);
}

void OrientClient::Prepare(grpc::ClientContext* context, absl::Duration timeout) const {
  if (timeout != absl::InfiniteDuration()) {
    context->set_deadline(absl::ToChronoTime(absl::Now() + timeout));
  }
  // Per call rather than as call credentials, which gRPC sends only over TLS: a token over
  // plaintext loopback is a supported set-up.
  if (!options_.token.empty()) context->AddMetadata("authorization", "Bearer " + options_.token);
}

absl::StatusOr<v1::ConvertResponse> OrientClient::Convert(const v1::ConvertRequest& request) const {
  grpc::ClientContext context;
  Prepare(&context, options_.timeout);
  v1::ConvertResponse response;
  absl::Status status = FromGrpcStatus(stub_->Convert(&context, request, &response));
  if (!status.ok()) return status;
  return response;
}

absl::StatusOr<v1::ConvertResponse> OrientClient::Convert(absl::string_view from,
                                                          absl::string_view to,
                                                          absl::Span<const double> values) const {
  v1::ConvertRequest request;
  request.mutable_from()->set_text(std::string(from));
  request.mutable_to()->set_text(std::string(to));
  request.mutable_batch()->mutable_values()->Assign(values.begin(), values.end());
  return Convert(request);
}

absl::StatusOr<v1::DescribeResponse> OrientClient::Describe() const {
  grpc::ClientContext context;
  Prepare(&context, options_.timeout);
  v1::DescribeResponse response;
  absl::Status status = FromGrpcStatus(stub_->Describe(&context, v1::DescribeRequest(), &response));
  if (!status.ok()) return status;
  return response;
}

absl::StatusOr<ServingStatus> OrientClient::Health(absl::string_view service) const {
  grpc::ClientContext context;
  Prepare(&context, options_.timeout);
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(std::string(service));
  grpc::health::v1::HealthCheckResponse response;
  absl::Status status = FromGrpcStatus(health_->Check(&context, request, &response));
  if (!status.ok()) return status;
  return response.status();
}

std::unique_ptr<ConvertStream> OrientClient::OpenStream() const {
  auto context = std::make_unique<grpc::ClientContext>();
  Prepare(context.get(), options_.stream_timeout);
  return ConvertStream::Open(stub_, std::move(context));
}

absl::string_view ServingStatusName(ServingStatus s) {
  switch (s) {
    case grpc::health::v1::HealthCheckResponse::SERVING:
      return "SERVING";
    case grpc::health::v1::HealthCheckResponse::NOT_SERVING:
      return "NOT_SERVING";
    case grpc::health::v1::HealthCheckResponse::SERVICE_UNKNOWN:
      return "SERVICE_UNKNOWN";
    default:
      return "UNKNOWN";
  }
}

}  // namespace orient::client
