#include "orient/core/euler.h"

#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "internal/kernels.h"

namespace orient {

absl::StatusOr<EulerSequence> EulerSequence::Parse(absl::string_view text) {
  if (text.size() != 3) {
    return absl::InvalidArgumentError(absl::StrCat(
        "euler sequence '", text, "': expected 3 letters of x, y, z (e.g. ZYX or xyz)"));
  }
  std::array<Axis, 3> axes;
  int upper = 0;
  for (int i = 0; i < 3; ++i) {
    const char c = text[i];
    switch (c) {
      case 'x':
      case 'X':
        axes[i] = Axis::kX;
        break;
      case 'y':
      case 'Y':
        axes[i] = Axis::kY;
        break;
      case 'z':
      case 'Z':
        axes[i] = Axis::kZ;
        break;
      default:
        return absl::InvalidArgumentError(absl::StrCat(
            "euler sequence '", text, "': letter '", std::string(1, c), "' is not one of x, y, z"));
    }
    if (c >= 'X' && c <= 'Z') ++upper;
  }
  if (upper != 0 && upper != 3) {
    return absl::InvalidArgumentError(
        absl::StrCat("euler sequence '", text,
                     "' mixes cases: all UPPERCASE is intrinsic, all lowercase extrinsic"));
  }
  if (axes[0] == axes[1] || axes[1] == axes[2]) {
    return absl::InvalidArgumentError(
        absl::StrCat("euler sequence '", text, "': neighbouring axes must differ"));
  }
  return EulerSequence(axes, upper == 3);
}

absl::StatusOr<EulerSequence> EulerSequence::Create(Axis a1, Axis a2, Axis a3, bool intrinsic) {
  if (a1 == a2 || a2 == a3) {
    return absl::InvalidArgumentError(
        absl::StrCat("euler sequence '", EulerSequence({a1, a2, a3}, intrinsic).ToString(),
                     "': neighbouring axes must differ"));
  }
  return EulerSequence({a1, a2, a3}, intrinsic);
}

std::array<EulerSequence, 12> EulerSequence::All(bool intrinsic) {
  constexpr Axis X = Axis::kX, Y = Axis::kY, Z = Axis::kZ;
  return {EulerSequence({X, Y, Z}, intrinsic), EulerSequence({X, Z, Y}, intrinsic),
          EulerSequence({Y, X, Z}, intrinsic), EulerSequence({Y, Z, X}, intrinsic),
          EulerSequence({Z, X, Y}, intrinsic), EulerSequence({Z, Y, X}, intrinsic),
          EulerSequence({X, Y, X}, intrinsic), EulerSequence({X, Z, X}, intrinsic),
          EulerSequence({Y, X, Y}, intrinsic), EulerSequence({Y, Z, Y}, intrinsic),
          EulerSequence({Z, X, Z}, intrinsic), EulerSequence({Z, Y, Z}, intrinsic)};
}

std::string EulerSequence::ToString() const {
  std::string s(3, ' ');
  for (int i = 0; i < 3; ++i) {
    s[i] = static_cast<char>((intrinsic_ ? 'X' : 'x') + static_cast<int>(axes_[i]));
  }
  return s;
}

std::string EulerSequence::Formula() const {
  std::string out = "R = ";
  for (int k = 0; k < 3; ++k) {
    // Intrinsic: the factors in sequence order; extrinsic: in reverse.
    const int i = intrinsic_ ? k : 2 - k;
    if (k > 0) out += "*";
    absl::StrAppend(&out, "R", std::string(1, static_cast<char>('x' + static_cast<int>(axes_[i]))),
                    "(a", i + 1, ")");
  }
  return out;
}

EulerResult ToEuler(const Quaternion& q, const EulerSequence& sequence) {
  EulerResult r;
  r.gimbal_lock = internal::QuatToEuler(
      internal::Canonical({q.w(), q.x(), q.y(), q.z()}), static_cast<int>(sequence.axis(0)),
      static_cast<int>(sequence.axis(1)), static_cast<int>(sequence.axis(2)), sequence.intrinsic(),
      kGimbalLockTolerance, r.angles.data());
  return r;
}

absl::StatusOr<Quaternion> FromEuler(const EulerSequence& sequence, double a1, double a2,
                                     double a3) {
  if (!std::isfinite(a1) || !std::isfinite(a2) || !std::isfinite(a3)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("euler angles (%g, %g, %g) for sequence '%s': every angle must be finite",
                        a1, a2, a3, sequence.ToString()));
  }
  const internal::Quat q = internal::Canonical(
      internal::EulerToQuat(static_cast<int>(sequence.axis(0)), static_cast<int>(sequence.axis(1)),
                            static_cast<int>(sequence.axis(2)), sequence.intrinsic(), a1, a2, a3));
  return Quaternion::FromUnitWxyzUnchecked(q.w, q.x, q.y, q.z);
}

}  // namespace orient
