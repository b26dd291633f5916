// The plant's held-sample step in C++: the effects on the torque path and a fixed-step integrator around
// Pinocchio's ABA, one call per control sample. The Python path (pinsmc.plant.Plant.hold and
// pinsmc.simulation.integrators) is the reference; this file computes the same numbers to the last bit:
//   * ABA and integrate are the instances compiled in Pinocchio's shared library (the ones the Python
//     bindings call), reached through their exact template arguments;
//   * every vector operation is the element-wise operation numpy performs, in the same order, with no
//     contraction into fused multiply-adds (the build passes -ffp-contract=off).
// Each effect is one small function below; pinsmc/simulation/compiled.py maps each Python effect class to
// one of them and keeps the Python path for a plant with an effect that has none.

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>

#include "pinocchio/algorithm/aba.hpp"
#include "pinocchio/algorithm/joint-configuration.hpp"
#include "pinocchio/multibody.hpp"
#include "pinocchio/serialization.hpp"

namespace nb = nanobind;
using Vector = Eigen::VectorXd;
using ConstRef = Eigen::Ref<const Vector>;

namespace {

struct Effect;
using Apply = Vector (*)(const Effect &, double t, const Vector & q, const Vector & v, const Vector & tau);

// One effect on the torque path, active for start <= t < end [s] (pinsmc.plant.Effect).
struct Effect {
  Apply apply;
  double start, end;
  bool once;         // constant while active and on the actuator: applied once per held sample
  bool on_actuator;  // before friction and disturbance: part of the actuator output
  Vector first, second;  // per-joint parameters (see each function)
  Eigen::Index index = 0;
  double value = 0.0;
  nb::object signal;  // t -> (nv,) array, evaluated by Python (bias, disturbance)

  bool active(double t) const { return start <= t && t < end; }
};

// numpy's maximum and minimum: NaN in either argument gives NaN.
double maximum(double a, double b) { return (std::isnan(a) || a > b) ? a : (std::isnan(b) ? b : (a < b ? b : a)); }
double minimum(double a, double b) { return (std::isnan(a) || a < b) ? a : (std::isnan(b) ? b : (a > b ? b : a)); }

// numpy's sign: -1, 0 (for either zero) or +1; NaN stays NaN.
double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : (x == 0.0 ? 0.0 : x)); }

// Saturation: minimum(maximum(tau, lower), upper); first = lower, second = upper [N m].
Vector saturate(const Effect & e, double, const Vector &, const Vector &, const Vector & tau) {
  Vector out(tau.size());
  for (Eigen::Index i = 0; i < tau.size(); ++i) out[i] = minimum(maximum(tau[i], e.first[i]), e.second[i]);
  return out;
}

// Wiring B and loss of effectiveness Phi: gains * tau; first = the diagonal.
Vector scale(const Effect & e, double, const Vector &, const Vector &, const Vector & tau) {
  return e.first.cwiseProduct(tau);
}

// Stuck actuator: joint `index` delivers `value` [N m].
Vector stick(const Effect & e, double, const Vector &, const Vector &, const Vector & tau) {
  Vector out = tau;
  out[e.index] = e.value;
  return out;
}

// Bias fault and disturbance: tau + signal(t) [N m].
Vector add_signal(const Effect & e, double t, const Vector &, const Vector &, const Vector & tau) {
  Vector offset = nb::cast<Vector>(e.signal(t));
  return tau + offset;
}

// Friction: tau - (viscous * v + coulomb * sign(v)); first = viscous [N m s/rad], second = coulomb [N m].
Vector subtract_friction(const Effect & e, double, const Vector &, const Vector & v, const Vector & tau) {
  Vector out(tau.size());
  for (Eigen::Index i = 0; i < tau.size(); ++i) out[i] = tau[i] - (e.first[i] * v[i] + e.second[i] * sign(v[i]));
  return out;
}

