// NotifySystemd: readiness and shutdown for a systemd unit of Type=notify
// (deploy/systemd/orientd.service), by the sd_notify protocol itself, without libsystemd: one
// datagram of newline-separated VAR=VALUE assignments to the unix socket that systemd names in
// $NOTIFY_SOCKET.
//
//   NotifySystemd("READY=1\nSTATUS=serving on 127.0.0.1:50051");  // once the server serves
//   NotifySystemd("STOPPING=1");                                   // on SIGTERM
//
// Not under systemd ($NOTIFY_SOCKET unset or empty) it does nothing and returns false.
#ifndef ORIENT_SERVER_SYSTEMD_NOTIFY_H_
#define ORIENT_SERVER_SYSTEMD_NOTIFY_H_

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace orient::server {

// Sends `state` to $NOTIFY_SOCKET: a path ("/run/systemd/notify") or an abstract socket
// ("@name"). Returns true once sent, false when there is no socket to send to. Errors:
// kInvalidArgument for a $NOTIFY_SOCKET that is not a unix socket address (too long, or not
// starting with '/' or '@'); kUnavailable, with errno's text, when the datagram cannot be sent.
absl::StatusOr<bool> NotifySystemd(absl::string_view state);

}  // namespace orient::server

#endif  // ORIENT_SERVER_SYSTEMD_NOTIFY_H_
