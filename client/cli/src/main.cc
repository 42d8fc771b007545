// orient: the command-line client of orientd.
//
//   orient convert --from=quat@ned --to=rpy:deg@ros --time_column < attitude.csv
//   orient detect --orientation=attitude.csv --orientation_columns=q_w,q_x,q_y,q_z
//       --orientation_time_unit=us --imu=imu.csv --accel_columns=ax,ay,az --imu_time_unit=us
//   orient describe
//   orient health
//
// This file holds only the flags, the subcommand table, help and dispatch; each subcommand
// lives in its own file (convert_command.h, detect_command.h, info_commands.h).
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/reflection.h"
#include "absl/flags/usage.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "orient/base/flag_file.h"
#include "orient/base/status_macros.h"
#include "orient/base/token_file.h"
#include "orient/cli/convert_command.h"
#include "orient/cli/detect_command.h"
#include "orient/cli/exit_codes.h"
#include "orient/cli/info_commands.h"
#include "orient/cli/time_column.h"
#include "orient/client/orient_client.h"
#include "orient/client/status.h"

ABSL_FLAG(std::string, server, "127.0.0.1:50051",
          "orientd's address, HOST:PORT, or any gRPC target: dns:///HOST:PORT (every address "
          "the name resolves to), ipv4:IP:PORT,IP:PORT,...");
ABSL_FLAG(std::string, lb, "pick_first",
          "load balancing over the target's addresses: pick_first (one server) or round_robin "
          "(each call to the next server; one conversion is one stream, so it stays on one "
          "server)");
ABSL_FLAG(absl::Duration, timeout, absl::Seconds(10),
          "deadline of each unary call (describe, health), e.g. 500ms, 10s");
ABSL_FLAG(std::string, from, "", "the input spec, e.g. quat@ned, euler:ZYX:deg, quat:xyzw@unity");
ABSL_FLAG(std::string, to, "", "the output spec, e.g. rpy:deg@ros, matrix, rotvec");
ABSL_FLAG(std::string, input, "-", "the input CSV file; - for stdin");
ABSL_FLAG(std::string, output, "-", "the output CSV file; - for stdout");
ABSL_FLAG(bool, time_column, false,
          "every row starts with a time field: copied to the output untouched, or with "
          "--time_unit/--resample_hz/--max_gap sent as the timestamp (integer ns unless "
          "--time_unit says otherwise) and written back in the same unit");
ABSL_FLAG(std::string, time_unit, "",
          "with --time_column: the time's unit, s, ms, us or ns (exact decimals, e.g. "
          "1520530308.19 s); the time is then sent as the sample's timestamp (also with "
          "--resample_hz or --max_gap, in ns by default)");
ABSL_FLAG(bool, continuous, false,
          "continuity: quaternions keep the previous output's sign, Euler angles are unwrapped "
          "(no jumps of 360 at +-180) and held through gimbal lock");
ABSL_FLAG(double, resample_hz, 0,
          "resample at exactly F Hz onto the grid t_k = round(k*1e9/F) ns by slerp (needs "
          "--time_column); the output rows are the grid rows, each led by its time");
ABSL_FLAG(std::string, resample_method, "slerp",
          "how --resample_hz makes each grid row: slerp (interpolated between the two rows "
          "around it) or mean (the mean of the rows within half a period of it; needs "
          "--resample_hz)");
ABSL_FLAG(double, max_gap, 0,
          "a step between rows longer than SECONDS is reported as a gap and never resampled "
          "across (needs --time_column; 0: no limit)");
ABSL_FLAG(std::string, header, "auto",
          "auto: the first line is a header if it starts with '#' or holds no number; "
          "yes: it is one; no: every line is data. A header in gives a header out");
ABSL_FLAG(std::string, on_error, "fail",
          "fail: stop at the first bad row, after writing every row before it; skip: report "
          "each bad row, write the good ones, exit 1 at the end");
