#include "orient/cli/time_column.h"

#include <cmath>
#include <limits>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"

namespace orient::cli {
namespace {

int Digits(TimeUnit unit) {  // fractional digits down to 1 ns
  switch (unit) {
    case TimeUnit::kNanoseconds:
      return 0;
    case TimeUnit::kMicroseconds:
      return 3;
    case TimeUnit::kMilliseconds:
      return 6;
    case TimeUnit::kSeconds:
      return 9;
  }
  return 0;
}

const char* UnitName(TimeUnit unit) {
  switch (unit) {
    case TimeUnit::kNanoseconds:
      return "ns";
    case TimeUnit::kMicroseconds:
      return "us";
    case TimeUnit::kMilliseconds:
      return "ms";
    case TimeUnit::kSeconds:
      return "s";
  }
  return "?";
}

}  // namespace

absl::StatusOr<TimeUnit> ParseTimeUnit(absl::string_view name) {
  if (name == "ns") return TimeUnit::kNanoseconds;
  if (name == "us") return TimeUnit::kMicroseconds;
  if (name == "ms") return TimeUnit::kMilliseconds;
  if (name == "s") return TimeUnit::kSeconds;
  return absl::InvalidArgumentError(
      absl::StrCat("time unit '", name, "' is not one of s, ms, us, ns"));
}

int64_t NanosecondsPer(TimeUnit unit) {
  int64_t n = 1;
  for (int i = 0; i < Digits(unit); ++i) n *= 10;
  return n;
}

absl::Status ParseTime(absl::string_view text, TimeUnit unit, int64_t* ns) {
  const absl::string_view t = absl::StripAsciiWhitespace(text);
  auto bad = [&](absl::string_view why) {
    return absl::InvalidArgumentError(
        absl::StrCat("time '", t, "' ", why, " (--time_unit=", UnitName(unit), ")"));
  };
  size_t i = 0;
  const bool negative = i < t.size() && t[i] == '-';
  if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
  // Accumulate the magnitude as a negative number so that INT64_MIN fits.
  constexpr int64_t kMin = std::numeric_limits<int64_t>::min();
  int64_t acc = 0;
  int int_digits = 0, frac_digits = 0;
  auto push = [&](int d) {
    if (acc < (kMin + d) / 10) return false;
    acc = acc * 10 - d;
    return true;
  };
  for (; i < t.size() && absl::ascii_isdigit(t[i]); ++i, ++int_digits) {
    if (!push(t[i] - '0')) return bad("is outside the int64 nanosecond range");
  }
  if (i < t.size() && t[i] == '.') {
    ++i;
    for (; i < t.size() && absl::ascii_isdigit(t[i]); ++i, ++frac_digits) {
      if (frac_digits >= Digits(unit)) {
        if (t[i] != '0') {
          return bad(Digits(unit) == 0 ? "is not an integer number of nanoseconds"
                                       : "is finer than 1 ns");
        }
        continue;
      }
      if (!push(t[i] - '0')) return bad("is outside the int64 nanosecond range");
    }
  }
  if (i != t.size() || int_digits + frac_digits == 0) {
    return bad(Digits(unit) == 0 ? "is not an integer number of nanoseconds"
                                 : "is not a decimal number");
  }
  for (int d = std::min(frac_digits, Digits(unit)); d < Digits(unit); ++d) {
    if (!push(0)) return bad("is outside the int64 nanosecond range");
  }
  if (!negative) {
    if (acc == kMin) return bad("is outside the int64 nanosecond range");
    acc = -acc;
  }
  *ns = acc;
  return absl::OkStatus();
}

std::string FormatTime(int64_t ns, TimeUnit unit) {
  const int64_t per = NanosecondsPer(unit);
  if (per == 1) return absl::StrCat(ns);
  // Work with the magnitude as unsigned so that INT64_MIN formats too.
  const bool negative = ns < 0;
  const uint64_t mag = negative ? 0 - static_cast<uint64_t>(ns) : static_cast<uint64_t>(ns);
  const uint64_t whole = mag / static_cast<uint64_t>(per);
  uint64_t frac = mag % static_cast<uint64_t>(per);
  std::string out = absl::StrCat(negative ? "-" : "", whole);
  if (frac != 0) {
    std::string digits(Digits(unit), '0');
    for (int d = Digits(unit) - 1; d >= 0; --d, frac /= 10) digits[d] = '0' + frac % 10;
    while (!digits.empty() && digits.back() == '0') digits.pop_back();
    absl::StrAppend(&out, ".", digits);
  }
  return out;
}

absl::StatusOr<int64_t> SecondsToNanoseconds(double seconds) {
  if (std::isnan(seconds)) return absl::InvalidArgumentError("nan is not a number of seconds");
  const double ns = seconds * 1e9;
  // 2^63 is exact as a double, and every double below it is an integer below it or rounds to
  // one: llround cannot overflow inside this range.
  constexpr double kLimit = 9223372036854775808.0;
  if (!(ns >= -kLimit && ns < kLimit)) {
    return absl::InvalidArgumentError(
        absl::StrCat(seconds, " s is outside the int64 nanosecond range (about 9.22e9 s)"));
  }
  return static_cast<int64_t>(std::llround(ns));
}

}  // namespace orient::cli
