// Describe: the catalog a client or UI discovers specs from, built once from the core library
// (representations, sequences, presets, value names, tolerances) and the server's limits.
//
//   v1::DescribeResponse d = BuildDescribeResponse(options);
//   d.presets(1).name() == "ned"; d.presets(1).world() == "NED"
#ifndef ORIENT_SERVER_DESCRIBE_H_
#define ORIENT_SERVER_DESCRIBE_H_

#include "orient/v1/describe.pb.h"
#include "orient/server/service_options.h"

namespace orient::server {

// Returns the full Describe answer. Which option applies to which representation is asked of
// the core parser itself (ParseSpec of "REPR:OPTION"), so the catalog cannot drift from it.
v1::DescribeResponse BuildDescribeResponse(const ServiceOptions& options);

}  // namespace orient::server

#endif  // ORIENT_SERVER_DESCRIBE_H_