ABSL_FLAG(int, batch_size, 1024, "rows per request of the stream (1 to the server's limit)");
ABSL_FLAG(absl::Duration, stream_timeout, absl::InfiniteDuration(),
          "deadline of the whole conversion stream (convert) or Detect call (detect); inf for "
          "none");
ABSL_FLAG(std::string, source_id, "", "an id of the data's source, sent with the stream");
ABSL_FLAG(std::string, progress, "auto",
          "a progress line on stderr for long inputs: auto (when stderr is a terminal), "
          "always, never");
ABSL_FLAG(bool, json, false, "print the answer as JSON instead of text");
ABSL_FLAG(std::string, tls_ca, "",
          "PEM CA certificate(s) the server's certificate must chain to: connect over TLS");
ABSL_FLAG(std::string, tls_cert, "",
          "PEM client certificate, for a server with mutual TLS (with --tls_key; implies TLS)");
ABSL_FLAG(std::string, tls_key, "", "PEM private key of --tls_cert");
ABSL_FLAG(std::string, tls_server_name, "",
          "the name to check the server's certificate against, instead of --server's host");
ABSL_FLAG(std::string, token_file, "",
          "a file holding the bearer token to send (one line; '#' comments ignored), for a "
          "server with --auth_token_file");
ABSL_FLAG(std::string, orientation, "", "the CSV log of orientations (may be the --imu file)");
ABSL_FLAG(std::string, orientation_columns, "",
          "the orientation's value columns in order, by header name or 0-based index, "
          "e.g. q_w,q_x,q_y,q_z or 4,5,6,7 (a name matches its header field, or the field "
          "without a leading # and a trailing [unit])");
ABSL_FLAG(std::string, orientation_time, "0",
          "the orientation file's time column, by header name or 0-based index");
ABSL_FLAG(std::string, orientation_time_unit, "ns",
          "the unit of --orientation_time, s, ms, us or ns (exact decimals)");
ABSL_FLAG(std::string, imu, "",
          "the CSV log of the IMU (may be the --orientation file: a row whose columns of "
          "one kind are all empty holds no sample of that kind)");
ABSL_FLAG(std::string, accel_columns, "",
          "the accelerometer's x, y, z columns (header names or 0-based indices): "
          "specific force in the IMU's axes, +g up at rest");
ABSL_FLAG(std::string, gyro_columns, "",
          "the gyroscope's x, y, z columns, if any (header names or 0-based indices); "
          "its rates must then match those derived from the orientations");
ABSL_FLAG(std::string, imu_time, "0",
          "the IMU file's time column, by header name or 0-based index (on the same "
          "clock as the orientations')");
ABSL_FLAG(std::string, imu_time_unit, "ns", "the unit of --imu_time, s, ms, us or ns");
ABSL_FLAG(std::string, accel_unit, "m_s2", "the accelerometer's unit, m_s2 or g");
ABSL_FLAG(std::string, accel_sign, "1",
          "1, or -1 for an accelerometer that reports +g down at rest (some phone APIs); "
          "the data cannot tell, and a wrong sign reads as the opposite up axis");
ABSL_FLAG(std::string, gyro_unit, "rad", "the gyroscope's unit, rad (per s) or deg");
ABSL_FLAG(std::string, repr, "auto",
          "the orientation's representation as far as you know it (quat, euler, ypr, "
          "rpy, matrix, axisangle, rotvec, mrp), or auto: every one with as many values as "
          "--orientation_columns names");
ABSL_FLAG(absl::Duration, pair_tolerance, absl::ZeroDuration(),
          "an IMU sample pairs with the orientation sample nearest in time if within "
          "this, e.g. 5ms; 0: the server's default (10ms)");
ABSL_FLAG(std::string, service, "",
          "the service to check: empty for the whole server, or orient.v1.OrientService");

