// Frames: what the world and body axes point at, presets, and the change between frames.
//
//   ORIENT_ASSIGN_OR_RETURN(Frame ned, Frame::Parse("ned"));        // or "NED/FRD"
//   ORIENT_ASSIGN_OR_RETURN(Frame ros, Frame::Parse("ENU/FLU"));
//   ORIENT_ASSIGN_OR_RETURN(FrameChange c, FrameChange::Create(ned, ros));
//   Quaternion q_ros = c.Apply(q_ned);   // identity in ned -> yaw +90° in ros
//
// Conventions (docs/conventions.md §5):
//  - A triad is three letters saying what +x, +y, +z point at, from F B L R U D (forward,
//    back, left, right, up, down); the world triad may use the compass aliases N S E W for
//    F B R L. Each triad takes one letter from each pair F/B, L/R, U/D and may be left-handed.
//  - Directions are read in one right-handed reference F, L, U (forward, left, up), so the
//    matrix T of a triad has as columns the reference coordinates of its +x, +y, +z, and a
//    vector's coordinates change as v_ref = T·v_triad.
//  - From frame a to frame b: C_w = T_w,bᵀ·T_w,a, C_b = T_b,bᵀ·T_b,a, and R_b = C_w·R_a·C_bᵀ.
//  - A frame's world and body triads must have the same handedness (a rotation between a
//    right- and a left-handed triad would be a reflection), so det C_w = det C_b and R_b is
//    always proper. Quaternions change exactly: v' = det(C)·C·v, w unchanged, for the
//    body change, then a product with the quaternion of the proper rotation C_w·C_bᵀ.
#ifndef ORIENT_CORE_FRAMES_H_
#define ORIENT_CORE_FRAMES_H_

#include <array>
#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "orient/core/quaternion.h"

namespace orient {

enum class Direction : uint8_t { kForward, kBack, kLeft, kRight, kUp, kDown };

// A signed permutation matrix, row-major, entries in {−1, 0, +1}.
using SignedPermutation = std::array<int, 9>;

class Triad {
 public:
  // Parses three letters (uppercase). `world` allows the compass aliases N S E W.
  // Errors (kInvalidArgument) name the triad and the offending letter or the repeated pair.
  static absl::StatusOr<Triad> Parse(absl::string_view letters, bool world);

  // The letters as given ("NED"; compass aliases kept).
  const std::string& letters() const { return letters_; }
  Direction direction(int axis) const { return axes_[axis]; }
  // T: columns are the reference (F, L, U) coordinates of +x, +y, +z.
  SignedPermutation Matrix() const;
  // +1 right-handed, −1 left-handed.
  int Handedness() const;

 private:
  Triad(std::string letters, std::array<Direction, 3> axes)
      : letters_(std::move(letters)), axes_(axes) {}

  std::string letters_;
  std::array<Direction, 3> axes_;
};

class Frame {
 public:
  // Parses "PRESET" (lowercase name) or "WORLD/BODY" (two triads). Errors (kInvalidArgument)
  // name the unknown preset, the bad letter, or a world and body of different handedness.
  static absl::StatusOr<Frame> Parse(absl::string_view text);
  // The preset of that name (Presets()). Errors (kInvalidArgument) name the unknown name, and
  // say so when it is triads instead.
  static absl::StatusOr<Frame> FromPreset(absl::string_view name);
  // Builds a frame from its two triads (same rule on handedness).
  static absl::StatusOr<Frame> FromTriads(const Triad& world, const Triad& body);

  const Triad& world() const { return world_; }
  const Triad& body() const { return body_; }
  // The preset's name when the frame was given as a preset, else empty.
  const std::string& preset() const { return preset_; }
  // The preset's name, or "WORLD/BODY".
  std::string ToString() const;

 private:
  Frame(Triad world, Triad body, std::string preset)
      : world_(std::move(world)), body_(std::move(body)), preset_(std::move(preset)) {}

  Triad world_;
  Triad body_;
  std::string preset_;
};

struct PresetInfo {
  const char* name;     // "ros"
  const char* world;    // "ENU"
  const char* body;     // "FLU"
  const char* used_by;  // "ROS REP 103"
};

// Every preset of docs/conventions.md §5, in the order of its table.
absl::Span<const PresetInfo> Presets();

// A letter a triad may use: what the axis points at.
struct FrameLetterInfo {
  char letter;          // uppercase: F B L R U D, or the world-only compass aliases N S E W
  Direction direction;  // N S E W are F B R L
  const char* meaning;  // "forward", …, "north (= forward)"
  bool world_only;      // N S E W
};

// Every letter, the six directions first; Triad::Parse reads this table.
absl::Span<const FrameLetterInfo> FrameLetters();

// The change of an orientation from one frame to another.
class FrameChange {
 public:
  static absl::StatusOr<FrameChange> Create(const Frame& from, const Frame& to);

  // Returns q_b for q_a (both active body-to-world in their frames), with the canonical sign
  // rule left to the caller.
  Quaternion Apply(const Quaternion& q_a) const;

  const SignedPermutation& world_change() const { return c_world_; }  // C_w
  const SignedPermutation& body_change() const { return c_body_; }    // C_b
  bool is_identity() const { return identity_; }

  // The change in the form Apply uses, for the batch kernels: the vector part becomes
  // u[r] = sign[r]·v[perm[r]] (that is det·C_b·v), then q_b = d ⊗ (w, u).
  struct Exact {
    int perm[3] = {0, 1, 2};
    double sign[3] = {1, 1, 1};
    Quaternion d;  // quaternion of the proper rotation D = C_w·C_bᵀ
    bool d_identity = true;
  };
  const Exact& exact() const { return exact_; }

 private:
  FrameChange() = default;

  SignedPermutation c_world_{};
  SignedPermutation c_body_{};
  int det_ = 1;  // det C_w = det C_b
  Exact exact_;
  bool identity_ = true;
};

}  // namespace orient

#endif  // ORIENT_CORE_FRAMES_H_
