// Describe: the catalog a client or UI discovers specs from, built once from the core's own
// tables (spec_catalog.h: representations, options; euler.h: sequences; frames.h: letters and
// presets; the tolerances) and the server's limits.
//
//   v1::DescribeResponse d = BuildDescribeResponse(options);
//   d.presets(1).name() == "ned"; d.presets(1).world() == "NED"
#ifndef ORIENT_SERVER_DESCRIBE_H_
#define ORIENT_SERVER_DESCRIBE_H_

#include "orient/server/service_options.h"
#include "orient/v1/describe.pb.h"

namespace orient::server {

// Returns the full Describe answer. Every line of it is read from the tables the core's
// parser reads, so it cannot drift from what the server accepts.
v1::DescribeResponse BuildDescribeResponse(const ServiceOptions& options);

}  // namespace orient::server

#endif  // ORIENT_SERVER_DESCRIBE_H_
