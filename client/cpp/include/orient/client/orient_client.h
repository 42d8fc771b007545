// OrientClient: a small C++ client of orient.v1.OrientService and of the server's health
// service. Every call returns absl::Status / absl::StatusOr and runs under a deadline.
//
//   ORIENT_ASSIGN_OR_RETURN(OrientClient client, OrientClient::Create("127.0.0.1:50051"));
//   ORIENT_ASSIGN_OR_RETURN(v1::ConvertResponse r,
//                           client.Convert("quat@ned", "ypr:deg@ros", {1, 0, 0, 0}));
//   // r.result().values() == {90, 0, 0}
//   ORIENT_ASSIGN_OR_RETURN(v1::DetectResponse d, client.Detect(v1::DetectOptions(), log));
//   // d.verdict() == v1::DETECT_VERDICT_CONFIDENT, d.candidates(0).spec() == "quat"
//
// Errors are the server's gRPC status, code for code (status.h): kInvalidArgument for a bad
// spec or a malformed batch, kUnavailable when no server answers, kDeadlineExceeded when the
// call's deadline passed. Bad samples are not call errors: they come back as SampleErrors
// inside the result. The client never converts anything itself.
//
// Thread safety: an OrientClient is cheap to copy (it shares one channel) and may be used from
// several threads at once.
#ifndef ORIENT_CLIENT_CPP_ORIENT_CLIENT_H_
#define ORIENT_CLIENT_CPP_ORIENT_CLIENT_H_

#include <grpcpp/channel.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "absl/types/span.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "orient/client/convert_stream.h"
#include "orient/client/detect.h"
#include "orient/v1/orient_service.grpc.pb.h"

namespace orient::client {

// TLS for the channel: PEM contents, not paths (the CLI reads the files).
struct TlsOptions {
  // The CA certificate(s) that the server's certificate must chain to; empty: gRPC's default
  // roots (GRPC_DEFAULT_SSL_ROOTS_FILE_PATH, else its bundled set).
  std::string root_certs_pem;
  // The client's certificate chain and private key, for servers that require mutual TLS; both
  // or neither.
  std::string cert_chain_pem;
  std::string private_key_pem;
  // The name checked against the server certificate instead of the target's host (e.g. the
  // certificate's DNS name when the target is an IP address); empty: the target's host.
  std::string server_name;
};

struct ClientOptions {
  // The deadline of each unary call (Convert, Describe, Health), from the moment it starts.
  absl::Duration timeout = absl::Seconds(10);
  // The deadline of a whole ConvertStream or Detect call, from the moment it opens; infinite
  // by default, as a stream may follow a live source for hours.
  absl::Duration stream_timeout = absl::InfiniteDuration();
  // The largest message sent or received, in bytes (orientd's default is 16 MiB).
  int64_t max_message_bytes = 16 << 20;
  // Set: the channel is TLS (a plaintext server then fails every call with kUnavailable).
  std::optional<TlsOptions> tls;
  // Non-empty: every call carries "authorization: Bearer TOKEN" (orientd --auth_token_file).
  // Over plaintext the token is readable on the way: use TLS off loopback.
  std::string token;
  // gRPC's load-balancing policy over the addresses the target resolves to (kLbPolicies):
  // "pick_first", gRPC's default, sends every call to one server; "round_robin" keeps a
  // connection to each and sends each call, and each new stream, to the next ready one that
  // reports SERVING (gRPC health of orient.v1.OrientService, watched by the channel). A stream
  // stays on the server it started on.
  std::string lb = "pick_first";
};

// The policies ClientOptions::lb accepts.
inline constexpr absl::string_view kLbPolicies[] = {"pick_first", "round_robin"};

// The channel's service config for `lb`: {"loadBalancingConfig":[{"round_robin":{}}], ...},
// with a healthCheckConfig for round_robin. Errors: kInvalidArgument naming the policies.
absl::StatusOr<std::string> LbServiceConfig(absl::string_view lb);

class OrientClient {
 public:
  // Returns a client for `target` ("127.0.0.1:50051", "dns:///host:50051", "unix:/path", or
  // several servers, "ipv4:10.0.0.1:50051,10.0.0.2:50051"), balanced by options.lb, over TLS
  // when options.tls is set, else plaintext. Does not connect yet: a server that is down, or a
  // TLS handshake that fails (untrusted server certificate, a client certificate refused),
  // shows as kUnavailable on the first call. Errors: kInvalidArgument for an empty target, an
  // unknown lb, a client certificate without its key or the reverse, or a token that cannot
  // be a header value.
  static absl::StatusOr<OrientClient> Create(absl::string_view target,
                                             const ClientOptions& options = {});

  // Returns a client on an existing channel (tests, custom credentials).
  static OrientClient FromChannel(std::shared_ptr<grpc::Channel> channel,
                                  const ClientOptions& options = {});

  const ClientOptions& options() const { return options_; }

  // Converts one batch: the request as given (specs, values, timestamps, source_id).
  absl::StatusOr<v1::ConvertResponse> Convert(const v1::ConvertRequest& request) const;

  // Converts `values` (N samples of `from`, packed) to `to`, both given as text specs.
  absl::StatusOr<v1::ConvertResponse> Convert(absl::string_view from, absl::string_view to,
                                              absl::Span<const double> values) const;

  // Returns what the server supports: representations, sequences, options, frames, limits.
  absl::StatusOr<v1::DescribeResponse> Describe() const;

  // Returns the serving status of `service` ("" for the whole server, or
  // "orient.v1.OrientService") from grpc.health.v1.Health/Check. Errors: kNotFound when the
  // server does not know the service; kUnavailable when it does not answer.
  absl::StatusOr<grpc::health::v1::HealthCheckResponse::ServingStatus> Health(
      absl::string_view service = "") const;

  // Opens a ConvertStream under options().stream_timeout. See convert_stream.h.
  std::unique_ptr<ConvertStream> OpenStream() const;

  // Finds which convention `log`'s orientations are in (docs/conventions.md §10): one Detect
  // call under options().stream_timeout, the log sent as DetectRequestSplitter cuts it (at
  // most `batch_size` samples a request, fewer if that would not fit well within
  // max_message_bytes), then the server's one answer. A verdict of no_fit or insufficient is
  // an answer, not an error. Errors: kInvalidArgument for a log whose shapes do not match
  // (detect.h) and the server's (bad options, timestamps that decrease);
  // kResourceExhausted past the server's max_detect_samples; kUnavailable, kDeadlineExceeded;
  // kDataLoss if the server ended the call OK before the whole log was sent.
  absl::StatusOr<v1::DetectResponse> Detect(const v1::DetectOptions& options, const DetectLog& log,
                                            int batch_size = 8192) const;

 private:
  OrientClient(std::shared_ptr<grpc::Channel> channel, const ClientOptions& options);

  // Sets the call's deadline `timeout` from now (none when infinite) and its token.
  void Prepare(grpc::ClientContext* context, absl::Duration timeout) const;

  std::shared_ptr<grpc::Channel> channel_;
  std::shared_ptr<v1::OrientService::Stub> stub_;
  std::shared_ptr<grpc::health::v1::Health::Stub> health_;
  ClientOptions options_;
};

// The name of a serving status: "SERVING", "NOT_SERVING", "UNKNOWN", "SERVICE_UNKNOWN".
absl::string_view ServingStatusName(grpc::health::v1::HealthCheckResponse::ServingStatus s);

}  // namespace orient::client

#endif  // ORIENT_CLIENT_CPP_ORIENT_CLIENT_H_
