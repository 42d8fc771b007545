// `orient detect`: which convention a log's orientations are in, from the log itself
// (docs/conventions.md §10). Two CSV files — or one holding both — are read by column
// (csv_columns.h): the orientation samples with their times, and the IMU's accelerometer
// (specific force, +g up at rest) and optionally gyroscope with theirs. They go to the server
// in one Detect call (OrientClient::Detect), which tries every reading the spec grammar can
// express and answers with the ranked readings and a verdict.
//
//   DetectFlags flags;
//   flags.orientation = flags.imu = "log.csv";
//   flags.orientation_columns = "q_w,q_x,q_y,q_z";
//   flags.accel_columns = "ax,ay,az";
//   int code = RunDetect(client, flags, std::cout, std::cerr);
//
// The output is a table with the verdict first, or JSON (detect_output.h).
//
// Exit codes (exit_codes.h): kExitOk whenever the server computed an answer, whatever its
// verdict (a script tests the verdict); kExitBadRows for a bad row ("FILE:LINE: …");
// kExitUsage for a bad flag, a column the file does not have, a --repr whose value count is
// not the number of columns, a file that cannot be opened, and the server's
// INVALID_ARGUMENT; kExitFailure when the server or the connection failed.
#ifndef ORIENT_CLIENT_CPP_DETECT_COMMAND_H_
#define ORIENT_CLIENT_CPP_DETECT_COMMAND_H_

#include <ostream>
#include <string>

#include "absl/time/time.h"
#include "orient/client/orient_client.h"

namespace orient::cli {

// The command's flags as given; RunDetect checks them.
struct DetectFlags {
  std::string orientation;          // the orientation file
  std::string orientation_columns;  // "q_w,q_x,q_y,q_z" or "4,5,6,7"
  std::string orientation_time = "0";
  std::string orientation_time_unit = "ns";
  std::string imu;            // the IMU file; may be the orientation file
  std::string accel_columns;  // 3 columns, x y z
  std::string gyro_columns;   // "" or 3 columns
  std::string imu_time = "0";
  std::string imu_time_unit = "ns";
  std::string accel_unit = "m_s2";  // or g
  std::string accel_sign = "1";     // or -1
  std::string gyro_unit = "rad";    // or deg
  std::string repr = "auto";        // a representation's name (Describe's), or auto
  absl::Duration pair_tolerance = absl::ZeroDuration();  // 0: the server's default
  bool json = false;
};

// Runs the command; returns its exit code. Progress (the rows read) and errors go to `err`.
int RunDetect(const client::OrientClient& client, const DetectFlags& flags, std::ostream& out,
              std::ostream& err);

}  // namespace orient::cli

#endif  // ORIENT_CLIENT_CPP_DETECT_COMMAND_H_