class PlantStep {
public:
  // model_text: pin.Model.saveToString(); integrator: "rk4" or "semi_implicit_euler"; dt [s]; substeps per
  // sample; manifold: advance q with pinocchio's integrate (continuous joints) instead of q + dq.
  PlantStep(const std::string & model_text, const std::string & integrator, double dt, int substeps, bool manifold)
      : h_(dt), substeps_(substeps), manifold_(manifold) {
    model_.loadFromString(model_text);
    data_ = pinocchio::Data(model_);
    if (integrator == "rk4")
      rk4_ = true;
    else if (integrator == "semi_implicit_euler")
      rk4_ = false;
    else
      throw std::invalid_argument("integrator: expected 'rk4' or 'semi_implicit_euler', received '" + integrator +
                                  "'");
    if (substeps < 1) throw std::invalid_argument("substeps: expected at least 1");
  }

  int nq() const { return model_.nq; }
  int nv() const { return model_.nv; }

  void add_saturation(const Vector & lower, const Vector & upper, double start, double end) {
    add(saturate, start, end, true, true).first = lower;
    effects_.back().second = upper;
  }
  void add_gain(const Vector & gains, double start, double end) { add(scale, start, end, true, true).first = gains; }
  void add_stuck(Eigen::Index index, double value, double start, double end) {
    if (index < 0 || index >= model_.nv) throw std::invalid_argument("stuck joint index out of range");
    Effect & e = add(stick, start, end, true, true);
    e.index = index;
    e.value = value;
  }
  void add_signal(nb::object signal, bool on_actuator, double start, double end) {
    add(::add_signal, start, end, false, on_actuator).signal = std::move(signal);
  }
  void add_friction(const Vector & viscous, const Vector & coulomb, double start, double end) {
    add(subtract_friction, start, end, false, false).first = viscous;
    effects_.back().second = coulomb;
  }

  // One control sample held over [t0, t1): the actuator output at t0 and the state after `substeps` steps
  // from (q, v) at t0 (pinsmc.plant.Plant.hold followed by the integrator's steps).
  std::tuple<Vector, Vector, Vector> sample(double t0, double t1, const Vector & q0, const Vector & v0,
                                            const Vector & tau_cmd) {
    check(q0, model_.nq, "q");
    check(v0, model_.nv, "v");
    check(tau_cmd, model_.nv, "tau");
    // The leading effects that are constant while active and do not switch inside (t0, t1) act once.
    Vector tau = tau_cmd;
    std::size_t lead = 0;
    for (; lead < effects_.size(); ++lead) {
      const Effect & e = effects_[lead];
      const bool switches = (t0 < e.start && e.start < t1) || (t0 < e.end && e.end < t1);
      if (!e.once || switches) break;
      if (e.active(t0)) tau = e.apply(e, t0, q0, v0, tau);
    }
    lead_ = lead;
    Vector applied = tau;
    for (std::size_t i = lead; i < effects_.size(); ++i) {
      const Effect & e = effects_[i];
      if (e.on_actuator && e.active(t0)) applied = e.apply(e, t0, q0, v0, applied);
    }
    held_ = std::move(tau);
    Vector q = q0, v = v0;
    for (int i = 0; i < substeps_; ++i) step(t0 + static_cast<double>(i) * h_, q, v);
    return {std::move(applied), std::move(q), std::move(v)};
  }

private:
  Effect & add(Apply apply, double start, double end, bool once, bool on_actuator) {
    Effect e;
    e.apply = apply;
    e.start = start;
    e.end = end;
    e.once = once;
    e.on_actuator = on_actuator;
    effects_.push_back(std::move(e));
    return effects_.back();
  }

  static void check(const Vector & x, int size, const char * name) {
    if (x.size() != size)
      throw std::invalid_argument(std::string(name) + ": expected size " + std::to_string(size) + ", received " +
                                  std::to_string(x.size()));
  }

