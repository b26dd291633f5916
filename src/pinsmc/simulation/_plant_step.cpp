// The plant's held-sample step in C++: the effects on the torque path and a fixed-step integrator around
// Pinocchio's ABA, one call per control sample. The Python path (pinsmc.plant.Plant.hold and
// pinsmc.simulation.integrators) is the reference; this file computes the same numbers to the last bit:
//   * ABA is the instance compiled in Pinocchio's shared library, reached through its exact template
//     arguments; integrate (continuous joints) is compiled here from Pinocchio's headers, and the tests
//     compare both with the Python path's to the last bit;
//   * every vector operation is the element-wise operation numpy performs, in the same order, with no
//     contraction into fused multiply-adds (the build passes -ffp-contract=off).
// Each effect is one small function below; pinsmc/simulation/compiled.py maps each Python effect class to
// one of them and keeps the Python path for a plant with an effect that has none.

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>

// numpy's C API for the arrays of the per-sample call: nanobind's own array conversion (the DLPack protocol, an
// Eigen copy each way) costs several times the four ABA calls of a sample.
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include "pinocchio/algorithm/aba.hpp"
#include "pinocchio/algorithm/joint-configuration.hpp"
#include "pinocchio/multibody.hpp"
#include "pinocchio/serialization.hpp"

namespace nb = nanobind;
using Vector = Eigen::VectorXd;
using ConstRef = Eigen::Ref<const Vector>;
using Map = Eigen::Map<Vector>;
using ConstMap = Eigen::Map<const Vector>;

namespace {

// A 1-D float64 array of `size` elements from `object` (an array of that kind passes through without a copy;
// anything else numpy converts as np.asarray(object, float) would). Raises ValueError naming `name`.
nb::object as_vector(nb::handle object, npy_intp size, const char * name) {
  PyObject * array = PyArray_FROMANY(object.ptr(), NPY_DOUBLE, 0, 0, NPY_ARRAY_IN_ARRAY);
  if (array == nullptr) throw nb::python_error();
  nb::object owned = nb::steal(array);
  PyArrayObject * a = reinterpret_cast<PyArrayObject *>(array);
  if (PyArray_NDIM(a) != 1 || PyArray_DIM(a, 0) != size) {
    std::string shape;
    for (int i = 0; i < PyArray_NDIM(a); ++i) shape += std::to_string(PyArray_DIM(a, i)) + (i + 1 < PyArray_NDIM(a) ? ", " : "");
    throw nb::value_error((std::string(name) + ": expected size " + std::to_string(size) + ", received " +
                           (PyArray_NDIM(a) == 1 ? std::to_string(PyArray_DIM(a, 0)) : "shape (" + shape + ")"))
                              .c_str());
  }
  return owned;
}

const double * data(const nb::object & array) {
  return static_cast<const double *>(PyArray_DATA(reinterpret_cast<PyArrayObject *>(array.ptr())));
}

// A new (size,) float64 numpy array holding `values`.
nb::object new_array(const Vector & values) {
  npy_intp size = values.size();
  PyObject * array = PyArray_SimpleNew(1, &size, NPY_DOUBLE);
  if (array == nullptr) throw nb::python_error();
  std::memcpy(PyArray_DATA(reinterpret_cast<PyArrayObject *>(array)), values.data(),
              static_cast<std::size_t>(size) * sizeof(double));
  return nb::steal(array);
}

// A run's (rows, cols) float64 log array that the step writes rows of: kept alive, its data pointer cached.
struct Rows {
  nb::object array;
  double * data = nullptr;
  npy_intp rows = 0, cols = 0;

  Rows() = default;
  Rows(nb::handle object, npy_intp width, const char * name) {
    PyArrayObject * a = reinterpret_cast<PyArrayObject *>(object.ptr());
    if (!PyArray_Check(object.ptr()) || PyArray_TYPE(a) != NPY_DOUBLE || PyArray_NDIM(a) != 2 ||
        PyArray_DIM(a, 1) != width || !PyArray_IS_C_CONTIGUOUS(a) || !PyArray_ISWRITEABLE(a))
      throw nb::value_error((std::string(name) + ": expected a writeable C-contiguous float64 array of " +
                             std::to_string(width) + " columns")
                                .c_str());
    array = nb::borrow(object);
    data = static_cast<double *>(PyArray_DATA(a));
    rows = PyArray_DIM(a, 0);
    cols = width;
  }

