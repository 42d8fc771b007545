#include "internal/record.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "absl/strings/str_cat.h"
#include "internal/batch.h"
#include "internal/codec.h"

namespace orient::internal {
namespace {

int Det(const SignedPermutation& c) {
  return c[0] * (c[4] * c[8] - c[5] * c[7]) - c[1] * (c[3] * c[8] - c[5] * c[6]) +
         c[2] * (c[3] * c[7] - c[4] * c[6]);
}

// Row r of a signed permutation as (perm[r], sign[r]): its one non-zero entry.
void ToRows(const SignedPermutation& c, int* perm, double* sign) {
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) {
      if (c[3 * r + k] != 0) perm[r] = k, sign[r] = c[3 * r + k];
    }
  }
}

// The factor that takes an angular rate from one unit to the other.
double UnitFactor(AngleUnit from, AngleUnit to) {
  if (from == to) return 1;
  return to == AngleUnit::kDegrees ? kDegPerRad : kRadPerDeg;
}

std::string Describe(const RecordItem& item, const Spec& spec, size_t index) {
  return absl::StrCat(item.label, " (", ItemKindName(spec.items[index].kind), ":",
                      ItemAxesWord(spec.items[index].axes), ")");
}

ItemPlan PlanItem(const ItemSpec& from, const ItemSpec& to, const ItemSpec* before_from,
                  const ItemSpec* before_to, const FrameChange* change) {
  ItemPlan it;
  it.kind = from.kind;
  it.dim = from.kind == ItemKind::kCovariance6 ? 6 : 3;
  int perm[3] = {0, 1, 2};
  double sign[3] = {1, 1, 1};
  int det = 1;
  if (change != nullptr) {
    const SignedPermutation& c =
        from.axes == ItemAxes::kWorld ? change->world_change() : change->body_change();
    ToRows(c, perm, sign);
    det = Det(c);
  }
  // Axial components map by det(C)·C (docs/conventions.md §8).
  const double axial = InfoOf(from.kind).axial ? det : 1;
  for (int r = 0; r < 3; ++r) {
    it.perm[r] = perm[r];
    it.sign[r] = from.kind == ItemKind::kCovariance6 ? sign[r] : sign[r] * axial;
    it.perm[r + 3] = perm[r] + 3;  // cov6's rotations: like an angvel
    it.sign[r + 3] = sign[r] * axial;
  }
  if (from.kind == ItemKind::kAngularVelocity) it.scale = UnitFactor(from.unit, to.unit);
  if (from.kind == ItemKind::kCovariance && before_from->kind == ItemKind::kAngularVelocity) {
    const double f = UnitFactor(before_from->unit, before_to->unit);
    it.scale = f * f;
  }
  if (from.axes != to.axes) {
    it.reexpress = to.axes == ItemAxes::kWorld ? Reexpress::kToWorld : Reexpress::kToBody;
  }
  it.copy = it.scale == 1 && it.reexpress == Reexpress::kNone;
  for (int r = 0; r < it.dim; ++r) it.copy = it.copy && it.perm[r] == r && it.sign[r] == 1;
  return it;
}

// Element (i, j) of a symmetric n×n matrix read from its upper triangle.
inline double Upper(const double* a, int n, int i, int j) {
  return i <= j ? a[i * n + j] : a[j * n + i];
}

void ConvertVector(const ItemPlan& it, const double* a, const double* r, double* b) {
  if (it.copy) {
    b[0] = a[0], b[1] = a[1], b[2] = a[2];
    return;
  }
  double u[3];
  for (int k = 0; k < 3; ++k) u[k] = it.sign[k] * a[it.perm[k]] * it.scale;
  switch (it.reexpress) {
    case Reexpress::kNone:
      b[0] = u[0], b[1] = u[1], b[2] = u[2];
      return;
    case Reexpress::kToWorld:  // R·u
      for (int k = 0; k < 3; ++k)
        b[k] = r[3 * k] * u[0] + r[3 * k + 1] * u[1] + r[3 * k + 2] * u[2];
      return;
    case Reexpress::kToBody:  // Rᵀ·u
      for (int k = 0; k < 3; ++k) b[k] = r[k] * u[0] + r[3 + k] * u[1] + r[6 + k] * u[2];
      return;
  }
}