namespace orient::cli {
namespace {

struct Subcommand {
  absl::string_view name;
  absl::string_view summary;
  absl::string_view usage;
  std::vector<absl::string_view> flags;
  absl::string_view examples;
};

// The connection's security flags, which every subcommand takes.
#define TLS_AND_TOKEN_FLAGS "tls_ca", "tls_cert", "tls_key", "tls_server_name", "token_file"

const std::vector<Subcommand>& Subcommands() {
  static const auto* const kSubcommands = new std::vector<Subcommand>{
      {"convert",
       "convert CSV rows of orientations from one spec to another",
       "orient convert --from=SPEC --to=SPEC [--input=FILE] [--output=FILE] [flags]\n\n"
       "Reads one sample per row (the spec's values in order, comma-separated), streams the\n"
       "rows through the server in batches, and writes the converted rows with 17 significant\n"
       "digits. A header row is recognised and a matching one written. A bad row is reported\n"
       "on stderr as FILE:LINE: what was wrong. Exit codes: 0 all rows converted; 1 some rows\n"
       "were bad; 2 a usage error or a bad spec; 3 the server or the connection failed (also\n"
       "when a batch sent did not come back).\n\n"
       "Streams: --continuous removes sign flips and 360-degree wraps; --resample_hz=F writes\n"
       "one row per grid time instead of one per input row (--resample_method=mean: each the\n"
       "mean of its window); --max_gap=SECONDS reports gaps. A derived item in --to\n"
       "(angvel:body:derived) is computed from the rows' times and orientations; its rows come\n"
       "one behind the input and the last at its end.\n"
       "Times (--time_column) must then increase; a row whose time does not is a bad row. The\n"
       "stream's summary (samples in/out, errors by kind, gimbal-locked, gaps) ends stderr.",
       {"server", "lb", "from", "to", "input", "output", "time_column", "time_unit", "continuous",
        "resample_hz", "resample_method", "max_gap", "header", "on_error", "batch_size",
        "stream_timeout", "source_id", "progress", TLS_AND_TOKEN_FLAGS},
       "  # PX4 attitude (NED/FRD, w x y z) to ROS roll/pitch/yaw in degrees:\n"
       "  orient convert --from=quat@ned --to=rpy:deg@ros --time_column < attitude.csv\n"
       "  # Unity quaternions (x y z w) to ROS quaternions, skipping bad rows:\n"
       "  orient convert --from=quat:xyzw@unity --to=quat:xyzw@ros --on_error=skip \\\n"
       "      --input=unity.csv --output=ros.csv\n"
       "  # PX4 attitude (microsecond times) at exactly 100 Hz, continuous yaw:\n"
       "  orient convert --from=quat@ned --to=ypr:deg@ros --time_column --time_unit=us \\\n"
       "      --resample_hz=100 --continuous --max_gap=0.5 < attitude.csv\n"
       "  # Mocap at 120 Hz averaged down to 5 Hz, and body rates derived from it in deg/s:\n"
       "  orient convert --from=quat --to=quat --time_column --resample_hz=5 \\\n"
       "      --resample_method=mean < mocap.csv\n"
       "  orient convert --from=quat --to='ypr:deg+angvel:body:derived:deg' --time_column \\\n"
       "      --time_unit=ns < mocap.csv\n"
       "  # One sample from the shell:\n"
       "  echo 90,0,0 | orient convert --from=ypr:deg --to=quat"},
      {"detect",
       "find which convention a log's orientations are in, from its accelerometer",
       "orient detect --orientation=FILE --orientation_columns=LIST\n"
       "    [--orientation_time=NAME|INDEX] [--orientation_time_unit=s|ms|us|ns]\n"
       "    --imu=FILE --accel_columns=LIST [--gyro_columns=LIST] [--imu_time=NAME|INDEX]\n"
       "    [--imu_time_unit=s|ms|us|ns] [--accel_unit=m_s2|g] [--accel_sign=1|-1]\n"
       "    [--gyro_unit=rad|deg] [--repr=quat|euler|matrix|...|auto]\n"
       "    [--pair_tolerance=DURATION] [--json] [flags]\n\n"
       "Tells which convention a log's orientations are in, from the log itself. A body at rest\n"
       "or in steady motion measures a specific force f pointing away from the ground, so under\n"
       "the right reading of the orientations R(sample)*f stays on one world axis, of length g,\n"
       "while under a wrong one it wanders with the attitude; a gyroscope must also match the\n"
       "rates derived from the orientations, in the body's axes. The server tries every\n"
       "reading the spec grammar can express (quaternion order, passive, the 24 Euler\n"
       "sequences, rad or deg, matrix order) and ranks them. The verdict comes first:\n"
       "confident; ambiguous (the log cannot tell the first readings apart); insufficient (too\n"
       "few pairs, too little attitude change, a saturated accelerometer); no_fit (no reading\n"
       "explains the data: wrong units, an IMU on another body, a gyroscope that disagrees).\n"
       "A spec printed has no frame: the data tell which world axis is up, never the heading\n"
       "(ENU from NWU), the world's handedness or the body's forward axis.\n\n"
       "Columns are header names or 0-based indices. Each file's time is its first column, in\n"
       "ns, unless --orientation_time/--imu_time and their units say otherwise; both on one\n"
       "clock. The two files may be one. The accelerometer must measure specific force, +g up\n"
       "at rest: an API that reports the opposite needs --accel_sign=-1, which the data cannot\n"
       "reveal (it would read as the opposite up axis).\n\n"
       "Exit codes: 0 an answer, whatever its verdict (a script must test the verdict: the\n"
       "first line, or \"verdict\" in --json); 1 a bad row (FILE:LINE: what was wrong); 2 a\n"
       "usage error (a flag, a column the file does not have, a --repr whose value count is not\n"
       "the number of columns, a file that cannot be opened); 3 the server or the connection\n"
       "failed.",
       {"server", "lb", "orientation", "orientation_columns", "orientation_time",
        "orientation_time_unit", "imu", "accel_columns", "gyro_columns", "imu_time",
        "imu_time_unit", "accel_unit", "accel_sign", "gyro_unit", "repr", "pair_tolerance", "json",
        "stream_timeout", TLS_AND_TOKEN_FLAGS},
       "  # PX4 attitude (quaternions) and IMU, microsecond times; NED, so up is -z:\n"
       "  orient detect --orientation=px4_x21_attitude.csv --orientation_columns=q_w,q_x,q_y,q_z "
       "\\\n"
       "      --orientation_time_unit=us --imu=px4_x21_sensor_combined.csv --imu_time_unit=us \\\n"
       "      --accel_columns=accel_x_m_s2,accel_y_m_s2,accel_z_m_s2 \\\n"
       "      --gyro_columns=gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s\n"
       "  # EuRoC ground truth and IMU (ns; names without their [unit]), as JSON:\n"
       "  orient detect --orientation=data.csv --orientation_columns=q_RS_w,q_RS_x,q_RS_y,q_RS_z "
       "\\\n"
       "      --imu=imu0.csv --accel_columns=a_RS_S_x,a_RS_S_y,a_RS_S_z \\\n"
       "      --gyro_columns=w_RS_S_x,w_RS_S_y,w_RS_S_z --json\n"
       "  # One file, columns by index, Euler angles of unknown sequence and unit, accel in g:\n"
       "  orient detect --orientation=log.csv --imu=log.csv --orientation_columns=1,2,3 \\\n"
       "      --repr=euler --accel_columns=4,5,6 --accel_unit=g"},
      {"describe",
       "list the representations, options, frames and limits the server supports",
       "orient describe [--json] [--server=ADDR]",
       {"server", "lb", "timeout", "json", TLS_AND_TOKEN_FLAGS},
       "  orient describe\n"
       "  orient describe --json --server=orient.internal:50051"},
      {"health",
       "check that the server is serving (exit 0 if SERVING)",
       "orient health [--service=NAME] [--server=ADDR]",
       {"server", "lb", "timeout", "service", TLS_AND_TOKEN_FLAGS},
       "  orient health\n"
       "  orient health --service=orient.v1.OrientService --timeout=2s"},
  };
  return *kSubcommands;
}
#undef TLS_AND_TOKEN_FLAGS

const Subcommand* FindSubcommand(absl::string_view name) {
  for (const Subcommand& s : Subcommands()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::string MainUsage() {
  std::string s =
      "orient: convert 3-D orientations between representations and frames, through orientd.\n\n"
      "Usage: orient SUBCOMMAND [--flag=value]...\n\nSubcommands:\n";
  for (const Subcommand& c : Subcommands()) {
    absl::StrAppend(&s, "  ", c.name, std::string(10 - c.name.size(), ' '), c.summary, "\n");
  }
  absl::StrAppend(&s,
                  "\n`orient SUBCOMMAND --help` shows its flags and examples. Specs are "
                  "REPR[:OPTION]...[@FRAME];\n`orient describe` lists them all.\n");
  return s;
}

std::string SubcommandHelp(const Subcommand& c) {
  std::string s = absl::StrCat("Usage: ", c.usage, "\n\nFlags:\n");
  for (absl::string_view name : c.flags) {
    const absl::CommandLineFlag* flag = absl::FindCommandLineFlag(name);
    if (flag == nullptr) continue;
    absl::StrAppend(&s, "  --", name, "=", flag->DefaultValue(), "\n");
    std::string line;
    for (absl::string_view word : absl::StrSplit(flag->Help(), ' ', absl::SkipEmpty())) {
      if (!line.empty() && line.size() + 1 + word.size() > 84) {
        absl::StrAppend(&s, "      ", line, "\n");
        line.clear();
      }
      absl::StrAppend(&line, line.empty() ? "" : " ", word);
    }
    if (!line.empty()) absl::StrAppend(&s, "      ", line, "\n");
  }
  absl::StrAppend(&s, "\nExamples:\n", c.examples, "\n");
  return s;
}

// The name of the flag in an argument "--name=value", "--name", "--noname", or "".
std::string FlagName(absl::string_view arg) {
  if (!absl::StartsWith(arg, "-") || arg == "-" || arg == "--") return "";
  arg.remove_prefix(absl::StartsWith(arg, "--") ? 2 : 1);
  const size_t eq = arg.find('=');
  if (eq != absl::string_view::npos) arg = arg.substr(0, eq);
  return std::string(arg);
}

bool IsHelp(absl::string_view arg) {
  return arg == "--help" || arg == "-help" || arg == "-h" || arg == "--helpshort";
}

// Checks that every flag given applies to the subcommand. Abseil reports unknown flags.
bool CheckFlagsApply(const Subcommand& c, int argc, char** argv) {
  for (int i = 2; i < argc; ++i) {
    std::string name = FlagName(argv[i]);
    if (name.empty()) continue;
    const auto applies = [&](absl::string_view n) {
      return std::find(c.flags.begin(), c.flags.end(), n) != c.flags.end();
    };
    if (applies(name)) continue;
    if (absl::StartsWith(name, "no") && applies(absl::string_view(name).substr(2))) continue;
    if (absl::FindCommandLineFlag(name) == nullptr) continue;  // Abseil's own error follows
    std::cerr << "orient " << c.name << ": flag --" << name << " does not apply here (see `orient "
              << c.name << " --help`)\n";
    return false;
  }
  return true;
}

// The one token in --token_file: its only line that is neither blank nor a '#' comment.
absl::StatusOr<std::string> ReadToken(const std::string& path) {
  ORIENT_ASSIGN_OR_RETURN(std::vector<std::string> tokens, ReadTokenLines("token_file", path));
  if (tokens.size() != 1) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--token_file=", path, ": holds ", tokens.size(),
        " tokens; the client sends exactly one (one line; blank lines and '#' comments are "
        "ignored)"));
  }
  return std::move(tokens[0]);
}

absl::StatusOr<client::OrientClient> MakeClient() {
  client::ClientOptions options;
  options.timeout = absl::GetFlag(FLAGS_timeout);
  options.stream_timeout = absl::GetFlag(FLAGS_stream_timeout);
  options.lb = absl::GetFlag(FLAGS_lb);
  absl::StatusOr<std::string> lb = client::LbServiceConfig(options.lb);
  if (!lb.ok()) return absl::InvalidArgumentError(absl::StrCat("--lb: ", lb.status().message()));
  const std::string ca = absl::GetFlag(FLAGS_tls_ca);
  const std::string cert = absl::GetFlag(FLAGS_tls_cert);
  const std::string key = absl::GetFlag(FLAGS_tls_key);
  const std::string server_name = absl::GetFlag(FLAGS_tls_server_name);
  if (cert.empty() != key.empty()) {
    return absl::InvalidArgumentError(cert.empty() ? "--tls_key needs --tls_cert"
                                                   : "--tls_cert needs --tls_key");
  }
  if (!ca.empty() || !cert.empty()) {
    client::TlsOptions tls;
    tls.server_name = server_name;
    const std::pair<const char*, std::pair<const std::string*, std::string*>> files[] = {
        {"tls_ca", {&ca, &tls.root_certs_pem}},
        {"tls_cert", {&cert, &tls.cert_chain_pem}},
        {"tls_key", {&key, &tls.private_key_pem}}};
    for (const auto& [flag, paths] : files) {
      if (paths.first->empty()) continue;
      absl::StatusOr<std::string> pem = ReadFlagFile(flag, *paths.first);
      if (!pem.ok()) return pem.status();
      *paths.second = *std::move(pem);
    }
    options.tls = std::move(tls);
  } else if (!server_name.empty()) {
    return absl::InvalidArgumentError("--tls_server_name needs TLS (--tls_ca or --tls_cert)");
  }
  const std::string token_file = absl::GetFlag(FLAGS_token_file);
  if (!token_file.empty()) {
    absl::StatusOr<std::string> token = ReadToken(token_file);
    if (!token.ok()) return token.status();
    options.token = *std::move(token);
  }
  return client::OrientClient::Create(absl::GetFlag(FLAGS_server), options);
}

// A value of an enum flag: its name on the command line, and what it means.
template <typename E>
struct Choice {
  absl::string_view name;
  E value;
};

// The value of --`flag`=`text` among `choices`; otherwise an error naming them all.
template <typename E, size_t N>
absl::StatusOr<E> Choose(absl::string_view flag, const std::string& text,
                         const Choice<E> (&choices)[N]) {
  std::vector<absl::string_view> names;
  for (const Choice<E>& c : choices) {
    if (c.name == text) return c.value;
    names.push_back(c.name);
  }
  return absl::InvalidArgumentError(
      absl::StrCat("--", flag, "='", text, "' is not one of ", absl::StrJoin(names, ", ")));
}

constexpr Choice<HeaderMode> kHeaderModes[] = {
    {"auto", HeaderMode::kAuto}, {"yes", HeaderMode::kYes}, {"no", HeaderMode::kNo}};
constexpr Choice<OnError> kOnErrors[] = {{"fail", OnError::kFail}, {"skip", OnError::kSkip}};
constexpr Choice<ResampleMethod> kResampleMethods[] = {{"slerp", ResampleMethod::kSlerp},
                                                       {"mean", ResampleMethod::kMean}};
constexpr Choice<Progress> kProgressModes[] = {
    {"auto", Progress::kAuto}, {"always", Progress::kAlways}, {"never", Progress::kNever}};

// --time_unit: none if empty.
absl::StatusOr<std::optional<TimeUnit>> TimeUnitFlag() {
  const std::string text = absl::GetFlag(FLAGS_time_unit);
  if (text.empty()) return std::nullopt;
  absl::StatusOr<TimeUnit> unit = ParseTimeUnit(text);
  if (!unit.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("--time_unit='", text, "' is not one of s, ms, us, ns"));
  }
  return *unit;
}

