// The Python module uvms_pin.native._core (nanobind): the class Core, the thrust
// allocation, the interface's codes (codes.hpp) as Python enums and the packed layout
// (layout.hpp) as a dict. A thin layer: each method is a Core method (core.hpp)
// bound by def_method (bind.hpp), which reads the arrays and releases the GIL; the
// methods check their arguments' sizes themselves.
#include <cstdint>
#include <utility>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/vector.h>  // the direction cores of replay_sensitivities

#define UVMS_IMPORT_NUMPY  // the one translation unit that imports NumPy's C API table
#include "allocation.hpp"
#include "bind.hpp"
#include "buffer.hpp"
#include "core.hpp"
#include "layout.hpp"
#include "record.hpp"  // Core::rk4_record and record_batch, compiled here with the rest

namespace uvms {
int law_jacobians(const HydroModel<double>& hm, int j, In nu_r, In c_J, In z_J, Out hand,
                  Out ad);  // law_autodiff.cpp
void bind_constrained_step(nanobind::module_& m);  // core_constrained.cpp
}  // namespace uvms

namespace nb = nanobind;
using uvms::Core;
using uvms_bindings::def_function;
using uvms_bindings::def_method;

namespace {

// The constructor's arrays (any layout: nanobind converts them to C-contiguous copies).
using Doubles = nb::ndarray<const double, nb::c_contig, nb::device::cpu>;
using Ints = nb::ndarray<const std::int64_t, nb::c_contig, nb::device::cpu>;

template <typename T, typename Array>
uvms::ArrayView<const T> view(const Array& a) {
  uvms::ArrayView<const T> out;
  out.data = a.data();
  out.ndim = 1;
  out.shape[0] = static_cast<std::ptrdiff_t>(a.size());  // sizes are checked by total
  return out;
}

void init_core(Core* self, const Ints& parents, const Ints& joint_types, const Doubles& axes,
               const Doubles& placements, const Doubles& inertias, const Doubles& armature,
               bool added_mass, bool drag, bool buoyancy, bool gravity, const Doubles& current_W,
               const Doubles& joint_fluid, const Ints& strip_start, const Doubles& strips,
               const Ints& line_start, const Doubles& lines, const Ints& damping_joint,
               const Doubles& damping) {
  const uvms::ModelArrays model{view<std::int64_t>(parents), view<std::int64_t>(joint_types),
                                view<double>(axes),          view<double>(placements),
                                view<double>(inertias),      view<double>(armature)};
  const uvms::FluidArrays fluid{{added_mass, drag, buoyancy, gravity},
                                view<double>(current_W),
                                view<double>(joint_fluid),
                                view<std::int64_t>(strip_start),
                                view<double>(strips),
                                view<std::int64_t>(line_start),
                                view<double>(lines),
                                view<std::int64_t>(damping_joint),
                                view<double>(damping)};
  new (self) Core(model, fluid);
}

// {kind: {"fields": {name: (offset, width)}, "width": w}} of layout.hpp.
nb::dict layout_dict() {
  nb::dict out;
#define UVMS_EXPORT_ROW(kind, LIST)                                                      \
  {                                                                                      \
    nb::dict fields;                                                                     \
    for (const auto& f : uvms::layout::kind::fields)                                     \
      fields[f.name] = nb::make_tuple(f.offset, f.width);                                \
    nb::dict row;                                                                        \
    row["fields"] = fields;                                                              \
    row["width"] = uvms::layout::kind::kWidth;                                           \
    out[#kind] = row;                                                                    \
  }
  UVMS_ROW_KINDS(UVMS_EXPORT_ROW)
#undef UVMS_EXPORT_ROW
  return out;
}

// The laws' Jacobians at joint j of a core (law_autodiff.cpp), for the tests.
int law_jacobians(Core& core, int j, uvms::In nu_r, uvms::In c_J, uvms::In z_J, uvms::Out hand,
                  uvms::Out ad) {
  return uvms::law_jacobians(core.hydro(), j, nu_r, c_J, z_J, hand, ad);
}

void bind_codes(nb::module_& m) {
#define UVMS_VALUE3(name, code, doc) .value(#name, uvms::k##name, doc)
#define UVMS_VALUE(name, code) .value(#name, uvms::k##name)
  nb::enum_<uvms::Status>(m, "Status", nb::is_arithmetic(), "Status codes of the core's calls")
      UVMS_STATUS_CODES(UVMS_VALUE3);
  nb::enum_<uvms::JointType>(m, "JointType", nb::is_arithmetic(),
                             "Pinocchio joint types the core supports (their shortname)")
      UVMS_JOINT_TYPES(UVMS_VALUE);
  nb::enum_<uvms::LimitMode>(m, "LimitMode", nb::is_arithmetic(), "Joint-limit modes")
      UVMS_LIMIT_MODES(UVMS_VALUE);
  nb::enum_<uvms::Term>(m, "Term", nb::is_arithmetic(), "Rows of the per-term forces")
      UVMS_TERMS(UVMS_VALUE);
#undef UVMS_VALUE
#undef UVMS_VALUE3
}

}  // namespace

NB_MODULE(_core, m) {
  m.doc() = "uvms-pin's compiled core: Featherstone's recursions with the fluid inside "
            "(uvms_pin/native/src), one Core per model.";
  if (_import_array() < 0) throw nb::python_error();  // NumPy's C API (buffer.hpp)
  uvms_bindings::g_ndarray_type = nb::module_::import_("numpy").attr("ndarray").inc_ref().ptr();
  // cores cached by their users (functools.cache, module globals) live until the
  // interpreter exits, after nanobind has started to tear down: not leaks
  nb::set_leak_warnings(false);
  m.attr("ABI_VERSION") = 5;
  bind_codes(m);
  m.attr("LAYOUT") = layout_dict();

  nb::class_<Core> core(m, "Core");
  core.def("__init__", &init_core, nb::kw_only(), nb::arg("parents"), nb::arg("joint_types"),
           nb::arg("axes"), nb::arg("placements"), nb::arg("inertias"), nb::arg("armature"),
           nb::arg("added_mass"), nb::arg("drag"), nb::arg("buoyancy"), nb::arg("gravity"),
           nb::arg("current_W"), nb::arg("joint_fluid"), nb::arg("strip_start"),
           nb::arg("strips"), nb::arg("line_start"), nb::arg("lines"),
           nb::arg("damping_joint"), nb::arg("damping"),
           "A core from the packed arrays of uvms_pin/native/packing.py (layout.hpp).");
  core.def_prop_ro("nq", &Core::nq).def_prop_ro("nv", &Core::nv);
  core.def_prop_ro("njoints", &Core::njoints);
  def_method(core, "forward", &Core::forward, "a = M^-1 (tau - h) by ABA into a.");
  def_method(core, "inverse", &Core::inverse, "tau = M a + h by RNEA into tau.");
  def_method(core, "terms", &Core::terms, "RNEA into tau, per-term forces into Q (Term rows).");
  def_method(core, "bias", &Core::bias, "h(q, v) (RNEA at zero acceleration) into h.");
  def_method(core, "mass_matrix", &Core::mass_matrix, "M by CRBA (rigid and/or added).");
  def_method(core, "hybrid", &Core::hybrid, "The hybrid articulated-body algorithm: a, tau.");
  def_method(core, "integrate", &Core::integrate, "q (+) dv (Pinocchio's integrate).");
  def_method(core, "inverse_derivatives", &Core::inverse_derivatives, "dtau/dq, dtau/dv.");
  def_method(core, "terms_derivatives", &Core::terms_derivatives, "d/dq, d/dv per term.");
  def_method(core, "forward_derivatives", &Core::forward_derivatives, "a, da/dq, da/dv, M^-1.");
  def_method(core, "step_derivatives", &Core::step_derivatives, "One RKMK4 step and [A | B].");
  def_method(core, "replay_sensitivities", &Core::replay_sensitivities,
             "A replay with its parameter sensitivities: (status, steps done, rows kept).");
  def_method(core, "forward_batch", &Core::forward_batch, "Forward (or inverse) of rows.");
  def_method(core, "terms_batch", &Core::terms_batch, "M and h of rows.");
  def_method(core, "rk4_run", &Core::rk4_run, "RKMK4 steps in place: (status, steps done).");
  def_method(core, "rk4_record", &Core::rk4_record, "rk4_run keeping the sample states.");
  def_method(core, "record_batch", &Core::record_batch, "The sample quantities of rows.");
  def_method(core, "joint_limit_stop", &Core::joint_limit_stop, "The inelastic joint stop.");
  def_method(core, "rollout", &Core::rollout, "B RK4 runs, every step recorded.");
  uvms::bind_constrained_step(m);
  def_function(m, "allocate", &uvms::allocation::allocate_checked,
               "Thruster forces for a wrench (allocation.hpp, allocate_checked).");
  def_function(m, "_law_jacobians", &law_jacobians,
               "The laws' hand-written Jacobians and their AutoDiffScalar derivatives (tests).");
}
