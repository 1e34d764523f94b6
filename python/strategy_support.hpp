// Strategies and curricula written in Python (strategies.cpp, curricula.cpp), as runs.cpp hands
// them to a run. Private to python/.
#pragma once

#include "bind_support.hpp"

#include <alm/experiment/resolve.hpp>

#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace alm::python {

/// The first Python exception a strategy raised during a run, kept (with the GIL held) so that
/// alm.run raises it again once the run has stopped.
struct PythonFailure {
  py::object type, value, trace;
  void keep(py::error_already_set& e);
  /// Raises the kept exception, if any (the GIL held).
  void raise_if_any();
};

/// f() with the GIL held, for a run's call into Python code (`who`, a `kind`: strategy or
/// curriculum). A Python exception, or one of the binding's own checks, is kept in `failure` for
/// alm.run to raise again, and leaves the run as a runtime_error with its text (INCOMPLETE
/// records it).
template <class F>
std::invoke_result_t<F> call_python(const std::string& who, const char* kind, PythonFailure& failure, F&& f) {
  py::gil_scoped_acquire gil;
  auto keep_and_throw = [&](const std::string& what) {
    py::error_already_set kept;
    failure.keep(kept);
    throw std::runtime_error(what);
  };
  try {
    return f();
  } catch (py::error_already_set& e) {
    const std::string what = who + ": " + e.what();
    failure.keep(e);
    throw std::runtime_error(what);
  } catch (const py::cast_error& e) {  // a method returned what cannot be read
    const std::string what = who + ": a " + kind + " method returned the wrong type (" + e.what() + ")";
    PyErr_SetString(PyExc_TypeError, what.c_str());
    keep_and_throw(what);
  } catch (const py::builtin_exception& e) {  // the binding's own checks (type_error, value_error)
    const std::string what = who + ": " + e.what();
    e.set_error();
    keep_and_throw(what);
  }
  throw std::logic_error("unreachable");
}

/// "python:NAME" for an alm.Strategy (kind "strategy", which has `step`) or an alm.Curriculum
/// (kind "curriculum", which has `next`) whose name is NAME; TypeError or ValueError otherwise.
std::string python_name(const py::object& o, const char* kind);
/// The run's strategy made from `strategy` (its configure() called with the resolved
/// configuration as a dict); its exceptions kept in `failure`.
experiment::ExplorerFactory python_explorer(py::object strategy, std::shared_ptr<PythonFailure> failure);

/// The same for an alm.Curriculum (its configure() called with the resolved configuration, the
/// family's dimensions and the practice stream's seed).
experiment::CurriculumFactory python_curriculum(py::object curriculum, std::shared_ptr<PythonFailure> failure);

void bind_strategies(py::module_& m);
void bind_curricula(py::module_& m);

}  // namespace alm::python
