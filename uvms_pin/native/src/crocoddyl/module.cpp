// uvms_pin.native._crocoddyl: the compiled Crocoddyl models of a UVMS
// (action_model.hpp, thruster_actuation.hpp), bound with boost::python as Crocoddyl's own
// bindings are, so that they are Crocoddyl models in Python (subclasses of
// crocoddyl.DifferentialActionModelAbstract / ActuationModelAbstract, accepted by
// IntegratedActionModelRK / Euler and every solver) and in C++ (no Python per knot).
// uvms_pin/control/crocoddyl.py builds them from a UVMS.
// eigenpy's headers are needed, not only its converters: they specialize boost::python's
// rvalue storage for Eigen::Ref arguments (without them an Eigen::Ref<const VectorXd>
// argument is read from the wrong storage).
#include <eigenpy/eigenpy.hpp>
#include <boost/python.hpp>

#include <crocoddyl/config.hpp>
#include <pinocchio/config.hpp>

#include "action_model.hpp"
#include "core_from_python.hpp"
#include "thruster_actuation.hpp"

namespace bp = boost::python;
using namespace uvms_croc;

namespace {

using ActuationModel = crocoddyl::ActuationModelAbstractTpl<double>;
using Ref = Eigen::Ref<const Eigen::VectorXd>;

std::shared_ptr<DifferentialActionModelUVMS> make_model(
    const bp::dict& arrays, std::shared_ptr<StateMultibody> state,
    std::shared_ptr<ActuationModelAbstract> actuation, std::shared_ptr<CostModelSum> costs) {
  if (!state || !actuation || !costs) throw std::invalid_argument("state, actuation and costs are needed");
  return std::allocate_shared<DifferentialActionModelUVMS>(
      Eigen::aligned_allocator<DifferentialActionModelUVMS>(), core_from_arrays(arrays), state,
      actuation, costs);
}

std::shared_ptr<ActuationModelThrustersUVMS> make_thrusters(
    std::shared_ptr<StateMultibody> state, const bp::list& joints, const Eigen::MatrixXd& wrenches,
    const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  if (!state) throw std::invalid_argument("thruster actuation: state must be a StateMultibody");
  std::vector<int> js;
  for (long k = 0; k < bp::len(joints); ++k) js.push_back(bp::extract<int>(joints[k]));
  return std::allocate_shared<ActuationModelThrustersUVMS>(
      Eigen::aligned_allocator<ActuationModelThrustersUVMS>(), state, js, wrenches, lower, upper);
}

// The Python entries: the model's methods check the sizes and the data's owner (throwing
// std::invalid_argument: a ValueError here) and keep the core's status in the data;
// these raise it (a finite x and u whose dynamics overflow keep calc's infinite cost,
// as a solver sees it). calcDiff runs calc first, so that it never reads another call's
// tau.
DifferentialActionDataUVMS* checked(DifferentialActionModelUVMS& m,
                                    const std::shared_ptr<DADAbstract>& d) {
  if (!m.checkData(d)) throw std::invalid_argument("data was not made by this model's createData()");
  return static_cast<DifferentialActionDataUVMS*>(d.get());
}
void calc(DifferentialActionModelUVMS& m, const std::shared_ptr<DADAbstract>& d, const Ref& x,
          const Ref& u) {
  DifferentialActionDataUVMS* data = checked(m, d);
  m.calc(d, x, u);
  if (data->status != uvms::kNOT_FINITE) check_status(data->status, "calc");
}
void calc_x(DifferentialActionModelUVMS& m, const std::shared_ptr<DADAbstract>& d, const Ref& x) {
  checked(m, d);
  m.calc(d, x);
}
void calc_diff(DifferentialActionModelUVMS& m, const std::shared_ptr<DADAbstract>& d,
               const Ref& x, const Ref& u) {
  DifferentialActionDataUVMS* data = checked(m, d);
  m.calc(d, x, u);
  check_status(data->status, "calcDiff");
  m.calcDiff(d, x, u);
  check_status(data->status, "calcDiff");
}
void calc_diff_x(DifferentialActionModelUVMS& m, const std::shared_ptr<DADAbstract>& d,
                 const Ref& x) {
  checked(m, d);
  m.calc(d, x);
  m.calcDiff(d, x);
}

bool thruster_data_ok(const std::shared_ptr<ActuationDataAbstract>& d) {
  return std::dynamic_pointer_cast<ActuationDataThrustersUVMS>(d) != nullptr;
}
void act_calc(ActuationModelThrustersUVMS& m, const std::shared_ptr<ActuationDataAbstract>& d,
              const Ref& x, const Ref& u) {
  if (!thruster_data_ok(d)) throw std::invalid_argument("data was not made by this actuation");
  if (!x.allFinite() || !u.allFinite()) throw std::invalid_argument("x and u must be finite");
  m.calc(d, x, u);
}
// calc first: calcDiff reads calc's B(q)
void act_calc_diff(ActuationModelThrustersUVMS& m,
                   const std::shared_ptr<ActuationDataAbstract>& d, const Ref& x, const Ref& u) {
  act_calc(m, d, x, u);
  m.calcDiff(d, x, u);
}
void act_commands(ActuationModelThrustersUVMS& m,
                  const std::shared_ptr<ActuationDataAbstract>& d, const Ref& x, const Ref& tau) {
  if (!thruster_data_ok(d)) throw std::invalid_argument("data was not made by this actuation");
  if (!x.allFinite() || !tau.allFinite()) throw std::invalid_argument("x and tau must be finite");
  m.commands(d, x, tau);
}

Eigen::VectorXd quasi_static(DifferentialActionModelUVMS& m, const std::shared_ptr<DADAbstract>& d,
                             const Ref& x, std::size_t maxiter, double tol) {
  DifferentialActionDataUVMS* data = checked(m, d);
  Eigen::VectorXd u(static_cast<long>(m.get_nu()));
  m.quasiStatic(d, u, x, maxiter, tol);
  check_status(data->status, "quasiStatic");
  return u;
}

Eigen::VectorXd disturbance(const DifferentialActionModelUVMS& m) { return m.get_disturbance(); }
Eigen::MatrixXd thruster_matrix(const ActuationDataThrustersUVMS& d) { return d.B; }
Eigen::VectorXd data_tau(const DifferentialActionDataUVMS& d) { return d.tau; }
Eigen::MatrixXd data_minv(const DifferentialActionDataUVMS& d) { return d.Minv; }

}  // namespace

