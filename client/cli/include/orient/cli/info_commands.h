// `orient describe` and `orient health`: what the server supports, and whether it serves.
//
//   int code = RunDescribe(client, /*json=*/false, std::cout, std::cerr);
//   int code = RunHealth(client, "orient.v1.OrientService", std::cout, std::cerr);
#ifndef ORIENT_CLIENT_CPP_INFO_COMMANDS_H_
#define ORIENT_CLIENT_CPP_INFO_COMMANDS_H_

#include <ostream>
#include <string>

#include "absl/strings/string_view.h"
#include "orient/client/orient_client.h"
#include "orient/v1/describe.pb.h"

namespace orient::cli {

// Formats a Describe answer for people: representations with their values in order, the
// Euler sequences, options, frame letters, presets with their triads, limits, tolerances.
std::string FormatDescribe(const v1::DescribeResponse& d);

// Prints the Describe answer (as FormatDescribe, or as JSON). Returns the exit code.
int RunDescribe(const client::OrientClient& client, bool json, std::ostream& out,
                std::ostream& err);

// Prints the serving status of `service` ("" = the whole server): exit code 0 for SERVING,
// kExitFailure for anything else or no answer.
int RunHealth(const client::OrientClient& client, absl::string_view service, std::ostream& out,
              std::ostream& err);

}  // namespace orient::cli

#endif  // ORIENT_CLIENT_CPP_INFO_COMMANDS_H_