// --max_gap in integer ns, as StreamOptions carries it. Its range is the server's to judge;
// here only what has no int64 ns value, or a limit that would round to 0 (no limit).
absl::StatusOr<int64_t> MaxGapFlag() {
  const double seconds = absl::GetFlag(FLAGS_max_gap);
  absl::StatusOr<int64_t> ns = SecondsToNanoseconds(seconds);
  if (!ns.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("--max_gap: ", ns.status().message()));
  }
  if (seconds > 0 && *ns == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--max_gap: ", seconds, " s is less than 1 ns (0 means no limit)"));
  }
  return *ns;
}

// The flags of `orient convert` but for the files; an error is a usage error.
absl::StatusOr<ConvertOptions> ConvertFlags() {
  ConvertOptions options;
  options.from = absl::GetFlag(FLAGS_from);
  options.to = absl::GetFlag(FLAGS_to);
  if (options.from.empty() || options.to.empty()) {
    return absl::InvalidArgumentError(
        "--from and --to are required, e.g. --from=quat@ned --to=rpy:deg@ros (see `orient "
        "convert --help`)");
  }
  options.time_column = absl::GetFlag(FLAGS_time_column);
  ORIENT_ASSIGN_OR_RETURN(options.time_unit, TimeUnitFlag());
  options.continuous = absl::GetFlag(FLAGS_continuous);
  options.resample_hz = absl::GetFlag(FLAGS_resample_hz);
  // mean without --resample_hz is the server's to refuse, like every other option's range.
  ORIENT_ASSIGN_OR_RETURN(
      options.resample_method,
      Choose("resample_method", absl::GetFlag(FLAGS_resample_method), kResampleMethods));
  ORIENT_ASSIGN_OR_RETURN(options.max_gap_ns, MaxGapFlag());
  // A CSV layout rule: the stream's times come from the time column.
  if (!options.time_column &&
      (options.resample_hz != 0 || options.max_gap_ns != 0 || options.time_unit.has_value())) {
    return absl::InvalidArgumentError(
        "--resample_hz, --max_gap and --time_unit need --time_column (the first field of each "
        "row is its time)");
  }
  ORIENT_ASSIGN_OR_RETURN(options.header,
                          Choose("header", absl::GetFlag(FLAGS_header), kHeaderModes));
  ORIENT_ASSIGN_OR_RETURN(options.on_error,
                          Choose("on_error", absl::GetFlag(FLAGS_on_error), kOnErrors));
  options.batch_size = absl::GetFlag(FLAGS_batch_size);
  if (options.batch_size < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("--batch_size=", options.batch_size, " must be at least 1"));
  }
  ORIENT_ASSIGN_OR_RETURN(options.progress,
                          Choose("progress", absl::GetFlag(FLAGS_progress), kProgressModes));
  options.err_is_terminal = isatty(STDERR_FILENO) == 1;
  options.source_id = absl::GetFlag(FLAGS_source_id);
  return options;
}

