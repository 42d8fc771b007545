// Status mapping: the one boundary where an absl::Status becomes a grpc::Status.
//
//   reactor->Finish(ToGrpcStatus(ConvertCall(*request, options, &cache, response, &counts)));
#ifndef ORIENT_SERVER_STATUS_MAPPING_H_
#define ORIENT_SERVER_STATUS_MAPPING_H_

#include <grpcpp/support/status.h>

#include "absl/status/status.h"

namespace orient::server {

// Returns the gRPC status with the same canonical code and message. The codes of Abseil and
// gRPC are both the canonical google.rpc.Code set, number for number.
grpc::Status ToGrpcStatus(const absl::Status& status);

}  // namespace orient::server

#endif  // ORIENT_SERVER_STATUS_MAPPING_H_
