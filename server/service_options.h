// ServiceOptions: the server's limits, set from flags in main.cc and reported by Describe.
#ifndef ORIENT_SERVER_SERVICE_OPTIONS_H_
#define ORIENT_SERVER_SERVICE_OPTIONS_H_

#include <cstdint>

namespace orient::server {

struct ServiceOptions {
  // The most samples one request's batch may hold.
  int max_batch = 65536;
  // The largest message received or sent, in bytes (gRPC's own default is 4 MiB).
  int64_t max_message_bytes = 16 << 20;
};

}  // namespace orient::server

#endif  // ORIENT_SERVER_SERVICE_OPTIONS_H_