BOOST_PYTHON_MODULE(_crocoddyl) {
  bp::import("crocoddyl");  // its classes (the bases below) registered first
  bp::scope().attr("CROCODDYL_VERSION") = CROCODDYL_VERSION;
  bp::scope().attr("PINOCCHIO_VERSION") = PINOCCHIO_VERSION;

  bp::class_<DifferentialActionModelUVMS, bp::bases<DAMAbstract>,
             std::shared_ptr<DifferentialActionModelUVMS>, boost::noncopyable>(
      "DifferentialActionModelUVMS",
      "Crocoddyl's differential action model of a UVMS with the fluid inside the compiled "
      "recursions (uvms_pin.control.DifferentialActionModelUVMS builds it).",
      bp::no_init)
      .def("__init__", bp::make_constructor(&make_model, bp::default_call_policies(),
                                            (bp::arg("arrays"), bp::arg("state"),
                                             bp::arg("actuation"), bp::arg("costs"))))
      .def("calc", &calc, (bp::arg("self"), bp::arg("data"), bp::arg("x"), bp::arg("u")))
      .def("calc", &calc_x, (bp::arg("self"), bp::arg("data"), bp::arg("x")))
      .def("calcDiff", &calc_diff, (bp::arg("self"), bp::arg("data"), bp::arg("x"), bp::arg("u")))
      .def("calcDiff", &calc_diff_x, (bp::arg("self"), bp::arg("data"), bp::arg("x")))
      .def("createData", &DifferentialActionModelUVMS::createData, bp::arg("self"))
      .def("quasiStatic", &quasi_static,
           (bp::arg("self"), bp::arg("data"), bp::arg("x"), bp::arg("maxiter") = 100,
            bp::arg("tol") = 1e-9),
           "The control that holds x still (a = 0), exactly: S u = h(q, v) - d.")
      .def("checkData", &DifferentialActionModelUVMS::checkData, (bp::arg("self"), bp::arg("data")))
      .add_property("actuation", bp::make_function(&DifferentialActionModelUVMS::get_actuation,
                                                   bp::return_value_policy<bp::return_by_value>()))
      .add_property("costs", bp::make_function(&DifferentialActionModelUVMS::get_costs,
                                               bp::return_value_policy<bp::return_by_value>()))
      .add_property("pinocchio", bp::make_function(&DifferentialActionModelUVMS::get_pinocchio,
                                                   bp::return_internal_reference<>()))
      .add_property("disturbance", &disturbance, &DifferentialActionModelUVMS::set_disturbance,
                    "A constant generalized force d (nv,) added to the actuation's [N, N m].")
      .add_property("center_of_mass", &DifferentialActionModelUVMS::get_center_of_mass,
                    &DifferentialActionModelUVMS::set_center_of_mass,
                    "Whether calc / calcDiff compute the centre of mass and its Jacobian.")
      .add_property("placements_only", &DifferentialActionModelUVMS::get_placements_only,
                    &DifferentialActionModelUVMS::set_placements_only,
                    "Whether the costs read only placements and Jacobians (faster kinematics).");

  bp::class_<DifferentialActionDataUVMS, bp::bases<DADAbstract>,
             std::shared_ptr<DifferentialActionDataUVMS>, boost::noncopyable>(
      "DifferentialActionDataUVMS", "The data of DifferentialActionModelUVMS.", bp::no_init)
      .add_property("pinocchio", bp::make_getter(&DifferentialActionDataUVMS::pinocchio,
                                                 bp::return_internal_reference<>()))
      .add_property("multibody", bp::make_getter(&DifferentialActionDataUVMS::multibody,
                                                 bp::return_internal_reference<>()))
      .add_property("costs", bp::make_getter(&DifferentialActionDataUVMS::costs,
                                             bp::return_value_policy<bp::return_by_value>()))
      .add_property("tau", &data_tau, "The generalized force of the last calc (with d).")
      .add_property("status", bp::make_getter(&DifferentialActionDataUVMS::status),
                    "The compiled core's status of the last call (0: OK; codes.hpp).")
      .add_property("Minv", &data_minv, "M(q)^-1 of the last calcDiff.");

  bp::class_<ActuationModelThrustersUVMS, bp::bases<ActuationModel>,
             std::shared_ptr<ActuationModelThrustersUVMS>, boost::noncopyable>(
      "ActuationModelThrustersUVMS",
      "Thrusters on any link, u = [forces; joint torques], tau = B(q) f + [0; tau_joints].",
      bp::no_init)
      .def("__init__", bp::make_constructor(&make_thrusters, bp::default_call_policies(),
                                            (bp::arg("state"), bp::arg("joints"),
                                             bp::arg("wrenches"), bp::arg("lower"),
                                             bp::arg("upper"))))
      .def("calc", &act_calc, (bp::arg("self"), bp::arg("data"), bp::arg("x"), bp::arg("u")))
      .def("calcDiff", &act_calc_diff,
           (bp::arg("self"), bp::arg("data"), bp::arg("x"), bp::arg("u")))
      .def("commands", &act_commands,
           (bp::arg("self"), bp::arg("data"), bp::arg("x"), bp::arg("tau")))
      .def("createData", &ActuationModelThrustersUVMS::createData, bp::arg("self"))
      .add_property("n_thrusters", &ActuationModelThrustersUVMS::get_n_thrusters)
      .add_property("constant", &ActuationModelThrustersUVMS::is_constant,
                    "Whether B does not depend on q (every thruster on the vehicle joint).");

  bp::class_<ActuationDataThrustersUVMS, bp::bases<ActuationDataAbstract>,
             std::shared_ptr<ActuationDataThrustersUVMS>, boost::noncopyable>(
      "ActuationDataThrustersUVMS", "The data of ActuationModelThrustersUVMS.", bp::no_init)
      .add_property("B", &thruster_matrix, "B(q) of the last calc (nv, n_thrusters).");
}