// out = M·B·Mᵀ for 3×3 blocks with row strides `bs` and `os`, M = R or Rᵀ.
void Congruence(const double* r, bool transpose, const double* b, int bs, double* out, int os) {
  double m[9];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[3 * i + j] = transpose ? r[3 * j + i] : r[3 * i + j];
  }
  double t[9];  // M·B
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      t[3 * i + j] = m[3 * i] * b[j] + m[3 * i + 1] * b[bs + j] + m[3 * i + 2] * b[2 * bs + j];
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      out[i * os + j] =
          t[3 * i] * m[3 * j] + t[3 * i + 1] * m[3 * j + 1] + t[3 * i + 2] * m[3 * j + 2];
    }
  }
}

void ConvertCovariance(const ItemPlan& it, const double* a, const double* r, double* b) {
  const int n = it.dim;
  double s[36];  // C Σ Cᵀ, scaled, from Σ's upper triangle: exactly symmetric
  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) {
      s[i * n + j] = s[j * n + i] =
          it.sign[i] * it.sign[j] * it.scale * Upper(a, n, it.perm[i], it.perm[j]);
    }
  }
  if (it.reexpress == Reexpress::kNone) {
    std::copy(s, s + n * n, b);
    return;
  }
  const bool transpose = it.reexpress == Reexpress::kToBody;
  for (int bi = 0; bi < n; bi += 3) {
    for (int bj = bi; bj < n; bj += 3) {
      double t[9];
      Congruence(r, transpose, s + bi * n + bj, n, t, 3);
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
          // A diagonal block keeps its upper triangle; the lower blocks mirror the upper.
          const double v = bi == bj && j < i ? t[3 * j + i] : t[3 * i + j];
          b[(bi + i) * n + bj + j] = v;
          b[(bj + j) * n + bi + i] = v;
        }
      }
    }
  }
}

bool CheckCovariance(const double* a, int n, int index, SampleStatus* st) {
  double largest = 0;
  for (int k = 0; k < n * n; ++k) largest = std::max(largest, std::fabs(a[k]));
  if (largest == 0) return true;  // all zero: ROS's "unknown", passed through
  const double tol = kCovarianceTolerance * largest;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double d = std::fabs(a[i * n + j] - a[j * n + i]);
      if (d > tol)
        return Reject(st, SampleError::kCovarianceNotSymmetric, d / largest, index + i * n + j);
    }
  }
  // Σ + tol·I is positive definite (Cholesky succeeds) for every Σ whose eigenvalues are ≥ −tol.
  double l[36];
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) l[i * n + j] = Upper(a, n, i, j) + (i == j ? tol : 0);
  }
  for (int j = 0; j < n; ++j) {
    double d = l[j * n + j];
    for (int k = 0; k < j; ++k) d -= l[j * n + k] * l[j * n + k];
    if (!(d > 0)) {
      return Reject(st, SampleError::kCovarianceNotPositiveSemidefinite, SmallestEigenvalue(a, n),
                    index);
    }
    const double root = std::sqrt(d);
    l[j * n + j] = root;
    for (int i = j + 1; i < n; ++i) {
      double v = l[i * n + j];
      for (int k = 0; k < j; ++k) v -= l[i * n + k] * l[j * n + k];
      l[i * n + j] = v / root;
    }
  }
  return true;
}

}  // namespace