  // q'' at (t, q, v) under the held command: the remaining effects tested against their windows, then ABA.
  Vector acceleration(double t, const Vector & q, const Vector & v) {
    Vector tau = held_;
    for (std::size_t i = lead_; i < effects_.size(); ++i) {
      const Effect & e = effects_[i];
      if (e.active(t)) tau = e.apply(e, t, q, v, tau);
    }
    return pinocchio::aba<double, 0, pinocchio::JointCollectionDefaultTpl, ConstRef, ConstRef, ConstRef>(
        model_, data_, ConstRef(q), ConstRef(v), ConstRef(tau), pinocchio::Convention::LOCAL);
  }

  Vector advance(const Vector & q, const Vector & dq) const {
    if (!manifold_) return q + dq;
    return pinocchio::integrate<double, 0, pinocchio::JointCollectionDefaultTpl, Vector, Vector>(model_, q, dq);
  }

  // pinsmc.simulation.integrators.rk4 and semi_implicit_euler, operation for operation.
  void step(double t, Vector & q, Vector & v) {
    const double h = h_;
    if (!rk4_) {
      Vector v_next = v + h * acceleration(t, q, v);
      q = advance(q, h * v_next);
      v = std::move(v_next);
      return;
    }
    const double half_h = 0.5 * h, sixth = h / 6.0, squared_sixth = h * h / 6.0;
    const Vector a1 = acceleration(t, q, v);
    const Vector v2 = v + half_h * a1;
    const Vector a2 = acceleration(t + half_h, advance(q, half_h * v), v2);
    const Vector v3 = v + half_h * a2;
    const Vector a3 = acceleration(t + half_h, advance(q, half_h * v2), v3);
    const Vector v4 = v + h * a3;
    const Vector a4 = acceleration(t + h, advance(q, h * v3), v4);
    const Vector a23 = a2 + a3;
    const Vector a123 = a1 + a23;
    const Vector dq = h * v + squared_sixth * a123;
    const Vector a_sum = a123 + a23;
    const Vector dv = sixth * (a_sum + a4);
    q = advance(q, dq);
    v = v + dv;
  }

  pinocchio::Model model_;
  pinocchio::Data data_;
  std::vector<Effect> effects_;
  Vector held_;
  std::size_t lead_ = 0;
  double h_;
  int substeps_;
  bool manifold_;
  bool rk4_ = true;
};

}  // namespace

NB_MODULE(_plant_step, m) {
  m.doc() = "The plant's held-sample step in C++ (see pinsmc.simulation.compiled).";
  m.attr("PINOCCHIO_VERSION") = PINOCCHIO_VERSION;
  nb::class_<PlantStep>(m, "PlantStep")
      .def(nb::init<const std::string &, const std::string &, double, int, bool>(), nb::arg("model_text"),
           nb::arg("integrator"), nb::arg("dt"), nb::arg("substeps"), nb::arg("manifold"))
      .def_prop_ro("nq", &PlantStep::nq)
      .def_prop_ro("nv", &PlantStep::nv)
      .def("add_saturation", &PlantStep::add_saturation, nb::arg("lower"), nb::arg("upper"), nb::arg("start"),
           nb::arg("end"))
      .def("add_gain", &PlantStep::add_gain, nb::arg("gains"), nb::arg("start"), nb::arg("end"))
      .def("add_stuck", &PlantStep::add_stuck, nb::arg("index"), nb::arg("value"), nb::arg("start"), nb::arg("end"))
      .def("add_signal", &PlantStep::add_signal, nb::arg("signal"), nb::arg("on_actuator"), nb::arg("start"),
           nb::arg("end"))
      .def("add_friction", &PlantStep::add_friction, nb::arg("viscous"), nb::arg("coulomb"), nb::arg("start"),
           nb::arg("end"))
      .def("sample", &PlantStep::sample, nb::arg("t0"), nb::arg("t1"), nb::arg("q"), nb::arg("v"), nb::arg("tau"));
}
