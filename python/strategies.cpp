// The `alm` module's strategies written in Python: alm.Strategy subclasses (package/alm/strategy.py)
// run by alm.run as a built-in strategy is, through the same explorer interface
// (alm/explore/explorer.hpp). The run calls the strategy with the GIL held; the strategy sees the
// run's Context through a handle that is valid only during the call, and the control step as a
// Step (copied: the strategy may keep it).
//
// The configuration names such a strategy "python:NAME"; config.toml, trials.csv and
// summary.json record that name, so that the replay, `alm plot` and the tables read the run as
// any other. An exception the strategy raises stops the run (INCOMPLETE says why) and leaves
// alm.run as the same exception.
#include "strategy_support.hpp"

#include <alm/explore/explorer.hpp>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <optional>
#include <stdexcept>
#include <type_traits>

namespace alm::python {

namespace {

using explore::Context;
using explore::Gains;
using explore::Mode;
using explore::Prediction;
using explore::Step;
using explore::TaskKind;

// The run's Context as Python sees it: valid only while the strategy's call lasts.
struct ContextHandle {
  Context* c = nullptr;
  Context& get() const {
    if (!c) throw std::runtime_error("this Context belongs to a strategy call that has returned: use the one each call is given");
    return *c;
  }
};

// Sets the handle for one call and clears it after, however the call ends.
class Lend {
 public:
  Lend(ContextHandle& h, Context& c) : h_(h) { h_.c = &c; }
  ~Lend() { h_.c = nullptr; }
  Lend(const Lend&) = delete;
  Lend& operator=(const Lend&) = delete;

 private:
  ContextHandle& h_;
};

// A Python strategy behind the explorer interface.
class PythonExplorer final : public explore::Explorer {
 public:
  PythonExplorer(py::object strategy, std::string name, std::shared_ptr<PythonFailure> failure)
      : strategy_(std::move(strategy)), name_(std::move(name)), failure_(std::move(failure)) {
    py::gil_scoped_acquire gil;
    handle_ = py::cast(ContextHandle{}, py::return_value_policy::move);
    raw_ = handle_.cast<ContextHandle*>();
    step_ = strategy_.attr("step");
  }
  ~PythonExplorer() override {
    py::gil_scoped_acquire gil;  // the run ends without the GIL: Python's references go with it held
    step_ = py::object();
    handle_ = py::object();
    strategy_ = py::object();
  }

  std::string name() const override { return name_; }
  bool supports(TaskKind k) const override {
    return call([&] { return strategy_.attr("supports")(explore::task_kind_name(k)).cast<bool>(); });
  }
  bool gathers(TaskKind k) const override {
    return call([&] { return strategy_.attr("gathers")(explore::task_kind_name(k)).cast<bool>(); });
  }
  std::optional<explore::Gathered> gather(Context& c) override {
    return call([&]() -> std::optional<explore::Gathered> {
      const Lend lend(*raw_, c);
      const py::object r = strategy_.attr("gather")(handle_);
      if (r.is_none()) return std::nullopt;
      const auto t = r.cast<std::pair<long, bool>>();
      return explore::Gathered{t.first, t.second};
    });
  }
  void begin_trial(Context& c) override {
    call([&] {
      const Lend lend(*raw_, c);
      strategy_.attr("begin_trial")(handle_);
    });
  }
  bool step(Context& c, const Step& s) override {
    return call([&] {
      const Lend lend(*raw_, c);
      const py::object r = step_(handle_, s);
      if (!py::isinstance<py::bool_>(r)) throw py::type_error(name_ + ".step must return True (it acted on the task) or False (it explored), got " + py::repr(r).cast<std::string>());
      return r.cast<bool>();
    });
  }
  bool gives_up() const override {
    return call([&] { return strategy_.attr("gives_up")().cast<bool>(); });
  }
  void end_trial(Context& c, const std::string& end) override {
    call([&] {
      const Lend lend(*raw_, c);
      strategy_.attr("end_trial")(handle_, end);
    });
  }