absl::StatusOr<RecordPlan> MakeRecordPlan(const Spec& from, const Spec& to,
                                          const FrameChange* change) {
  auto fail = [&](absl::string_view what) {
    return absl::InvalidArgumentError(absl::StrCat("from spec '", FormatSpec(from),
                                                   "' and to spec '", FormatSpec(to), "' ", what));
  };
  const char kSame[] = "; both sides list the same items in the same order (names may differ)";
  if (from.has_orientation != to.has_orientation) {
    return fail(absl::StrCat("disagree on the orientation: ", from.has_orientation ? "from" : "to",
                             " has one, ", from.has_orientation ? "to" : "from", " has none",
                             kSame));
  }
  for (const ItemSpec& item : from.items) {
    if (item.derived) {
      return fail(absl::StrCat("derive ", ItemKindName(item.kind), ":", ItemAxesWord(item.axes),
                               ":derived on the input side: a derived item is an output, computed "
                               "by a stream; it goes in to alone"));
    }
  }
  size_t converted = to.items.size();
  while (converted > 0 && to.items[converted - 1].derived) --converted;
  if (from.items.size() != converted) {
    return fail(
        absl::StrCat("list ", from.items.size(), " and ", converted, " items after the orientation",
                     converted != to.items.size() ? " (not counting derived items)" : "", kSame));
  }
  const std::vector<RecordItem> in_items = RecordItems(from), out_items = RecordItems(to);
  const size_t first = from.has_orientation ? 1 : 0;
  RecordPlan p;
  p.has_orientation = from.has_orientation;
  p.in_orientation = OrientationValueCount(from);
  p.out_orientation = OrientationValueCount(to);
  p.in_width = ValueCount(from);
  p.out_width = ValueCount(to);
  for (size_t i = 0; i < from.items.size(); ++i) {
    const ItemSpec& f = from.items[i];
    const ItemSpec& t = to.items[i];
    const RecordItem& fi = in_items[first + i];
    const RecordItem& ti = out_items[first + i];
    if (f.kind != t.kind) {
      return fail(absl::StrCat("differ at item ", first + i + 1, ": ", Describe(fi, from, i),
                               " in from, ", Describe(ti, to, i), " in to", kSame));
    }
    if (f.axes != t.axes && !from.has_orientation) {
      return fail(absl::StrCat("re-express ", Describe(fi, from, i), " in ", ItemAxesWord(t.axes),
                               " axes, but the record has no orientation to do it by: keep the "
                               "axes word, or add the orientation to both sides"));
    }
    ItemPlan it = PlanItem(f, t, i > 0 ? &from.items[i - 1] : nullptr,
                           i > 0 ? &to.items[i - 1] : nullptr, change);
    it.in_offset = fi.offset - p.in_orientation;
    it.out_offset = ti.offset - p.out_orientation;
    p.needs_rotation = p.needs_rotation || it.reexpress != Reexpress::kNone;
    p.has_covariance =
        p.has_covariance || f.kind == ItemKind::kCovariance || f.kind == ItemKind::kCovariance6;
    p.items.push_back(it);
  }
  for (size_t i = converted; i < to.items.size(); ++i) {
    DerivedPlan d;
    d.out_offset = out_items[first + i].offset - p.out_orientation;
    d.axes = to.items[i].axes;
    d.scale = UnitFactor(AngleUnit::kRadians, to.items[i].unit);
    p.derived.push_back(d);
  }
  return p;
}

bool CheckItems(const RecordPlan& p, const double* items, SampleStatus* st) {
  const int count = p.in_width - p.in_orientation;
  for (int k = 0; k < count; ++k) {
    if (!std::isfinite(items[k])) {
      return Reject(st, SampleError::kNonFinite, items[k], p.in_orientation + k);
    }
  }
  for (const ItemPlan& it : p.items) {
    if (it.kind != ItemKind::kCovariance && it.kind != ItemKind::kCovariance6) continue;
    const double* a = items + it.in_offset;
    if (a[0] == -1) continue;  // not provided (sensor_msgs/Imu): passed through
    if (!CheckCovariance(a, it.dim, p.in_orientation + it.in_offset, st)) return false;
  }
  return true;
}

void WriteDerived(const RecordPlan& p, const double* omega, const double* r, double* out) {
  for (const DerivedPlan& d : p.derived) {
    double* b = out + d.out_offset;
    for (int k = 0; k < 3; ++k) {
      // World rates: R·ω_body, R the sample's rotation in to's frame.
      const double v = d.axes == ItemAxes::kWorld
                           ? r[3 * k] * omega[0] + r[3 * k + 1] * omega[1] + r[3 * k + 2] * omega[2]
                           : omega[k];
      b[k] = v * d.scale;
    }
  }
}

