#include "orient/core/frames.h"

#include <cmath>
#include <cstdlib>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "internal/kernels.h"
#include "orient/base/status_macros.h"

namespace orient {
namespace {

// Reference coordinates (F, L, U) of a direction.
std::array<int, 3> Vector(Direction d) {
  switch (d) {
    case Direction::kForward:
      return {1, 0, 0};
    case Direction::kBack:
      return {-1, 0, 0};
    case Direction::kLeft:
      return {0, 1, 0};
    case Direction::kRight:
      return {0, -1, 0};
    case Direction::kUp:
      return {0, 0, 1};
    case Direction::kDown:
      return {0, 0, -1};
  }
  return {0, 0, 0};
}

int Pair(Direction d) { return static_cast<int>(d) / 2; }  // 0 F/B, 1 L/R, 2 U/D
const char* PairName(int pair) {
  static const char* const kNames[] = {"forward/back (F/B, N/S)", "left/right (L/R, W/E)",
                                       "up/down (U/D)"};
  return kNames[pair];
}

constexpr FrameLetterInfo kLetters[] = {
    {'F', Direction::kForward, "forward", false},
    {'B', Direction::kBack, "back", false},
    {'L', Direction::kLeft, "left", false},
    {'R', Direction::kRight, "right", false},
    {'U', Direction::kUp, "up", false},
    {'D', Direction::kDown, "down", false},
    {'N', Direction::kForward, "north (= forward)", true},
    {'S', Direction::kBack, "south (= back)", true},
    {'E', Direction::kRight, "east (= right)", true},
    {'W', Direction::kLeft, "west (= left)", true},
};

const FrameLetterInfo* FindLetter(char c) {
  for (const FrameLetterInfo& l : kLetters) {
    if (l.letter == c) return &l;
  }
  return nullptr;
}

// "F B L R U D" for a body, "F B L R U D or N S E W" for a world.
std::string AllowedLetters(bool world) {
  std::string common, compass;
  for (const FrameLetterInfo& l : kLetters) {
    std::string& to = l.world_only ? compass : common;
    absl::StrAppend(&to, to.empty() ? "" : " ", std::string(1, l.letter));
  }
  return world ? absl::StrCat(common, " or ", compass) : common;
}

constexpr PresetInfo kPresets[] = {
    {"ros", "ENU", "FLU", "ROS REP 103"},
    {"ned", "NED", "FRD", "PX4, aerospace"},
    {"ros_optical", "ENU", "RDF", "ROS camera _optical frames, OpenCV cameras"},
    {"unity", "EUN", "RUF", "Unity (left-handed, Y up; +z north as ROS-TCP-Connector)"},
    {"unreal", "NEU", "FRU", "Unreal Engine (left-handed, Z up)"},
    {"direct3d", "EUN", "RUF", "Direct3D classic left-handed axes (x right, y up, z forward)"},
};

// C = T_toᵀ·T_from for two triad matrices (row-major).
SignedPermutation Change(const SignedPermutation& t_from, const SignedPermutation& t_to) {
  SignedPermutation c{};
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col) {
      int sum = 0;
      for (int k = 0; k < 3; ++k) sum += t_to[3 * k + r] * t_from[3 * k + col];
      c[3 * r + col] = sum;
    }
  }
  return c;
}

double SnapCubeComponent(double c) {
  constexpr double kExact[] = {0.0, 0.5, 0.70710678118654752440, 1.0};
  for (double e : kExact) {
    if (std::fabs(std::fabs(c) - e) < 1e-12) return std::copysign(e, c);
  }
  return c;
}

int Det(const SignedPermutation& m) {
  return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
         m[2] * (m[3] * m[7] - m[4] * m[6]);
}

}  // namespace

absl::StatusOr<Triad> Triad::Parse(absl::string_view letters, bool world) {
  const char* side = world ? "world" : "body";
  const std::string allowed = AllowedLetters(world);
  if (letters.size() != 3) {
    return absl::InvalidArgumentError(absl::StrCat(side, " triad '", letters,
                                                   "': expected 3 letters from ", allowed,
                                                   " (what +x, +y, +z point at)"));
  }
  std::array<Direction, 3> axes;
  int seen[3] = {-1, -1, -1};
  for (int i = 0; i < 3; ++i) {
    const char c = letters[i];
    const FrameLetterInfo* letter = FindLetter(c);
    if (letter == nullptr) {
      return absl::InvalidArgumentError(absl::StrCat(side, " triad '", letters, "': letter '",
                                                     std::string(1, c), "' is not one of ", allowed,
                                                     " (uppercase)"));
    }
    if (letter->world_only && !world) {
      return absl::InvalidArgumentError(
          absl::StrCat("body triad '", letters, "': compass letter '", std::string(1, c),
                       "' is for the world triad only; the body uses ", AllowedLetters(false)));
    }
    const Direction d = letter->direction;
    const int pair = Pair(d);
    if (seen[pair] >= 0) {
      return absl::InvalidArgumentError(
          absl::StrCat(side, " triad '", letters, "': '", std::string(1, letters[seen[pair]]),
                       "' and '", std::string(1, c), "' both lie on the ", PairName(pair),
                       " axis; a triad takes one letter from each of F/B, L/R, U/D"));
    }
    seen[pair] = i;
    axes[i] = d;
  }
  return Triad(std::string(letters), axes);
}

SignedPermutation Triad::Matrix() const {
  SignedPermutation t{};
  for (int c = 0; c < 3; ++c) {
    const std::array<int, 3> v = Vector(axes_[c]);
    for (int r = 0; r < 3; ++r) t[3 * r + c] = v[r];
  }
  return t;
}

