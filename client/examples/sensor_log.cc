// sensor_log: streams a real flight log through orientd into ROS conventions and prints a
// short summary.
//
//   build/bin/orient_sensor_log --server=127.0.0.1:50051
//   build/bin/orient_sensor_log --limit=300        # the first 300 samples only
//   build/bin/orient_sensor_log --mode=imu         # the IMU record only
//
// The default input is client/examples/data/px4_x21_attitude.csv (see SOURCES.md there): a real
// PX4 quadrotor flight, `vehicle_attitude` quaternions w x y z rotating the FRD body into the
// local NED earth frame (spec quat@ned). The log is streamed twice through one ConvertStream
// each, in batches with their timestamps: into its own convention's roll/pitch/yaw
// (rpy:deg@ned) and into ROS REP 103's (rpy:deg@ros, ENU/FLU). The summary shows both and
// checks the textbook relation between them, roll_ros = roll_ned, pitch_ros = −pitch_ned,
// yaw_ros = 90° − yaw_ned: only the server converts; this program only compares its answers.
//
// Then (--mode=all, the default, or --mode=imu) the IMU: each sample of the log's
// `sensor_combined` (px4_x21_sensor_combined.csv: gyro in rad/s and accelerometer specific
// force in m/s², both in the FRD body) joined to the attitude sample nearest in time, as one
// record quat+gyro=angvel:body+accel=vec:body@ned, streamed into
// quat+gyro=angvel:body+accel=vec:world@ros (docs/conventions.md §8): the server turns the
// specific force into the ENU world by each sample's own attitude. Its mean over the flight is
// gravity's reaction, about +9.8 m/s² up (+z), which the summary prints.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "orient/base/status_macros.h"
#include "orient/cli/csv.h"
#include "orient/client/orient_client.h"
#include "orient/client/status.h"

ABSL_FLAG(std::string, server, "127.0.0.1:50051", "orientd's address, HOST:PORT");
ABSL_FLAG(std::string, input, ORIENT_EXAMPLE_DATA_DIR "/px4_x21_attitude.csv",
          "the log: CSV with a header naming its columns");
ABSL_FLAG(std::string, time_field, "timestamp_us", "the column holding each sample's time");
ABSL_FLAG(int64_t, time_unit_ns, 1000, "nanoseconds per unit of the time column (µs: 1000)");
ABSL_FLAG(std::string, value_fields, "q_w,q_x,q_y,q_z",
          "the columns holding the orientation, in the order of --from's values");
ABSL_FLAG(std::string, from, "quat@ned", "the log's own spec");
ABSL_FLAG(std::string, native, "rpy:deg@ned", "the log's convention, as angles");
ABSL_FLAG(std::string, to, "rpy:deg@ros", "the target convention, as angles");
ABSL_FLAG(int, limit, 0, "convert only the first N samples (0: all)");
ABSL_FLAG(int, batch_size, 512, "samples per request");
ABSL_FLAG(std::string, output, "", "also write time,roll,pitch,yaw in --to to this CSV file");
ABSL_FLAG(std::string, mode, "all",
          "attitude (the attitude log as angles), imu (the IMU record into the ROS world), or "
          "all (both)");
ABSL_FLAG(std::string, imu_input, ORIENT_EXAMPLE_DATA_DIR "/px4_x21_sensor_combined.csv",
          "the IMU log: CSV with a header; time in --time_field's column and unit");
ABSL_FLAG(std::string, imu_fields,
          "gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2",
          "the IMU columns, in the order of --imu_from's items after the orientation");
ABSL_FLAG(std::string, imu_from, "quat+gyro=angvel:body+accel=vec:body@ned",
          "the joined record's spec: the attitude, then the IMU columns");
ABSL_FLAG(std::string, imu_to, "quat+gyro=angvel:body+accel=vec:world@ros",
          "the record's target spec; its last item is averaged as the world's specific force");
ABSL_FLAG(int64_t, join_tolerance_us, 10000,
          "an IMU sample takes the nearest attitude sample within this many time units, or is "
          "dropped");