void ConvertItems(const RecordPlan& p, const double* in, const double* r, double* out,
                  SampleStatus* st) {
  for (const DerivedPlan& d : p.derived) {
    std::fill(out + d.out_offset, out + d.out_offset + 3, std::numeric_limits<double>::quiet_NaN());
  }
  for (const ItemPlan& it : p.items) {
    const double* a = in + it.in_offset;
    double* b = out + it.out_offset;
    if (it.kind == ItemKind::kVector || it.kind == ItemKind::kAngularVelocity) {
      ConvertVector(it, a, r, b);
    } else if (a[0] == -1) {
      std::copy(a, a + it.dim * it.dim, b);
      st->flags |= SampleStatus::kCovarianceNotProvided;
    } else {
      ConvertCovariance(it, a, r, b);
    }
  }
}

template <int W>
void CopyGroupsOf(const double* from, size_t from_stride, int m, double* to, size_t to_stride) {
  for (int l = 0; l < m; ++l) {
    for (int k = 0; k < W; ++k) to[l * to_stride + k] = from[l * from_stride + k];
  }
}

void CopyGroups(int w, const double* from, size_t from_stride, int m, double* to,
                size_t to_stride) {
  switch (w) {
    case 3:
      return CopyGroupsOf<3>(from, from_stride, m, to, to_stride);
    case 4:
      return CopyGroupsOf<4>(from, from_stride, m, to, to_stride);
    case 9:
      return CopyGroupsOf<9>(from, from_stride, m, to, to_stride);
    default:
      for (int l = 0; l < m; ++l) {
        std::copy(from + l * from_stride, from + l * from_stride + w, to + l * to_stride);
      }
  }
}

void CheckItemsTile(const RecordPlan& p, const double* items, size_t stride, int m,
                    SampleStatus* st) {
  // One flat pass over the tile's values (its orientations' too, which cost nothing to look
  // at) tells whether any value is bad. In integers, so that it vectorises: a value is NaN or
  // infinite when its exponent bits are all set, and adding one unit of exponent to those bits
  // alone then carries into bit 63.
  const int count = p.in_width - p.in_orientation;
  const size_t span = (m - 1) * stride + count;
  constexpr uint64_t kExponent = 0x7ff0000000000000, kUnit = 0x0010000000000000;
  uint64_t carry = 0;
  for (size_t k = 0; k < span; ++k) {
    uint64_t bits;
    std::memcpy(&bits, items + k, sizeof bits);
    carry |= (bits & kExponent) + kUnit;
  }
  const bool bad = (carry >> 63) != 0;
  if (!bad && !p.has_covariance) return;
  for (int l = 0; l < m; ++l) {
    if (st[l].ok()) CheckItems(p, items + l * stride, &st[l]);
  }
}

namespace {

// An axis change (and re-expression) of one vector item over a tile: the permutation, signs
// and unit fixed for the loop, R formed from each sample's quaternion when re-expressed.
void VectorTile(const ItemPlan& it, const double* in, size_t is, const QuatTile& t, int m,
                double* out, size_t os) {
  const int p0 = it.perm[0], p1 = it.perm[1], p2 = it.perm[2];
  const double f0 = it.sign[0] * it.scale, f1 = it.sign[1] * it.scale, f2 = it.sign[2] * it.scale;
  const double* a = in + it.in_offset;
  double* b = out + it.out_offset;
  if (it.reexpress == Reexpress::kNone) {
    for (int l = 0; l < m; ++l) {
      const double* v = a + l * is;
      double* o = b + l * os;
      const double u0 = f0 * v[p0], u1 = f1 * v[p1], u2 = f2 * v[p2];
      o[0] = u0, o[1] = u1, o[2] = u2;
    }
    return;
  }
  const bool to_body = it.reexpress == Reexpress::kToBody;
  for (int l = 0; l < m; ++l) {
    const double* v = a + l * is;
    double* o = b + l * os;
    const double u0 = f0 * v[p0], u1 = f1 * v[p1], u2 = f2 * v[p2];
    const double w = t.w[l], x = t.x[l], y = t.y[l], z = t.z[l];
    // R of a unit quaternion, row-major; Rᵀ for world to body.
    const double r00 = 1 - 2 * (y * y + z * z), r11 = 1 - 2 * (x * x + z * z);
    const double r22 = 1 - 2 * (x * x + y * y);
    const double xy = 2 * x * y, xz = 2 * x * z, yz = 2 * y * z;
    const double wx = 2 * w * x, wy = 2 * w * y, wz = 2 * w * z;
    const double r01 = to_body ? xy + wz : xy - wz, r10 = to_body ? xy - wz : xy + wz;
    const double r02 = to_body ? xz - wy : xz + wy, r20 = to_body ? xz + wy : xz - wy;
    const double r12 = to_body ? yz + wx : yz - wx, r21 = to_body ? yz - wx : yz + wx;
    o[0] = r00 * u0 + r01 * u1 + r02 * u2;
    o[1] = r10 * u0 + r11 * u1 + r12 * u2;
    o[2] = r20 * u0 + r21 * u1 + r22 * u2;
  }
}

}  // namespace