  void write(npy_intp row, const double * values) const {
    std::memmove(data + row * cols, values, static_cast<std::size_t>(cols) * sizeof(double));
  }
};

struct Effect;
using Apply = void (*)(const Effect &, double t, const Vector & v, Vector & tau);

// One effect on the torque path, active for start <= t < end [s] (pinsmc.plant.Effect); it changes tau in place.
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
void saturate(const Effect & e, double, const Vector &, Vector & tau) {
  for (Eigen::Index i = 0; i < tau.size(); ++i) tau[i] = minimum(maximum(tau[i], e.first[i]), e.second[i]);
}

// Wiring B and loss of effectiveness Phi: gains * tau; first = the diagonal.
void scale(const Effect & e, double, const Vector &, Vector & tau) { tau.array() *= e.first.array(); }

// Stuck actuator: joint `index` delivers `value` [N m].
void stick(const Effect & e, double, const Vector &, Vector & tau) { tau[e.index] = e.value; }

// Bias fault and disturbance: tau + signal(t) [N m].
void add_signal(const Effect & e, double t, const Vector &, Vector & tau) {
  nb::object offset = as_vector(e.signal(t), tau.size(), "signal");
  tau += ConstMap(data(offset), tau.size());
}

// Friction: tau - (viscous * v + coulomb * sign(v)); first = viscous [N m s/rad], second = coulomb [N m].
void subtract_friction(const Effect & e, double, const Vector & v, Vector & tau) {
  for (Eigen::Index i = 0; i < tau.size(); ++i) tau[i] = tau[i] - (e.first[i] * v[i] + e.second[i] * sign(v[i]));
}

class PlantStep {
public:
  // model: the model's binary archive (pinocchio.serialization.saveToBinary into a StreamBuffer: the doubles'
  // bytes, and a small fraction of the text archive's cost each way); integrator: "rk4" or
  // "semi_implicit_euler"; dt [s]; substeps per sample; manifold: advance q with pinocchio's integrate
  // (continuous joints) instead of q + dq.
  PlantStep(const nb::bytes & model, const std::string & integrator, double dt, int substeps, bool manifold)
      : h_(dt), substeps_(substeps), manifold_(manifold) {
    boost::asio::streambuf archive;
    archive.sputn(model.c_str(), static_cast<std::streamsize>(model.size()));
    model_.loadFromBinary(archive);
    data_ = pinocchio::Data(model_);
    if (integrator == "rk4")
      rk4_ = true;
    else if (integrator == "semi_implicit_euler")
      rk4_ = false;
    else
      throw std::invalid_argument("integrator: expected 'rk4' or 'semi_implicit_euler', received '" + integrator +
                                  "'");
    if (substeps < 1) throw std::invalid_argument("substeps: expected at least 1");
    for (Vector * work : {&held_, &applied_, &tau_, &v_, &q_stage_, &v2_, &v3_, &v4_, &a1_, &a2_, &a3_, &a23_,
                          &a123_, &dq_})
      work->resize(model_.nv);
    q_.resize(model_.nq);
    q_next_.resize(model_.nq);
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

  // One control sample held over [t0, t1): (tau_applied, q, v), the actuator output at t0 and the state after
  // `substeps` steps from (q, v) at t0 (pinsmc.plant.Plant.hold followed by the integrator's steps), as new
  // arrays.
  nb::tuple sample(double t0, double t1, nb::handle q0, nb::handle v0, nb::handle tau_cmd) {
    const nb::object q_in = as_vector(q0, model_.nq, "q"), v_in = as_vector(v0, model_.nv, "v"),
                     tau_in = as_vector(tau_cmd, model_.nv, "tau");
    return held_sample(t0, t1, data(q_in), data(v_in), data(tau_in));
  }

  // The run's log arrays (pinsmc.simulation.log.Log.compiled_rows): each control sample's commanded and applied
  // torque, and the logged rows' q, v, commanded and applied torque. `sample_logged` writes them.
  void log_into(nb::handle control_tau_cmd, nb::handle control_tau_applied, nb::handle q, nb::handle v,
                nb::handle tau_cmd, nb::handle tau_applied) {
    control_tau_cmd_ = Rows(control_tau_cmd, model_.nv, "control_tau_cmd");
    control_tau_applied_ = Rows(control_tau_applied, model_.nv, "control_tau_applied");
    q_rows_ = Rows(q, model_.nq, "q");
    v_rows_ = Rows(v, model_.nv, "v");
    tau_cmd_rows_ = Rows(tau_cmd, model_.nv, "tau_cmd");
    tau_applied_rows_ = Rows(tau_applied, model_.nv, "tau_applied");
  }

  // `sample`, writing the torques of control sample `index` and, for row >= 0, q, v and the torques of log row
  // `row` into the arrays given to `log_into` (pinsmc.simulation.log.Log.feed and record, for those arrays).
  nb::tuple sample_logged(npy_intp index, npy_intp row, double t0, double t1, nb::handle q0, nb::handle v0,
                          nb::handle tau_cmd) {
    if (control_tau_cmd_.data == nullptr) throw nb::value_error("sample_logged: call log_into first");
    if (index < 0 || index >= control_tau_cmd_.rows || index >= control_tau_applied_.rows)
      throw nb::index_error(("sample index " + std::to_string(index) + " outside the log").c_str());
    if (row >= q_rows_.rows || row >= v_rows_.rows || row >= tau_cmd_rows_.rows || row >= tau_applied_rows_.rows)
      throw nb::index_error(("log row " + std::to_string(row) + " outside the log").c_str());
    const nb::object q_in = as_vector(q0, model_.nq, "q"), v_in = as_vector(v0, model_.nv, "v"),
                     tau_in = as_vector(tau_cmd, model_.nv, "tau");
    const double *q = data(q_in), *v = data(v_in), *tau = data(tau_in);
    control_tau_cmd_.write(index, tau);
    if (row >= 0) {
      q_rows_.write(row, q);
      v_rows_.write(row, v);
      tau_cmd_rows_.write(row, tau);
    }
    nb::tuple out = held_sample(t0, t1, q, v, tau);
    control_tau_applied_.write(index, applied_.data());
    if (row >= 0) tau_applied_rows_.write(row, applied_.data());
    return out;
  }

private:
  nb::tuple held_sample(double t0, double t1, const double * q0, const double * v0, const double * tau_cmd) {
    q_ = ConstMap(q0, model_.nq);
    v_ = ConstMap(v0, model_.nv);
    held_ = ConstMap(tau_cmd, model_.nv);
    // The leading effects that are constant while active and do not switch inside (t0, t1) act once.
    std::size_t lead = 0;
    for (; lead < effects_.size(); ++lead) {
      const Effect & e = effects_[lead];
      const bool switches = (t0 < e.start && e.start < t1) || (t0 < e.end && e.end < t1);
      if (!e.once || switches) break;
      if (e.active(t0)) e.apply(e, t0, v_, held_);
    }
    lead_ = lead;
    applied_ = held_;
    for (std::size_t i = lead; i < effects_.size(); ++i) {
      const Effect & e = effects_[i];
      if (e.on_actuator && e.active(t0)) e.apply(e, t0, v_, applied_);
    }
    nb::object applied = new_array(applied_);
    for (int i = 0; i < substeps_; ++i) step(t0 + static_cast<double>(i) * h_);
    return nb::make_tuple(applied, new_array(q_), new_array(v_));
  }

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

  // q'' at (t, q, v) under the held command into `a`: the remaining effects tested against their windows, then ABA.
  void acceleration(double t, const Vector & q, const Vector & v, Vector & a) {
    const Vector * tau = &held_;
    if (lead_ < effects_.size()) {
      tau_ = held_;
      for (std::size_t i = lead_; i < effects_.size(); ++i) {
        const Effect & e = effects_[i];
        if (e.active(t)) e.apply(e, t, v, tau_);
      }
      tau = &tau_;
    }
    a = pinocchio::aba<double, 0, pinocchio::JointCollectionDefaultTpl, ConstRef, ConstRef, ConstRef>(
        model_, data_, ConstRef(q), ConstRef(v), ConstRef(*tau), pinocchio::Convention::LOCAL);
  }

  // out = q (+) dq: q + dq, or pinocchio's integrate on a manifold (`out` is not `q`).
  template <typename Increment>
  void advance(const Vector & q, const Increment & dq, Vector & out) {
    if (!manifold_) {
      out.noalias() = q + dq;
      return;
    }
    dq_ = dq;
    out = pinocchio::integrate<double, 0, pinocchio::JointCollectionDefaultTpl, Vector, Vector>(model_, q, dq_);
  }

  // pinsmc.simulation.integrators.rk4 and semi_implicit_euler on (q_, v_), operation for operation (each
  // expression below is evaluated element by element, rounding as numpy's array operations do).
  void step(double t) {
    const double h = h_;
    Vector & q = q_;
    Vector & v = v_;
    if (!rk4_) {
      acceleration(t, q, v, a1_);
      v2_.noalias() = v + h * a1_;
      advance(q, h * v2_, q_next_);
      q.swap(q_next_);
      v.swap(v2_);
      return;
    }
    const double half_h = 0.5 * h, sixth = h / 6.0, squared_sixth = h * h / 6.0;
    acceleration(t, q, v, a1_);
    v2_.noalias() = v + half_h * a1_;
    advance(q, half_h * v, q_stage_);
    acceleration(t + half_h, q_stage_, v2_, a2_);
    v3_.noalias() = v + half_h * a2_;
    advance(q, half_h * v2_, q_stage_);
    acceleration(t + half_h, q_stage_, v3_, a3_);
    v4_.noalias() = v + h * a3_;
    advance(q, h * v3_, q_stage_);
    acceleration(t + h, q_stage_, v4_, v2_);  // a4 (v2 is not needed any more)
    a23_.noalias() = a2_ + a3_;
    a123_.noalias() = a1_ + a23_;
    advance(q, h * v + squared_sixth * a123_, q_next_);
    q.swap(q_next_);
    v3_.noalias() = a123_ + a23_;                 // a_sum
    v.noalias() = v + sixth * (v3_ + v2_);         // v + h/6 (a_sum + a4)
  }

  pinocchio::Model model_;
  pinocchio::Data data_;
  std::vector<Effect> effects_;
  // The sample's held command, actuator output and state, and the integrator's work vectors (no allocation per
  // sample outside pinocchio's integrate).
  Vector held_, applied_, tau_, q_, v_, q_next_, q_stage_, v2_, v3_, v4_, a1_, a2_, a3_, a23_, a123_, dq_;
  Rows control_tau_cmd_, control_tau_applied_, q_rows_, v_rows_, tau_cmd_rows_, tau_applied_rows_;
  std::size_t lead_ = 0;
  double h_;
  int substeps_;
  bool manifold_;
  bool rk4_ = true;
};

}  // namespace

NB_MODULE(_plant_step, m) {
  if (_import_array() < 0) {  // an ImportError that says why (numpy older than the one the module was built with)
    nb::python_error error;
    throw std::runtime_error(std::string("numpy's C API did not load: ") + error.what());
  }
  m.doc() = "The plant's held-sample step in C++ (see pinsmc.simulation.compiled).";
  m.attr("PINOCCHIO_VERSION") = PINOCCHIO_VERSION;
  m.attr("INTERFACE") = 2;  // pinsmc.simulation.compiled.INTERFACE: raised with each change of the calls below
  nb::class_<PlantStep>(m, "PlantStep")
      .def(nb::init<const nb::bytes &, const std::string &, double, int, bool>(), nb::arg("model"),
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
      .def("sample", &PlantStep::sample, nb::arg("t0"), nb::arg("t1"), nb::arg("q"), nb::arg("v"), nb::arg("tau"))
      .def("log_into", &PlantStep::log_into, nb::arg("control_tau_cmd"), nb::arg("control_tau_applied"), nb::arg("q"),
           nb::arg("v"), nb::arg("tau_cmd"), nb::arg("tau_applied"))
      .def("sample_logged", &PlantStep::sample_logged, nb::arg("index"), nb::arg("row"), nb::arg("t0"), nb::arg("t1"),
           nb::arg("q"), nb::arg("v"), nb::arg("tau"));
}