ABSL_FLAG(std::string, imu_output, "", "also write the converted IMU records to this CSV file");

namespace {

using orient::client::OrientClient;
namespace v1 = orient::v1;

struct Log {
  std::vector<std::string> names;  // the value columns
  std::vector<int64_t> time_ns;
  std::vector<double> values;  // packed, names.size() per sample
  int64_t size() const { return static_cast<int64_t>(time_ns.size()); }
};

// Reads `time_field` and `value_fields` (comma-separated names) of a CSV with a header.
absl::StatusOr<Log> ReadLog(const std::string& path, int limit, const std::string& time_field,
                            const std::string& value_fields) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot open ", path));
  orient::cli::LineReader lines(&in);
  std::string line;
  int64_t number;
  if (!lines.Next(&line, &number)) return absl::InvalidArgumentError(path + " is empty");
  std::vector<std::string> header;
  for (absl::string_view f : orient::cli::SplitCsvLine(line)) {
    if (absl::ConsumePrefix(&f, "#")) f = absl::StripAsciiWhitespace(f);
    header.emplace_back(f);
  }
  auto column = [&](const std::string& name) -> absl::StatusOr<int> {
    auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": no column '", name, "'"));
    }
    return static_cast<int>(it - header.begin());
  };
  Log log;
  ORIENT_ASSIGN_OR_RETURN(const int time_col, column(time_field));
  std::vector<int> value_cols;
  for (absl::string_view name : absl::StrSplit(value_fields, ',')) {
    ORIENT_ASSIGN_OR_RETURN(int c, column(std::string(name)));
    value_cols.push_back(c);
    log.names.emplace_back(name);
  }
  const int64_t unit = absl::GetFlag(FLAGS_time_unit_ns);
  while (lines.Next(&line, &number) && (limit <= 0 || log.size() < limit)) {
    const std::vector<absl::string_view> fields = orient::cli::SplitCsvLine(line);
    int64_t t;
    if (static_cast<int>(fields.size()) != static_cast<int>(header.size()) ||
        !absl::SimpleAtoi(fields[time_col], &t)) {
      return absl::InvalidArgumentError(absl::StrCat(path, ":", number, ": malformed row"));
    }
    log.time_ns.push_back(t * unit);
    for (int c : value_cols) {
      double v;
      if (!absl::SimpleAtod(fields[c], &v)) {
        return absl::InvalidArgumentError(
            absl::StrCat(path, ":", number, ": field '", fields[c], "' is not a number"));
      }
      log.values.push_back(v);
    }
  }
  return log;
}

struct Converted {
  v1::ConversionInfo info;
  std::vector<double> values;  // packed, info.output_width() per sample
  int64_t rejected = 0;
  int64_t gimbal_locked = 0;
  int batches = 0;
};

// Streams the whole log from `from` to `to`, one batch in flight at a time.
absl::StatusOr<Converted> Stream(const OrientClient& client, const Log& log,
                                 const std::string& from, const std::string& to, int batch) {
  std::unique_ptr<orient::client::ConvertStream> stream = client.OpenStream();
  Converted out;
  const int k = static_cast<int>(log.names.size());
  for (int64_t start = 0; start < log.size() || start == 0; start += batch) {
    const int64_t n = std::min<int64_t>(batch, log.size() - start);
    v1::ConvertStreamRequest request;
    if (start == 0) {
      request.mutable_from()->set_text(from);
      request.mutable_to()->set_text(to);
      request.set_source_id("px4_x21");
    }
    request.mutable_batch()->mutable_values()->Add(log.values.begin() + start * k,
                                                   log.values.begin() + (start + n) * k);
    request.mutable_batch()->mutable_timestamps_ns()->Add(log.time_ns.begin() + start,
                                                          log.time_ns.begin() + start + n);
    (void)stream->Send(std::move(request));  // a failure shows in Read
    v1::ConvertStreamResponse response;
    ORIENT_ASSIGN_OR_RETURN(bool got, stream->Read(&response));
    if (!got) return absl::DataLossError("the stream ended early");
    if (response.has_conversion()) out.info = response.conversion();
    const v1::BatchResult& r = response.result();
    for (int64_t i = 0; i < n; ++i) {
      if (r.timestamps_ns(i) != log.time_ns[start + i]) {
        return absl::DataLossError(absl::StrCat("timestamp of sample ", start + i, " changed"));
      }
    }
    out.values.insert(out.values.end(), r.values().begin(), r.values().end());
    out.rejected += r.errors_size();
    out.gimbal_locked += std::count(r.gimbal_lock().begin(), r.gimbal_lock().end(), true);
    ++out.batches;
    if (n <= 0) break;
  }
  stream->CloseSend();
  v1::ConvertStreamResponse extra;
  ORIENT_ASSIGN_OR_RETURN(bool more, stream->Read(&extra));
  if (more) return absl::DataLossError("an answer arrived for no request");
  return out;
}

