// The packed layout of the arrays a Core is built from, written once.
//
// Each row kind is a list of named fields X(name, width) (an X-macro: MuJoCo names a
// packed width once, mjNFLUID, and reads it in one function). From each list come the
// field indices, the widths and offsets (constexpr), the row width, and the Python
// dict uvms_pin.native._core.LAYOUT ({kind: {"fields": {name: (offset, width)},
// "width": w}}) from which uvms_pin/native/packing.py writes the rows by name;
// core_build.hpp reads them back by the same names. Units are those of
// uvms_pin/native/packing.py's docstrings.
#pragma once

#include <array>
#include <cstddef>

namespace uvms {
namespace layout {

// A joint's placement in its parent (or a link's in its joint frame): rotation
// row-major [-] and translation [m].
#define UVMS_PLACEMENT_ROW(X) X(rotation, 9) X(translation, 3)
// A joint's lumped rigid inertia: mass [kg], center of mass [m], the rotational
// inertia about the center Ixx Ixy Ixz Iyy Iyz Izz [kg m^2].
#define UVMS_INERTIA_ROW(X) X(mass, 1) X(lever, 3) X(rotational, 6)
// A joint's fluid constants in its frame J: M_A,J (6x6 row-major), rho g V, rho g V c_B,
// g m, g m c_G (eqs. 40.2, 40.9).
#define UVMS_JOINT_FLUID_ROW(X) \
  X(added_mass, 36) X(buoyancy, 1) X(buoyancy_moment, 3) X(weight, 1) X(weight_moment, 3)
// A drag strip in its joint frame (eqs. 40.3-40.8): point r, direction e, moment arm
// r + (s - 1) p, the projection's alpha and beta, 1/2 rho C_D b, force scale s.
#define UVMS_STRIP_ROW(X) \
  X(point, 3) X(direction, 3) X(moment_arm, 3) X(alpha, 1) X(beta, 1) X(coef, 1) X(scale, 1)
// A closed-form line in its joint frame (hydrodynamics/line_drag.py): n, c x n, a x n,
// the moment's c x n + (s - 1) p x n, the half-length h, k = 1/2 rho C_D b, scale s.
#define UVMS_LINE_ROW(X)                                                                 \
  X(normal, 3) X(center_cross_normal, 3) X(axis_cross_normal, 3) X(moment_center, 3)    \
  X(half_length, 1) X(coef, 1) X(scale, 1)
// A link's damping law (hydrodynamics/damping.py): the link's placement in its joint
// frame, D_L, Q, D_LFS (6x6 row-major each).
#define UVMS_DAMPING_ROW(X) \
  X(rotation, 9) X(translation, 3) X(linear, 36) X(quadratic, 36) X(forward, 36)

// Every row kind: X(kind, LIST).
#define UVMS_ROW_KINDS(X)                                                                 \
  X(placement, UVMS_PLACEMENT_ROW) X(inertia, UVMS_INERTIA_ROW)                           \
  X(joint_fluid, UVMS_JOINT_FLUID_ROW) X(strip, UVMS_STRIP_ROW) X(line, UVMS_LINE_ROW)    \
  X(damping, UVMS_DAMPING_ROW)

struct Field {
  const char* name;
  int offset, width;
};

template <std::size_t N>
constexpr std::array<Field, N> with_offsets(std::array<Field, N> fields) {
  int offset = 0;
  for (auto& f : fields) {
    f.offset = offset;
    offset += f.width;
  }
  return fields;
}

#define UVMS_FIELD_INDEX(name, width) name,
#define UVMS_FIELD_SPEC(name, width) Field{#name, 0, width},
// namespace <kind>: enum Index {fields..., kCount}; fields (name, offset, width);
// kWidth; at(field) its offset.
#define UVMS_DEFINE_ROW(kind, LIST)                                                       \
  namespace kind {                                                                        \
  enum Index : int { LIST(UVMS_FIELD_INDEX) kCount };                                     \
  inline constexpr std::array<Field, kCount> fields = with_offsets<kCount>({{LIST(UVMS_FIELD_SPEC)}}); \
  inline constexpr int kWidth = fields[kCount - 1].offset + fields[kCount - 1].width;     \
  constexpr int at(Index f) { return fields[f].offset; }                                  \
  }
UVMS_ROW_KINDS(UVMS_DEFINE_ROW)
#undef UVMS_DEFINE_ROW
#undef UVMS_FIELD_SPEC
#undef UVMS_FIELD_INDEX

static_assert(strip::kWidth == 13 && line::kWidth == 15 && damping::kWidth == 120 &&
                  joint_fluid::kWidth == 44 && placement::kWidth == 12 && inertia::kWidth == 10,
              "the packed widths of uvms_pin/native/packing.py");

}  // namespace layout
}  // namespace uvms