int Convert() {
  absl::StatusOr<ConvertOptions> options = ConvertFlags();
  if (!options.ok()) {
    std::cerr << "orient convert: " << options.status().message() << "\n";
    return kExitUsage;
  }
  std::ifstream in_file;
  const std::string input = absl::GetFlag(FLAGS_input);
  if (input != "-") {
    in_file.open(input);
    if (!in_file) {
      std::cerr << "orient convert: cannot open --input=" << input << "\n";
      return kExitUsage;
    }
    options->input_name = input;
  }
  std::ofstream out_file;
  const std::string output = absl::GetFlag(FLAGS_output);
  if (output != "-") {
    out_file.open(output, std::ios::out | std::ios::trunc);
    if (!out_file) {
      std::cerr << "orient convert: cannot open --output=" << output << "\n";
      return kExitUsage;
    }
  }
  absl::StatusOr<client::OrientClient> client = MakeClient();
  if (!client.ok()) {
    std::cerr << "orient convert: " << client::StatusLine(client.status()) << "\n";
    return kExitUsage;
  }
  std::ios::sync_with_stdio(false);
  return RunConvert(*client, *options, input == "-" ? std::cin : in_file,
                    output == "-" ? std::cout : out_file, std::cerr);
}

// The flags of `orient detect`, as given: RunDetect checks them.
DetectFlags GetDetectFlags() {
  DetectFlags f;
  f.orientation = absl::GetFlag(FLAGS_orientation);
  f.orientation_columns = absl::GetFlag(FLAGS_orientation_columns);
  f.orientation_time = absl::GetFlag(FLAGS_orientation_time);
  f.orientation_time_unit = absl::GetFlag(FLAGS_orientation_time_unit);
  f.imu = absl::GetFlag(FLAGS_imu);
  f.accel_columns = absl::GetFlag(FLAGS_accel_columns);
  f.gyro_columns = absl::GetFlag(FLAGS_gyro_columns);
  f.imu_time = absl::GetFlag(FLAGS_imu_time);
  f.imu_time_unit = absl::GetFlag(FLAGS_imu_time_unit);
  f.accel_unit = absl::GetFlag(FLAGS_accel_unit);
  f.accel_sign = absl::GetFlag(FLAGS_accel_sign);
  f.gyro_unit = absl::GetFlag(FLAGS_gyro_unit);
  f.repr = absl::GetFlag(FLAGS_repr);
  f.pair_tolerance = absl::GetFlag(FLAGS_pair_tolerance);
  f.json = absl::GetFlag(FLAGS_json);
  return f;
}