// a − b wrapped into (−180, 180].
double AngleDiff(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d > 180) d -= 360;
  if (d <= -180) d += 360;
  return d;
}

struct Range {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  double sum = 0;
  int64_t n = 0;
  void Add(double v) {
    if (std::isnan(v)) return;
    min = std::min(min, v);
    max = std::max(max, v);
    sum += v;
    ++n;
  }
  std::string Format() const {
    return n == 0 ? "      -        -        -"
                  : absl::StrFormat("%8.2f %8.2f %8.2f", min, sum / n, max);
  }
};

// The angle table of both answers and the textbook check ned -> ros.
void PrintAngles(const Log& log, const std::string& from, const Converted& native,
                 const Converted& ros) {
  const int64_t n = log.size();
  Range nr[3], rr[3];
  double dev[3] = {0, 0, 0};
  for (int64_t i = 0; i < n; ++i) {
    const double* a = &native.values[i * 3];
    const double* b = &ros.values[i * 3];
    for (int j = 0; j < 3; ++j) {
      nr[j].Add(a[j]);
      rr[j].Add(b[j]);
    }
    dev[0] = std::max(dev[0], std::abs(AngleDiff(b[0], a[0])));
    dev[1] = std::max(dev[1], std::abs(AngleDiff(b[1], -a[1])));
    dev[2] = std::max(dev[2], std::abs(AngleDiff(b[2], 90.0 - a[2])));
  }
  std::printf("           %-26s   %s\n", native.info.to().c_str(), ros.info.to().c_str());
  std::printf("  [deg]       min     mean      max        min     mean      max\n");
  const auto& names = ros.info.output_value_names();
  for (int j = 0; j < 3; ++j) {
    std::printf("  %-6s %s   %s\n", names[j].c_str(), nr[j].Format().c_str(),
                rr[j].Format().c_str());
  }
  if (n > 0) {
    std::printf("\nfirst sample: %s = (%s) -> %s = (%.4f, %.4f, %.4f)\n", from.c_str(),
                absl::StrJoin(absl::MakeConstSpan(log.values.data(), log.names.size()), ", ",
                              [](std::string* s, double v) { absl::StrAppend(s, v); })
                    .c_str(),
                ros.info.to().c_str(), ros.values[0], ros.values[1], ros.values[2]);
  }
  std::printf(
      "check (ned -> ros): roll equal, pitch negated, yaw = 90 - yaw: max deviation "
      "%.3g, %.3g, %.3g deg\n",
      dev[0], dev[1], dev[2]);
}

// The file name of a path, for the summary.
std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return path.substr(slash == std::string::npos ? 0 : slash + 1);
}

// Writes `values` (the stream's outputs, one row per time) with a header time_ns + names.
bool WriteCsv(const std::string& path, const std::vector<int64_t>& time_ns,
              const v1::ConversionInfo& info, const std::vector<double>& values) {
  std::ofstream out(path);
  orient::cli::CsvWriter writer(&out);
  std::vector<std::string> header = {"time_ns"};
  for (const std::string& name : info.output_value_names()) header.push_back(name);
  writer.WriteHeader(header);
  const int m = static_cast<int>(info.output_width());
  for (size_t i = 0; i < time_ns.size(); ++i) {
    writer.WriteRow(absl::StrCat(time_ns[i]), true, absl::MakeConstSpan(values.data() + i * m, m));
  }
  writer.Flush();
  if (!writer.ok()) {
    std::cerr << "sensor_log: writing " << path << " failed\n";
    return false;
  }
  std::printf("wrote %s\n", path.c_str());
  return true;
}

