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
  std::vector<int> js;
  for (long k = 0; k < bp::len(joints); ++k) js.push_back(bp::extract<int>(joints[k]));
  return std::allocate_shared<ActuationModelThrustersUVMS>(
      Eigen::aligned_allocator<ActuationModelThrustersUVMS>(), state, js, wrenches, lower, upper);
}

// The Python entries check the data's type (the C++ entries, called by Crocoddyl with the
// data it made, do not).
template <typename Model, typename DataPtr>
void check_data(Model& model, const DataPtr& data) {
  if (!model.checkData(data))
    throw std::invalid_argument("data was not made by this model's createData()");
}
void calc(DifferentialActionModelUVMS& m, const std::shared_ptr<DADAbstract>& d, const Ref& x,
          const Ref& u) {
  check_data(m, d);
  m.calc(d, x, u);
}
void calc_x(DifferentialActionModelUVMS& m, const std::shared_ptr<DADAbstract>& d, const Ref& x) {
  check_data(m, d);
  m.calc(d, x);
}
void calc_diff(DifferentialActionModelUVMS& m, const std::shared_ptr<DADAbstract>& d,
               const Ref& x, const Ref& u) {
  check_data(m, d);
  m.calcDiff(d, x, u);
}
void calc_diff_x(DifferentialActionModelUVMS& m, const std::shared_ptr<DADAbstract>& d,
                 const Ref& x) {
  check_data(m, d);
  m.calcDiff(d, x);
}

bool thruster_data_ok(const std::shared_ptr<ActuationDataAbstract>& d) {
  return std::dynamic_pointer_cast<ActuationDataThrustersUVMS>(d) != nullptr;
}
void act_calc(ActuationModelThrustersUVMS& m, const std::shared_ptr<ActuationDataAbstract>& d,
              const Ref& x, const Ref& u) {
  if (!thruster_data_ok(d)) throw std::invalid_argument("data was not made by this actuation");
  m.calc(d, x, u);
}
void act_calc_diff(ActuationModelThrustersUVMS& m,
                   const std::shared_ptr<ActuationDataAbstract>& d, const Ref& x, const Ref& u) {
  if (!thruster_data_ok(d)) throw std::invalid_argument("data was not made by this actuation");
  m.calcDiff(d, x, u);
}
void act_commands(ActuationModelThrustersUVMS& m,
                  const std::shared_ptr<ActuationDataAbstract>& d, const Ref& x, const Ref& tau) {
  if (!thruster_data_ok(d)) throw std::invalid_argument("data was not made by this actuation");
  m.commands(d, x, tau);
}

Eigen::VectorXd quasi_static(DifferentialActionModelUVMS& m, const std::shared_ptr<DADAbstract>& d,
                             const Ref& x, std::size_t maxiter, double tol) {
  check_data(m, d);
  Eigen::VectorXd u(static_cast<long>(m.get_nu()));
  m.quasiStatic(d, u, x, maxiter, tol);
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
                    "A constant generalized force d (nv,) added to the actuation's [N, N m].");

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
