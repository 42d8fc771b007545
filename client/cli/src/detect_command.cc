#include "orient/cli/detect_command.h"

#include <filesystem>
#include <fstream>
#include <optional>
#include <system_error>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "orient/base/status_macros.h"
#include "orient/cli/csv_columns.h"
#include "orient/cli/detect_output.h"
#include "orient/cli/exit_codes.h"
#include "orient/cli/time_column.h"
#include "orient/client/detect.h"
#include "orient/client/status.h"

namespace orient::cli {
namespace {

constexpr char kPrefix[] = "orient detect: ";

// The flags, checked: everything but the representation, which needs the server's list.
struct Checked {
  ColumnGroup orientation;
  ColumnGroup imu;  // accel_columns then gyro_columns
  bool gyro = false;
  v1::DetectOptions options;
};

absl::StatusOr<TimeUnit> UnitFlag(absl::string_view flag, const std::string& text) {
  absl::StatusOr<TimeUnit> unit = ParseTimeUnit(text);
  if (unit.ok()) return unit;
  return absl::InvalidArgumentError(
      absl::StrCat("--", flag, "='", text, "' is not one of s, ms, us, ns"));
}

// The IMU's units, sign and the pairing tolerance into `options`.
absl::Status CheckImuFlags(const DetectFlags& f, v1::DetectOptions* options) {
  if (f.accel_unit == "m_s2") {
    options->set_accel_unit(v1::ACCEL_UNIT_M_S2);
  } else if (f.accel_unit == "g") {
    options->set_accel_unit(v1::ACCEL_UNIT_G);
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("--accel_unit='", f.accel_unit, "' is not one of m_s2, g"));
  }
  if (f.accel_sign == "1" || f.accel_sign == "+1") {
    options->set_accel_sign(1);
  } else if (f.accel_sign == "-1") {
    options->set_accel_sign(-1);
  } else {
    return absl::InvalidArgumentError(absl::StrCat(
        "--accel_sign='", f.accel_sign,
        "' is not 1 or -1 (-1: the accelerometer reports +g down at rest, as some phone APIs)"));
  }
  if (f.gyro_unit == "rad") {
    options->set_gyro_unit(v1::ANGLE_UNIT_RADIANS);
  } else if (f.gyro_unit == "deg") {
    options->set_gyro_unit(v1::ANGLE_UNIT_DEGREES);
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("--gyro_unit='", f.gyro_unit, "' is not one of rad, deg"));
  }
  if (f.pair_tolerance < absl::ZeroDuration() || f.pair_tolerance == absl::InfiniteDuration()) {
    return absl::InvalidArgumentError(
        absl::StrCat("--pair_tolerance=", absl::FormatDuration(f.pair_tolerance),
                     " must be a finite duration of 0 (the server's default) or more"));
  }
  const int64_t ns = absl::ToInt64Nanoseconds(f.pair_tolerance);
  if (ns == 0 && f.pair_tolerance > absl::ZeroDuration()) {
    return absl::InvalidArgumentError(
        absl::StrCat("--pair_tolerance=", absl::FormatDuration(f.pair_tolerance),
                     " is less than 1ns (0 means the server's default)"));
  }
  options->set_pair_tolerance_ns(ns);
  return absl::OkStatus();
}

