// The codes of the compiled core's interface, each list written once (an X-macro, as
// MuJoCo's mjxmacro.h): the C++ enums below are generated from the lists, and
// bindings.cpp binds the same lists as Python enums (nb::enum_: uvms_pin.native
// imports Status, JointType, LimitMode and Term from uvms_pin.native._core, never a
// copy).
#pragma once

namespace uvms {

// Status codes of every call: X(name, value, meaning).
#define UVMS_STATUS_CODES(X)                                                              \
  X(OK, 0, "success")                                                                     \
  X(BAD_STATE, 1, "q or v not finite, or the quaternion not unit to 1e-12")               \
  X(NOT_POSITIVE_DEFINITE, 2, "the mass matrix is not positive-definite")                 \
  X(DIVERGED, 3, "a simulation left the finite or the speed bound")                       \
  X(NOT_FINITE, 4, "finite inputs whose results overflow")                                \
  X(BAD_ARRAY, 5, "an argument is not a C-contiguous array of its type and size")         \
  X(JOINT_LIMIT, 6, "a simulation step ended beyond a joint limit (limit mode ERROR)")    \
  X(STAGE_ROTATION, 7, "a stage of the step derivatives turns the vehicle by >= 2 rad")   \
  X(NOT_CONVERGED, 8, "the contact solver stopped above its tolerance (constrained step)") \
  X(REDUNDANT, 9, "bilateral constraint rows of rank-deficient Jacobian (constrained step)")

// Pinocchio joint types the core rebuilds (core_build.hpp), named by their shortname().
#define UVMS_JOINT_TYPES(X)            \
  X(JointModelFreeFlyer, 0)            \
  X(JointModelRX, 1)                   \
  X(JointModelRY, 2)                   \
  X(JointModelRZ, 3)                   \
  X(JointModelRevoluteUnaligned, 4)    \
  X(JointModelPX, 5)                   \
  X(JointModelPY, 6)                   \
  X(JointModelPZ, 7)                   \
  X(JointModelPrismaticUnaligned, 8)

// Joint-limit modes of the stepper (stepper.hpp, JointLimits).
#define UVMS_LIMIT_MODES(X) X(IGNORE, 0) X(STOP, 1) X(ERROR, 2)

// The rows of the per-term generalized forces (Core::terms, record_batch, the
// derivatives): the fluid's applied terms, then the rigid M_RB a + C_RB v.
#define UVMS_TERMS(X) X(ADDED_MASS, 0) X(DRAG, 1) X(BUOYANCY, 2) X(GRAVITY, 3) X(RIGID, 4)

#define UVMS_ENUM_ENTRY3(name, value, doc) k##name = value,
#define UVMS_ENUM_ENTRY(name, value) k##name = value,
enum Status : int { UVMS_STATUS_CODES(UVMS_ENUM_ENTRY3) };
enum JointType : int { UVMS_JOINT_TYPES(UVMS_ENUM_ENTRY) };
enum LimitMode : int { UVMS_LIMIT_MODES(UVMS_ENUM_ENTRY) };
enum Term : int { UVMS_TERMS(UVMS_ENUM_ENTRY) };
#undef UVMS_ENUM_ENTRY
#undef UVMS_ENUM_ENTRY3

// The fluid's terms are the rows before kRIGID; with it, the rows of Core::terms' Q.
inline constexpr int kFluidTerms = kRIGID;
inline constexpr int kTermRows = kRIGID + 1;

}  // namespace uvms