// The attitude log into its own convention's angles and ROS's, compared.
int RunAttitude(const OrientClient& client, int batch) {
  const std::string input = absl::GetFlag(FLAGS_input);
  absl::StatusOr<Log> log =
      ReadLog(input, absl::GetFlag(FLAGS_limit), absl::GetFlag(FLAGS_time_field),
              absl::GetFlag(FLAGS_value_fields));
  if (!log.ok()) {
    std::cerr << "sensor_log: " << orient::client::StatusLine(log.status()) << "\n";
    return 2;
  }
  const std::string from = absl::GetFlag(FLAGS_from);
  absl::StatusOr<Converted> native = Stream(client, *log, from, absl::GetFlag(FLAGS_native), batch);
  absl::StatusOr<Converted> ros = Stream(client, *log, from, absl::GetFlag(FLAGS_to), batch);
  for (const auto* c : {&native, &ros}) {
    if (!c->ok()) {
      std::cerr << "sensor_log: " << orient::client::StatusLine(c->status()) << "\n";
      return 3;
    }
  }
  const int64_t n = log->size();
  const double seconds =
      n > 1 ? static_cast<double>(log->time_ns.back() - log->time_ns.front()) * 1e-9 : 0.0;
  std::printf("%s: %lld samples over %.2f s (%.1f Hz), values %s\n", BaseName(input).c_str(),
              static_cast<long long>(n), seconds, seconds > 0 ? (n - 1) / seconds : 0.0,
              absl::StrJoin(log->names, " ").c_str());
  std::printf(
      "streamed %s -> %s and -> %s, %d batches each of up to %d; %lld rejected, %lld "
      "gimbal-locked\n\n",
      ros->info.from().c_str(), native->info.to().c_str(), ros->info.to().c_str(), ros->batches,
      batch, static_cast<long long>(ros->rejected), static_cast<long long>(ros->gimbal_locked));
  if (ros->info.output_width() == 3 && native->info.output_width() == 3) {
    PrintAngles(*log, from, *native, *ros);
  }
  const std::string output = absl::GetFlag(FLAGS_output);
  if (!output.empty() && !WriteCsv(output, log->time_ns, ros->info, ros->values)) return 3;
  return ros->rejected > 0 ? 1 : 0;
}

// Joins each IMU sample to the attitude sample nearest in time, within `tolerance_ns`: a
// record of the attitude's values, then the IMU's. IMU samples without one are dropped.
Log Join(const Log& attitude, const Log& imu, int64_t tolerance_ns) {
  Log out;
  out.names = attitude.names;
  out.names.insert(out.names.end(), imu.names.begin(), imu.names.end());
  const size_t ka = attitude.names.size(), ki = imu.names.size();
  size_t a = 0;
  for (int64_t i = 0; i < imu.size() && attitude.size() > 0; ++i) {
    const int64_t t = imu.time_ns[i];
    // Both logs are in time order, so the nearest attitude only moves forward.
    while (a + 1 < attitude.time_ns.size() &&
           std::abs(attitude.time_ns[a + 1] - t) <= std::abs(attitude.time_ns[a] - t)) {
      ++a;
    }
    if (std::abs(attitude.time_ns[a] - t) > tolerance_ns) continue;
    out.time_ns.push_back(t);
    out.values.insert(out.values.end(), attitude.values.begin() + a * ka,
                      attitude.values.begin() + (a + 1) * ka);
    out.values.insert(out.values.end(), imu.values.begin() + i * ki,
                      imu.values.begin() + (i + 1) * ki);
  }
  return out;
}

