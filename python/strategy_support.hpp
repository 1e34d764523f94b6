// Strategies and curricula written in Python (strategies.cpp, curricula.cpp), as runs.cpp hands
// them to a run. Private to python/.
#pragma once

#include "bind_support.hpp"

#include <alm/experiment/resolve.hpp>

#include <memory>
#include <string>

namespace alm::python {

/// The first Python exception a strategy raised during a run, kept (with the GIL held) so that
/// alm.run raises it again once the run has stopped.
struct PythonFailure {
  py::object type, value, trace;
  void keep(py::error_already_set& e);
  /// Raises the kept exception, if any (the GIL held).
  void raise_if_any();
};

/// "python:NAME" for an alm.Strategy whose name is NAME; TypeError or ValueError otherwise.
std::string python_strategy_name(const py::object& strategy);
/// The run's strategy made from `strategy` (its configure() called with the resolved
/// configuration as a dict); its exceptions kept in `failure`.
experiment::ExplorerFactory python_explorer(py::object strategy, std::shared_ptr<PythonFailure> failure);

/// The same for an alm.Curriculum (its configure() called with the resolved configuration, the
/// family's dimensions and the practice stream's seed).
std::string python_curriculum_name(const py::object& curriculum);
experiment::CurriculumFactory python_curriculum(py::object curriculum, std::shared_ptr<PythonFailure> failure);

void bind_strategies(py::module_& m);
void bind_curricula(py::module_& m);

}  // namespace alm::python
