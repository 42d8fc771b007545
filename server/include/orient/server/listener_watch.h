// ListenerWatch: notices when orientd's listening socket stops accepting, and exits so that a
// supervisor restarts the server.
//
//   ListenerWatch watch("127.0.0.1", port, absl::Seconds(5), /*failures=*/3);
//   watch.Start();
//   ...
//   watch.Stop();   // before Server::Shutdown, which closes the listener on purpose
//
// Why: Debian's gRPC 1.51.1 has CVE-2023-4785. When accept() fails with EMFILE ("too many
// open files") its TCP server stops accepting for good, while the process, its health status
// and its open calls carry on, so nothing outside notices. The watch probes the port from
// inside: every `interval` it connects to it over loopback and sends the HTTP/2 client
// preface and an empty SETTINGS frame; a live gRPC server accepts and answers (its SETTINGS,
// or a close from a TLS port). A refused connection, or no answer within the interval, is a
// failure; `failures` failures in a row and the process logs why and exits with
// kListenerDeadExitCode. A probe that cannot even make its socket (this process is out of
// descriptors itself) says nothing either way and is not counted.
#ifndef ORIENT_SERVER_LISTENER_WATCH_H_
#define ORIENT_SERVER_LISTENER_WATCH_H_

#include <string>
#include <thread>

#include "absl/synchronization/notification.h"
#include "absl/time/time.h"

namespace orient::server {

// orientd's exit status when its listener is dead (documented in docs/reliability.md).
inline constexpr int kListenerDeadExitCode = 3;

// The outcome of one probe.
enum class ProbeResult { kAlive, kNoAnswer, kRefused, kCannotProbe };

// Probes `host:port` once, waiting up to `timeout` for an answer (see above). `host` is a
// numeric IPv4 or IPv6 address; a wildcard (0.0.0.0, ::) is probed on loopback.
ProbeResult ProbeListener(const std::string& host, int port, absl::Duration timeout,
                          std::string* detail);

class ListenerWatch {
 public:
  ListenerWatch(std::string host, int port, absl::Duration interval, int failures);
  ~ListenerWatch();  // Stop()

  ListenerWatch(const ListenerWatch&) = delete;
  ListenerWatch& operator=(const ListenerWatch&) = delete;

  void Start();
  // Ends the watch thread; idempotent.
  void Stop();

 private:
  void Loop();

  const std::string host_;
  const int port_;
  const absl::Duration interval_;
  const int failures_;
  absl::Notification stop_;
  std::thread thread_;
};

}  // namespace orient::server

#endif  // ORIENT_SERVER_LISTENER_WATCH_H_