// The IMU record into the ROS world: the mean specific force there is gravity's reaction.
int RunImu(const OrientClient& client, int batch) {
  const std::string time_field = absl::GetFlag(FLAGS_time_field);
  absl::StatusOr<Log> attitude =
      ReadLog(absl::GetFlag(FLAGS_input), 0, time_field, absl::GetFlag(FLAGS_value_fields));
  const std::string imu_input = absl::GetFlag(FLAGS_imu_input);
  absl::StatusOr<Log> imu =
      ReadLog(imu_input, absl::GetFlag(FLAGS_limit), time_field, absl::GetFlag(FLAGS_imu_fields));
  for (const auto* l : {&attitude, &imu}) {
    if (!l->ok()) {
      std::cerr << "sensor_log: " << orient::client::StatusLine(l->status()) << "\n";
      return 2;
    }
  }
  const int64_t tolerance = absl::GetFlag(FLAGS_join_tolerance_us);
  const Log record = Join(*attitude, *imu, tolerance * absl::GetFlag(FLAGS_time_unit_ns));
  absl::StatusOr<Converted> ros =
      Stream(client, record, absl::GetFlag(FLAGS_imu_from), absl::GetFlag(FLAGS_imu_to), batch);
  if (!ros.ok()) {
    std::cerr << "sensor_log: " << orient::client::StatusLine(ros.status()) << "\n";
    return 3;
  }
  std::printf("\n%s: %lld samples, %lld joined to the nearest attitude within %lld us\n",
              BaseName(imu_input).c_str(), static_cast<long long>(imu->size()),
              static_cast<long long>(record.size()), static_cast<long long>(tolerance));
  std::printf("streamed %s -> %s, %d batches of up to %d; %lld rejected\n",
              ros->info.from().c_str(), ros->info.to().c_str(), ros->batches, batch,
              static_cast<long long>(ros->rejected));
  // The last item of the output record: the specific force in the world's axes.
  const auto& items = ros->info.output_items();
  const int m = static_cast<int>(ros->info.output_width());
  if (!items.empty() && items.rbegin()->width() == 3) {
    const v1::RecordItemInfo& f = *items.rbegin();
    Range mean[3];
    for (int64_t i = 0; i < record.size(); ++i) {
      for (int j = 0; j < 3; ++j) mean[j].Add(ros->values[i * m + f.offset() + j]);
    }
    auto avg = [&mean](int j) { return mean[j].n > 0 ? mean[j].sum / mean[j].n : 0.0; };
    std::printf(
        "gravity in the world frame (mean %s over %lld samples, m/s^2): x %+.3f  y %+.3f  "
        "z %+.3f  (|g| %.3f)\n",
        f.label().c_str(), static_cast<long long>(mean[2].n), avg(0), avg(1), avg(2),
        std::sqrt(avg(0) * avg(0) + avg(1) * avg(1) + avg(2) * avg(2)));
  }
  const std::string output = absl::GetFlag(FLAGS_imu_output);
  if (!output.empty() && !WriteCsv(output, record.time_ns, ros->info, ros->values)) return 3;
  return ros->rejected > 0 ? 1 : 0;
}

int Run() {
  const std::string mode = absl::GetFlag(FLAGS_mode);
  if (mode != "all" && mode != "attitude" && mode != "imu") {
    std::cerr << "sensor_log: --mode=" << mode << ": give attitude, imu or all\n";
    return 2;
  }
  absl::StatusOr<OrientClient> client = OrientClient::Create(absl::GetFlag(FLAGS_server));
  if (!client.ok()) {
    std::cerr << "sensor_log: " << orient::client::StatusLine(client.status()) << "\n";
    return 2;
  }
  const int batch = std::max(1, absl::GetFlag(FLAGS_batch_size));
  int code = 0;
  if (mode != "imu") code = RunAttitude(*client, batch);
  if (mode != "attitude" && code <= 1) code = std::max(code, RunImu(*client, batch));
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "Streams a real flight log (PX4, NED/FRD) through orientd into ROS ENU/FLU roll/pitch/yaw, "
      "and its IMU record into the ROS world, and prints a summary.\n"
      "  orient_sensor_log --server=127.0.0.1:50051 [--limit=N] [--mode=attitude|imu|all]");
  absl::ParseCommandLine(argc, argv);
  return Run();
}
