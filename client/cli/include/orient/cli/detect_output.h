// How `orient detect` prints the server's DetectResponse: a short table for people, verdict
// first, or one JSON object for scripts.
//
//   out << FormatDetectTable(response);
//   // verdict  confident
//   // reason   the next reading fits 9.3 times worse
//   // ...
//
// The JSON object's fields, by name: verdict ("confident", "ambiguous", "insufficient",
// "no_fit"), reason, candidates (best first: spec, equivalent, world_up, consistent_presets,
// score, residual_m_s2, gravity_m_s2, gyro_rms_rad_s, notes), undetermined, pairs, saturated,
// orientation_samples, imu_samples, attitude_range_rad, pair_tolerance_ns, readings_tried.
// Numbers have 17 significant digits; a NaN or infinity (gyro_rms_rad_s without a gyroscope)
// is null.
#ifndef ORIENT_CLIENT_CPP_DETECT_OUTPUT_H_
#define ORIENT_CLIENT_CPP_DETECT_OUTPUT_H_

#include <string>

#include "orient/v1/detect.pb.h"

namespace orient::cli {

// The verdict's name: "confident", "ambiguous", "insufficient", "no_fit" ("unspecified" for
// one this client does not know).
std::string VerdictName(v1::DetectVerdict verdict);

// The answer for people: the verdict and its reason; the best candidates (at most
// `max_candidates`, and how many more there are) in a table of spec, world up and its presets,
// score, residual, gravity, gyroscope misfit, equivalent spellings and notes; what the data
// cannot tell; the counts.
std::string FormatDetectTable(const v1::DetectResponse& response, int max_candidates = 5);

// The answer as one JSON object (see above), ending in a newline.
std::string FormatDetectJson(const v1::DetectResponse& response);

}  // namespace orient::cli

#endif  // ORIENT_CLIENT_CPP_DETECT_OUTPUT_H_