absl::StatusOr<Checked> CheckFlags(const DetectFlags& f) {
  if (f.orientation.empty()) {
    return absl::InvalidArgumentError(
        "--orientation=FILE is required: the CSV log of orientations (see `orient detect "
        "--help`)");
  }
  if (f.imu.empty()) {
    return absl::InvalidArgumentError(
        "--imu=FILE is required: the CSV log of the accelerometer (and gyroscope); it may be "
        "the --orientation file");
  }
  Checked c;
  c.orientation.what = "orientation";
  c.orientation.columns_flag = "orientation_columns";
  c.orientation.time_flag = "orientation_time";
  c.orientation.time = f.orientation_time;
  ORIENT_ASSIGN_OR_RETURN(c.orientation.columns,
                          ParseColumnList("orientation_columns", f.orientation_columns));
  ORIENT_ASSIGN_OR_RETURN(c.orientation.time_unit,
                          UnitFlag("orientation_time_unit", f.orientation_time_unit));
  c.imu.what = "IMU";
  c.imu.columns_flag = "accel_columns";
  c.imu.time_flag = "imu_time";
  c.imu.time = f.imu_time;
  ORIENT_ASSIGN_OR_RETURN(c.imu.columns, ParseColumnList("accel_columns", f.accel_columns));
  if (c.imu.columns.size() != 3) {
    return absl::InvalidArgumentError(absl::StrCat("--accel_columns names ", c.imu.columns.size(),
                                                   " columns; it needs 3 (x, y, z)"));
  }
  if (!f.gyro_columns.empty()) {
    ORIENT_ASSIGN_OR_RETURN(std::vector<std::string> gyro,
                            ParseColumnList("gyro_columns", f.gyro_columns));
    if (gyro.size() != 3) {
      return absl::InvalidArgumentError(
          absl::StrCat("--gyro_columns names ", gyro.size(), " columns; it needs 3 (x, y, z)"));
    }
    c.imu.column_flags.assign(3, "accel_columns");
    c.imu.column_flags.resize(6, "gyro_columns");
    c.imu.columns.insert(c.imu.columns.end(), gyro.begin(), gyro.end());
    c.gyro = true;
  }
  ORIENT_ASSIGN_OR_RETURN(c.imu.time_unit, UnitFlag("imu_time_unit", f.imu_time_unit));
  if (f.orientation_time.empty() || f.imu_time.empty()) {
    return absl::InvalidArgumentError(
        "--orientation_time and --imu_time name a column (a header name or a 0-based index)");
  }
  ORIENT_RETURN_IF_ERROR(CheckImuFlags(f, &c.options));
  return c;
}

// True if `a` and `b` are the same file, however spelt.
bool SameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  const bool same = std::filesystem::equivalent(a, b, ec);
  return ec ? a == b : same;
}

// The two logs, read.
struct Logs {
  GroupSamples orientation;
  GroupSamples imu;
};

// Reads `groups` from `path`; returns an exit code on failure (after the message on `err`).
std::optional<int> ReadFile(const std::string& path, std::vector<ColumnGroup> groups,
                            std::vector<GroupSamples>* out, int64_t* rows, std::ostream& err) {
  std::ifstream in(path);
  if (!in) {
    err << kPrefix << "cannot open " << path << "\n";
    return kExitUsage;
  }
  absl::StatusOr<ColumnReader> reader = ColumnReader::Open(&in, path, std::move(groups));
  if (!reader.ok()) {
    err << kPrefix << reader.status().message() << "\n";
    return kExitUsage;
  }
  absl::StatusOr<std::vector<GroupSamples>> samples = reader->ReadAll();
  if (!samples.ok()) {
    err << kPrefix << samples.status().message() << "\n";
    return samples.status().code() == absl::StatusCode::kDataLoss ? kExitFailure : kExitBadRows;
  }
  *out = *std::move(samples);
  *rows = reader->rows();
  return std::nullopt;
}

std::optional<int> ReadLogs(const DetectFlags& f, const Checked& c, Logs* logs, std::ostream& err) {
  std::vector<GroupSamples> got;
  int64_t rows = 0;
  if (SameFile(f.orientation, f.imu)) {
    if (auto code = ReadFile(f.orientation, {c.orientation, c.imu}, &got, &rows, err)) return code;
    logs->orientation = std::move(got[0]);
    logs->imu = std::move(got[1]);
    err << kPrefix << "read " << logs->orientation.times_ns.size() << " orientation and "
        << logs->imu.times_ns.size() << " IMU samples from " << f.orientation << " (" << rows
        << " rows)\n";
    return std::nullopt;
  }
  if (auto code = ReadFile(f.orientation, {c.orientation}, &got, &rows, err)) return code;
  logs->orientation = std::move(got[0]);
  int64_t imu_rows = 0;
  if (auto code = ReadFile(f.imu, {c.imu}, &got, &imu_rows, err)) return code;
  logs->imu = std::move(got[0]);
  err << kPrefix << "read " << logs->orientation.times_ns.size() << " orientation samples from "
      << f.orientation << " (" << rows << " rows) and " << logs->imu.times_ns.size()
      << " IMU samples from " << f.imu << " (" << imu_rows << " rows)\n";
  return std::nullopt;
}

