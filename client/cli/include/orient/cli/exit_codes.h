// The `orient` CLI's exit codes, one meaning each.
#ifndef ORIENT_CLIENT_CPP_EXIT_CODES_H_
#define ORIENT_CLIENT_CPP_EXIT_CODES_H_

namespace orient::cli {

inline constexpr int kExitOk = 0;
// Some input rows were bad (each reported on stderr with its line number).
inline constexpr int kExitBadRows = 1;
// A usage error: an unknown subcommand or flag, a flag that does not apply, a bad spec (the
// server's message), an input or output file that cannot be opened.
inline constexpr int kExitUsage = 2;
// The server or the connection failed: unreachable, a deadline, a stream cut short, a lost
// or out-of-order response, or a server that is not SERVING (`orient health`).
inline constexpr int kExitFailure = 3;

}  // namespace orient::cli

#endif  // ORIENT_CLIENT_CPP_EXIT_CODES_H_