void ConvertItemsTile(const RecordPlan& p, const double* in, size_t in_stride, const QuatTile& t,
                      int m, double* out, size_t out_stride, SampleStatus* st) {
  for (const DerivedPlan& d : p.derived) {
    for (int l = 0; l < m; ++l) {
      double* b = out + l * out_stride + d.out_offset;
      b[0] = b[1] = b[2] = std::numeric_limits<double>::quiet_NaN();
    }
  }
  for (const ItemPlan& it : p.items) {
    if (it.kind == ItemKind::kVector || it.kind == ItemKind::kAngularVelocity) {
      VectorTile(it, in, in_stride, t, m, out, out_stride);
      continue;
    }
    for (int l = 0; l < m; ++l) {
      const double* a = in + l * in_stride + it.in_offset;
      double* b = out + l * out_stride + it.out_offset;
      if (a[0] == -1) {
        std::copy(a, a + it.dim * it.dim, b);
        st[l].flags |= SampleStatus::kCovarianceNotProvided;
        continue;
      }
      double r[9];
      if (it.reexpress != Reexpress::kNone) {
        QuatToMatrix({t.w[l], t.x[l], t.y[l], t.z[l]}, r);
      }
      ConvertCovariance(it, a, r, b);
    }
  }
}

double SmallestEigenvalue(const double* m, int n) {
  double a[36];
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) a[i * n + j] = Upper(m, n, i, j);
  }
  for (int sweep = 0; sweep < 64; ++sweep) {
    double off = 0, diag = 0;
    for (int i = 0; i < n; ++i) {
      diag += a[i * n + i] * a[i * n + i];
      for (int j = i + 1; j < n; ++j) off += a[i * n + j] * a[i * n + j];
    }
    if (off <= 1e-32 * diag || off == 0) break;
    for (int p = 0; p < n; ++p) {
      for (int q = p + 1; q < n; ++q) {
        const double apq = a[p * n + q];
        if (apq == 0) continue;
        // The rotation in the (p, q) plane that zeroes a_pq.
        const double theta = (a[q * n + q] - a[p * n + p]) / (2 * apq);
        // hypot is exact but slow; θ² + 1 cannot overflow below 1e150, and beyond it t ≈ 1/2θ.
        const double at = std::fabs(theta);
        const double t =
            at > 1e150 ? 0.5 / theta : (theta >= 0 ? 1.0 : -1.0) / (at + std::sqrt(at * at + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < n; ++k) {
          const double akp = a[k * n + p], akq = a[k * n + q];
          a[k * n + p] = c * akp - s * akq;
          a[k * n + q] = s * akp + c * akq;
        }
        for (int k = 0; k < n; ++k) {
          const double apk = a[p * n + k], aqk = a[q * n + k];
          a[p * n + k] = c * apk - s * aqk;
          a[q * n + k] = s * apk + c * aqk;
        }
      }
    }
  }
  double smallest = a[0];
  for (int i = 1; i < n; ++i) smallest = std::min(smallest, a[i * n + i]);
  return smallest;
}

}  // namespace orient::internal