 private:
  // f() with the GIL held. A Python exception is kept for alm.run to raise again and leaves the
  // run as a runtime_error with its text (INCOMPLETE records it).
  template <class F>
  std::invoke_result_t<F> call(F&& f) const {
    return call_python(name_, "strategy", *failure_, std::forward<F>(f));
  }


  py::object strategy_, step_, handle_;
  ContextHandle* raw_ = nullptr;
  std::string name_;
  std::shared_ptr<PythonFailure> failure_;
};

Eigen::VectorXd vec(const py::handle& o, int n, const char* name) {
  const Array a = real_array(o, name);
  const auto v = vector_arg(a, n, name);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), n);
}

}  // namespace

void PythonFailure::keep(py::error_already_set& e) {
  if (!value) {
    type = e.type();
    value = e.value();
    trace = e.trace();
  }
}

void PythonFailure::raise_if_any() {
  if (!value) return;
  PyErr_Restore(type.release().ptr(), value.release().ptr(), trace.release().ptr());
  throw py::error_already_set();
}

experiment::ExplorerFactory python_explorer(py::object strategy, std::shared_ptr<PythonFailure> failure) {
  return [strategy = std::move(strategy), failure = std::move(failure)](const experiment::Config& resolved) -> std::unique_ptr<explore::Explorer> {
    py::gil_scoped_acquire gil;
    std::string name;
    try {
      // the run's resolved configuration, as config.toml says it, read by Python's own TOML reader
      py::object settings = py::module_::import("tomllib").attr("loads")(resolved.to_toml());
      strategy.attr("configure")(settings);
      name = python_name(strategy, "strategy");
    } catch (py::error_already_set& e) {
      const std::string what = std::string("strategy: ") + e.what();
      failure->keep(e);
      throw std::runtime_error(what);
    }
    return std::make_unique<PythonExplorer>(strategy, name, failure);
  };
}

std::string python_name(const py::object& o, const char* kind) {
  const bool strategy = std::string(kind) == "strategy";
  const char* method = strategy ? "step" : "next";
  const char* type = strategy ? "alm.Strategy" : "alm.Curriculum";
  if (!py::hasattr(o, method) || !py::hasattr(o, "configure"))
    throw py::type_error(std::string(kind) + " must be a " + kind + "'s name (a str) or an " + type + " (it has no " + method + " or configure method)");
  const py::object n = py::getattr(o, "name", py::none());
  const std::string name = explore::kPythonStrategyPrefix + (n.is_none() ? std::string() : py::str(n).cast<std::string>());
  if (!explore::is_python_strategy(name)) throw py::value_error(std::string(kind) + ".name must be a Python identifier (got " + py::repr(n).cast<std::string>() + ")");
  return name;
}

