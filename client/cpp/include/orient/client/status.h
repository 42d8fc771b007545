// Status mapping on the client side: the one place where a grpc::Status becomes an
// absl::Status (the server's twin is orient/server/status_mapping.h).
//
//   absl::Status s = FromGrpcStatus(stub->Describe(&context, request, &response));
//   // s.code() == absl::StatusCode::kUnavailable when no server listens
#ifndef ORIENT_CLIENT_CPP_STATUS_H_
#define ORIENT_CLIENT_CPP_STATUS_H_

#include <grpcpp/support/status.h>

#include <string>

#include "absl/status/status.h"

namespace orient::client {

// Returns the absl::Status with the same canonical code and message. gRPC and Abseil both use
// the google.rpc.Code numbering, so the mapping is number for number; an out-of-range code
// (never sent by a conforming peer) becomes kUnknown with the number in the message.
absl::Status FromGrpcStatus(const grpc::Status& status);

// Formats a status as the CLI prints it: "INVALID_ARGUMENT: from: unknown option 'degs' …".
std::string StatusLine(const absl::Status& status);

}  // namespace orient::client

#endif  // ORIENT_CLIENT_CPP_STATUS_H_