int Main(int argc, char** argv) {
  absl::SetProgramUsageMessage(MainUsage());
  if (argc < 2 || IsHelp(argv[1]) || absl::string_view(argv[1]) == "help") {
    if (argc >= 3 && absl::string_view(argv[1]) == "help") {
      if (const Subcommand* c = FindSubcommand(argv[2])) {
        std::cout << SubcommandHelp(*c);
        return kExitOk;
      }
    }
    (argc < 2 ? std::cerr : std::cout) << MainUsage();
    return argc < 2 ? kExitUsage : kExitOk;
  }
  const Subcommand* command = FindSubcommand(argv[1]);
  if (command == nullptr) {
    std::cerr << "orient: unknown subcommand '" << argv[1] << "'\n\n" << MainUsage();
    return kExitUsage;
  }
  for (int i = 2; i < argc; ++i) {
    if (IsHelp(argv[i])) {
      std::cout << SubcommandHelp(*command);
      return kExitOk;
    }
  }
  if (!CheckFlagsApply(*command, argc, argv)) return kExitUsage;
  std::vector<char*> positional = absl::ParseCommandLine(argc, argv);
  if (positional.size() > 2) {
    std::cerr << "orient " << command->name << ": unexpected argument '" << positional[2]
              << "' (flags are --name=value; see `orient " << command->name << " --help`)\n";
    return kExitUsage;
  }

  if (command->name == "convert") return Convert();
  absl::StatusOr<client::OrientClient> client = MakeClient();
  if (!client.ok()) {
    std::cerr << "orient " << command->name << ": " << client::StatusLine(client.status()) << "\n";
    return kExitUsage;
  }
  if (command->name == "detect") {
    return RunDetect(*client, GetDetectFlags(), std::cout, std::cerr);
  }
  if (command->name == "describe") {
    return RunDescribe(*client, absl::GetFlag(FLAGS_json), std::cout, std::cerr);
  }
  return RunHealth(*client, absl::GetFlag(FLAGS_service), std::cout, std::cerr);
}

}  // namespace
}  // namespace orient::cli

int main(int argc, char** argv) { return orient::cli::Main(argc, argv); }
