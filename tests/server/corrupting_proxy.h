// CorruptingProxy: a TCP proxy on 127.0.0.1 that corrupts one message on its way to the
// server, as a faulty network path or a buggy middlebox would.
//
//   CorruptingProxy proxy(server->address(), "CORRUPT-ME");
//   ASSERT_TRUE(proxy.Start().ok());
//   channel = grpc::CreateChannel(proxy.address(), …);   // requests whose source_id is
//                                                         // "CORRUPT-ME" reach the server broken
//
// It looks in the client-to-server bytes for the protobuf field `source_id = 5` holding
// `marker` (tag 0x2a, length, bytes; gRPC sends messages uncompressed, inside HTTP/2 DATA
// frames) and changes the tag's wire type to 7, which no protobuf parser accepts. Lengths do
// not change, so HTTP/2 and gRPC framing stay valid and only that message fails to parse.
#ifndef ORIENT_TESTS_SERVER_CORRUPTING_PROXY_H_
#define ORIENT_TESTS_SERVER_CORRUPTING_PROXY_H_

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"

namespace orient::server_testing {

class CorruptingProxy {
 public:
  // `upstream`: "127.0.0.1:PORT". `marker`: under 128 bytes.
  CorruptingProxy(std::string upstream, std::string marker);
  ~CorruptingProxy();  // stops accepting, closes every connection, joins

  CorruptingProxy(const CorruptingProxy&) = delete;
  CorruptingProxy& operator=(const CorruptingProxy&) = delete;

  // Listens on 127.0.0.1:0.
  absl::Status Start();
  // "127.0.0.1:PORT" once started.
  const std::string& address() const { return address_; }
  // How many messages were corrupted so far.
  int corrupted() const { return corrupted_.load(); }

 private:
  void AcceptLoop();
  void Relay(int client_fd);

  const std::string upstream_;
  std::string pattern_;  // tag, length, marker
  std::string address_;
  int listen_fd_ = -1;
  std::atomic<bool> stop_{false};
  std::atomic<int> corrupted_{0};
  std::thread acceptor_;
  absl::Mutex mu_;
  std::vector<std::thread> relays_ ABSL_GUARDED_BY(mu_);
};

}  // namespace orient::server_testing

#endif  // ORIENT_TESTS_SERVER_CORRUPTING_PROXY_H_