int Triad::Handedness() const { return Det(Matrix()); }

absl::StatusOr<Frame> Frame::FromTriads(const Triad& world, const Triad& body) {
  if (world.Handedness() != body.Handedness()) {
    auto hand = [](int h) { return h > 0 ? "right-handed" : "left-handed"; };
    return absl::InvalidArgumentError(absl::StrCat(
        "frame '", world.letters(), "/", body.letters(), "': world '", world.letters(), "' is ",
        hand(world.Handedness()), " but body '", body.letters(), "' is ", hand(body.Handedness()),
        "; a rotation cannot take one to the other, so both must have the same handedness"));
  }
  return Frame(world, body, "");
}

absl::StatusOr<Frame> Frame::Parse(absl::string_view text) {
  const size_t slash = text.find('/');
  if (slash != absl::string_view::npos) {
    ORIENT_ASSIGN_OR_RETURN(Triad world, Triad::Parse(text.substr(0, slash), true));
    ORIENT_ASSIGN_OR_RETURN(Triad body, Triad::Parse(text.substr(slash + 1), false));
    return FromTriads(world, body);
  }
  return FromPreset(text);
}

absl::StatusOr<Frame> Frame::FromPreset(absl::string_view name) {
  for (const PresetInfo& p : kPresets) {
    if (name == p.name) {
      ORIENT_ASSIGN_OR_RETURN(Triad world, Triad::Parse(p.world, true));
      ORIENT_ASSIGN_OR_RETURN(Triad body, Triad::Parse(p.body, false));
      ORIENT_ASSIGN_OR_RETURN(Frame f, FromTriads(world, body));
      f.preset_ = p.name;
      return f;
    }
  }
  std::vector<std::string> names;
  for (const PresetInfo& p : kPresets) names.push_back(p.name);
  if (name.find('/') != absl::string_view::npos) {
    return absl::InvalidArgumentError(absl::StrCat(
        "'", name, "' is not a preset name but triads; give them as world and body triads (",
        absl::StrJoin(names, ", "), " are the presets)"));
  }
  return absl::InvalidArgumentError(absl::StrCat("unknown frame '", name, "': expected a preset (",
                                                 absl::StrJoin(names, ", "),
                                                 ") or WORLD/BODY triads such as ENU/FLU"));
}

std::string Frame::ToString() const {
  if (!preset_.empty()) return preset_;
  return absl::StrCat(world_.letters(), "/", body_.letters());
}

absl::Span<const PresetInfo> Presets() { return kPresets; }

absl::Span<const FrameLetterInfo> FrameLetters() { return kLetters; }

absl::StatusOr<FrameChange> FrameChange::Create(const Frame& from, const Frame& to) {
  FrameChange fc;
  fc.c_world_ = Change(from.world().Matrix(), to.world().Matrix());
  fc.c_body_ = Change(from.body().Matrix(), to.body().Matrix());
  fc.det_ = Det(fc.c_body_);
  if (Det(fc.c_world_) != fc.det_) {
    // Unreachable for frames built by Frame's factories (same handedness in each).
    return absl::InternalError("frame change with world and body of different handedness");
  }
  // D = C_w·C_bᵀ, a proper signed permutation.
  SignedPermutation d{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      int sum = 0;
      for (int k = 0; k < 3; ++k) sum += fc.c_world_[3 * r + k] * fc.c_body_[3 * c + k];
      d[3 * r + c] = sum;
    }
  }
  double dm[9];
  for (int i = 0; i < 9; ++i) dm[i] = d[i];
  internal::Quat dq = internal::MatrixToQuat(dm);
  // D is one of the 24 rotations of a cube: its components are 0, ±1/2, ±√½ or ±1 exactly.
  // Snap them, so that e.g. yaw +90° comes out as (√½, 0, 0, √½) with equal digits.
  for (double* c : {&dq.w, &dq.x, &dq.y, &dq.z}) *c = SnapCubeComponent(*c);
  fc.exact_.d = Quaternion::FromUnitWxyzUnchecked(dq.w, dq.x, dq.y, dq.z);
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) {
      if (fc.c_body_[3 * r + k] != 0) {
        fc.exact_.perm[r] = k;
        fc.exact_.sign[r] = fc.c_body_[3 * r + k] * fc.det_;
      }
    }
  }
  const SignedPermutation identity = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  fc.exact_.d_identity = d == identity;
  fc.identity_ = fc.exact_.d_identity && fc.c_body_ == identity;
  return fc;
}

Quaternion FrameChange::Apply(const Quaternion& q_a) const {
  if (identity_) return q_a;
  // C_b·R_a·C_bᵀ: the vector part turns by the proper det·C_b, exactly (a signed
  // permutation); w is unchanged. Then the product with D = C_w·C_bᵀ.
  const double v[3] = {q_a.x(), q_a.y(), q_a.z()};
  const Exact& e = exact_;
  const internal::Quat inner{q_a.w(), e.sign[0] * v[e.perm[0]], e.sign[1] * v[e.perm[1]],
                             e.sign[2] * v[e.perm[2]]};
  if (e.d_identity) return Quaternion::FromUnitWxyzUnchecked(inner.w, inner.x, inner.y, inner.z);
  const internal::Quat out = internal::Mul({e.d.w(), e.d.x(), e.d.y(), e.d.z()}, inner);
  return Quaternion::FromUnitWxyzUnchecked(out.w, out.x, out.y, out.z);
}

}  // namespace orient
