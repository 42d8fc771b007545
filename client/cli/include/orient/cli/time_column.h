// The CLI's time column as stream timestamps: exact decimal text in a unit ⇄ int64 nanoseconds.
//
//   ORIENT_ASSIGN_OR_RETURN(TimeUnit unit, ParseTimeUnit("us"));
//   int64_t ns;  ParseTime("112574307", unit, &ns);   // ns == 112574307000
//   FormatTime(112574310000, unit);                    // "112574310"
//
// Exact: no floating point on the way. Seconds with decimals ("1520530308.19") become the
// exact nanosecond count; a fraction finer than 1 ns, an exponent, or a value outside int64 ns
// is an error naming the text and the unit. FormatTime writes the shortest exact decimal (no
// trailing zeros in the fraction), so FormatTime(ParseTime(x)) == x for x in that form.
#ifndef ORIENT_CLIENT_CPP_TIME_COLUMN_H_
#define ORIENT_CLIENT_CPP_TIME_COLUMN_H_

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace orient::cli {

enum class TimeUnit { kNanoseconds, kMicroseconds, kMilliseconds, kSeconds };

// Parses "ns", "us", "ms" or "s". Error (kInvalidArgument) naming the word otherwise.
absl::StatusOr<TimeUnit> ParseTimeUnit(absl::string_view name);

// Nanoseconds per unit: 1, 1e3, 1e6, 1e9.
int64_t NanosecondsPer(TimeUnit unit);

// Parses a decimal time ("-12", "1520530308.190000001") in `unit` into integer nanoseconds.
// Errors (kInvalidArgument): not a decimal number, more fractional digits than 1 ns resolves
// (any for ns), or out of int64 range.
absl::Status ParseTime(absl::string_view text, TimeUnit unit, int64_t* ns);

// Writes `ns` in `unit` as the shortest exact decimal.
std::string FormatTime(int64_t ns, TimeUnit unit);

// Rounds `seconds` (a flag's value, such as --max_gap) to the nearest integer nanosecond.
// Errors (kInvalidArgument): NaN, or outside int64 nanoseconds (|seconds| of about 9.22e9 or
// more), where a plain conversion would be undefined behaviour.
absl::StatusOr<int64_t> SecondsToNanoseconds(double seconds);

}  // namespace orient::cli

#endif  // ORIENT_CLIENT_CPP_TIME_COLUMN_H_