// Sets the representation of --repr (auto: none; else as the server's Describe names it) and
// the value count, which must be the number of orientation columns.
std::optional<int> SetRepresentation(const client::OrientClient& client, const std::string& repr,
                                     int columns, v1::DetectOptions* options, std::ostream& err) {
  options->set_value_count(static_cast<uint32_t>(columns));
  if (repr == "auto") return std::nullopt;
  absl::StatusOr<v1::DescribeResponse> d = client.Describe();
  if (!d.ok()) {
    err << kPrefix
        << "the server's representations (for --repr): " << client::StatusLine(d.status()) << "\n";
    return kExitFailure;
  }
  std::vector<std::string> names = {"auto"};
  for (const v1::RepresentationInfo& r : d->representations()) {
    if (r.name() != repr) {
      names.push_back(r.name());
      continue;
    }
    if (static_cast<int>(r.value_count()) != columns) {
      err << kPrefix << "--repr=" << repr << " has " << r.value_count() << " values per sample ("
          << absl::StrJoin(r.value_names(), " ") << "), but --orientation_columns names " << columns
          << "; name its columns, or give --repr=auto to try every representation "
          << "with " << columns << " values\n";
      return kExitUsage;
    }
    options->set_representation(r.representation());
    return std::nullopt;
  }
  err << kPrefix << "--repr='" << repr << "' is not one of " << absl::StrJoin(names, ", ") << "\n";
  return kExitUsage;
}

// The IMU samples' accelerometer and gyroscope, apart (the file gives them side by side).
void SplitImu(const GroupSamples& imu, bool gyro, std::vector<double>* accel,
              std::vector<double>* rates) {
  const size_t per = gyro ? 6 : 3;
  const size_t n = imu.times_ns.size();
  accel->reserve(3 * n);
  if (gyro) rates->reserve(3 * n);
  for (size_t i = 0; i < n; ++i) {
    const double* v = imu.values.data() + i * per;
    accel->insert(accel->end(), v, v + 3);
    if (gyro) rates->insert(rates->end(), v + 3, v + 6);
  }
}

}  // namespace

int RunDetect(const client::OrientClient& client, const DetectFlags& flags, std::ostream& out,
              std::ostream& err) {
  absl::StatusOr<Checked> checked = CheckFlags(flags);
  if (!checked.ok()) {
    err << kPrefix << checked.status().message() << "\n";
    return kExitUsage;
  }
  Logs logs;
  if (auto code = ReadLogs(flags, *checked, &logs, err)) return *code;
  v1::DetectOptions options = checked->options;
  const int columns = static_cast<int>(checked->orientation.columns.size());
  if (auto code = SetRepresentation(client, flags.repr, columns, &options, err)) return *code;

  std::vector<double> accel, gyro;
  SplitImu(logs.imu, checked->gyro, &accel, &gyro);
  client::DetectLog log;
  log.value_count = columns;
  log.orientation = logs.orientation.values;
  log.orientation_ns = logs.orientation.times_ns;
  log.accel = accel;
  log.gyro = gyro;
  log.imu_ns = logs.imu.times_ns;
  absl::StatusOr<v1::DetectResponse> response = client.Detect(options, log);
  if (!response.ok()) {
    err << kPrefix << client::StatusLine(response.status()) << "\n";
    return response.status().code() == absl::StatusCode::kInvalidArgument ? kExitUsage
                                                                          : kExitFailure;
  }
  out << (flags.json ? FormatDetectJson(*response) : FormatDetectTable(*response));
  out.flush();
  if (!out) {
    err << kPrefix << "the answer could not be written\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace orient::cli