void bind_strategies(py::module_& m) {
  py::enum_<Mode>(m, "Mode", "why a step was taken (steps.csv's mode)")
      .value("initial", Mode::initial)
      .value("controlled", Mode::controlled)
      .value("exploring", Mode::exploring);
  py::enum_<Gains>(m, "Gains", "whether an action comes from the high-gain PID (counted as samples_high_gain)")
      .value("low", Gains::low)
      .value("high", Gains::high);
  py::class_<Prediction>(m, "Prediction", "the learned model's torque at a state and acceleration, with its bound")
      .def_readonly("tau", &Prediction::tau, "(n,) torque, N m or N")
      .def_readonly("conf", &Prediction::conf, "(n,) one sigma of its error, inf where unknown")
      .def_readonly("finite", &Prediction::finite, "every conf is finite");
  py::class_<Step>(m, "Step", "one control step as the task planned it")
      .def_readonly("q", &Step::q, "(n,) position now")
      .def_readonly("qd", &Step::qd, "(n,) velocity now")
      .def_readonly("qdd_desired", &Step::qdd_desired, "(n,) the acceleration the task asks for")
      .def_readonly("error", &Step::error, "(n,) track tasks: desired minus actual position (empty on reach tasks)")
      .def_readonly("error_rate", &Step::error_rate, "(n,) track tasks: desired minus actual velocity (empty on reach tasks)")
      .def_readonly("p", &Step::p, "the model at (q, qd, qdd_desired)")
      .def_readonly("command", &Step::command, "(n,) the task's model-based command (the model's torque, plus low-gain PD on a track task)");
  py::class_<ContextHandle>(m, "Context", "what a strategy may do, valid during the call it is given to")
      .def_property_readonly("task", [](const ContextHandle& h) { return std::string(explore::task_kind_name(h.get().task())); },
                             "'reach' (reach a goal, the plant may be reset) or 'track' (follow one movement)")
      .def_property_readonly("dof", [](const ContextHandle& h) { return h.get().dof(); })
      .def_property_readonly("dt", [](const ContextHandle& h) { return h.get().dt(); }, "the control step, s")
      .def("q", [](const ContextHandle& h) { return h.get().q(); }, "(n,) position now")
      .def("qd", [](const ContextHandle& h) { return h.get().qd(); }, "(n,) velocity now")
      .def(
          "predict",
          [](const ContextHandle& h, const py::object& q, const py::object& qd, const py::object& qdd) -> Prediction {
            Context& c = h.get();
            return c.predict(vec(q, c.dof(), "q"), vec(qd, c.dof(), "qd"), vec(qdd, c.dof(), "qdd"));
          },
          py::arg("q"), py::arg("qd"), py::arg("qdd"), "the model at (q, qd, qdd): a Prediction")
      .def("trusted", [](const ContextHandle& h, const Prediction& p) { return h.get().trusted(p); }, py::arg("p"),
           "whether the bound passes theta on every joint (the run's trust rule)")
      .def(
          "act",
          [](const ContextHandle& h, const py::object& tau, Mode mode, const py::object& qdd_desired, const Prediction* p, Gains gains) {
            Context& c = h.get();
            const Eigen::VectorXd u = vec(tau, c.dof(), "tau");
            const Eigen::VectorXd a = qdd_desired.is_none() ? Eigen::VectorXd() : vec(qdd_desired, c.dof(), "qdd_desired");
            c.act(u, mode, a, p, gains);
          },
          py::arg("tau"), py::arg("mode"), py::arg("qdd_desired") = py::none(), py::arg("p") = py::none(), py::arg("gains") = Gains::low,
          "applies tau for one step, learns what happened and records it (qdd_desired and p, where the model was asked)")
      .def(
          "set_state",
          [](const ContextHandle& h, const py::object& q, const py::object& qd) {
            Context& c = h.get();
            c.set_state(vec(q, c.dof(), "q"), vec(qd, c.dof(), "qd"));
          },
          py::arg("q"), py::arg("qd"), "puts the simulated plant into a state (reach tasks)")
      .def("uniform", [](const ContextHandle& h, double lo, double hi) { return h.get().rng().uniform(lo, hi); }, py::arg("lo") = 0.0,
           py::arg("hi") = 1.0, "a uniform number in [lo, hi) from the run's seeded random numbers")
      .def("normal", [](const ContextHandle& h, double mean, double std) { return h.get().rng().normal(mean, std); }, py::arg("mean") = 0.0,
           py::arg("std") = 1.0, "a normal number from the run's seeded random numbers")
      .def("begin_setpoint", [](const ContextHandle& h) { h.get().begin_setpoint(); }, "starts an exploration episode (steps.csv's setpoint)")
      .def("end_setpoint", [](const ContextHandle& h) { h.get().end_setpoint(); })
      .def("task_learned", [](const ContextHandle& h) { return h.get().task_learned(); },
           "track tasks: scores the model on the movement (thesis eq. 5.2) and says whether it passed the threshold")
      .def("task_range", [](const ContextHandle& h) { return h.get().task_range(); },
           "track tasks: the smallest and largest position of the movement, per joint");
}

}  // namespace alm::python
