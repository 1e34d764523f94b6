// The `alm` module's curricula written in Python: alm.Curriculum subclasses (package/alm/curriculum.py)
// that choose what each trial practises, run by alm.run as a built-in curriculum is, through the
// same interface (alm/experiment/curriculum.hpp). An adaptive one is handed the candidates
// (their points in the family's [0, 1]^dims and their desired states) and a read-only view of the
// model as it is, valid during the call; alm.Random is the library's seeded generator, so that a
// curriculum can draw the same points a built-in one draws.
#include "strategy_support.hpp"

#include <alm/experiment/curriculum.hpp>
#include <alm/explore/rng.hpp>

#include <pybind11/stl.h>

#include <stdexcept>
#include <type_traits>

namespace alm::python {

namespace {

// The model as a curriculum sees it: predictions only, during its call.
struct ModelHandle {
  const learn::Learner* m = nullptr;
  const learn::Learner& get() const {
    if (!m) throw std::runtime_error("this model view belongs to a curriculum call that has returned: use the one each call is given");
    return *m;
  }
};

// A candidate: its point, its desired states as a learner's inputs (q, qd, qdd per row), and the
// samples its movement holds at the control step.
struct PyCandidate {
  std::vector<double> u;
  py::array_t<double> states;
  std::size_t samples = 0;
};

py::array_t<double> states_of(const std::vector<control::TrajectoryPoint>& movement) {
  const auto n = movement.empty() ? 0 : static_cast<py::ssize_t>(movement.front().q.size());
  py::array_t<double> a({static_cast<py::ssize_t>(movement.size()), 3 * n});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t t = 0; t < movement.size(); ++t) {
    const auto& p = movement[t];
    for (py::ssize_t j = 0; j < n; ++j) {
      w(static_cast<py::ssize_t>(t), j) = p.q[j];
      w(static_cast<py::ssize_t>(t), n + j) = p.qd[j];
      w(static_cast<py::ssize_t>(t), 2 * n + j) = p.qdd[j];
    }
  }
  return a;
}

class PythonCurriculum final : public experiment::Curriculum {
 public:
  PythonCurriculum(py::object c, std::string name, std::shared_ptr<PythonFailure> failure)
      : c_(std::move(c)), name_(std::move(name)), failure_(std::move(failure)) {
    py::gil_scoped_acquire gil;
    adaptive_ = py::bool_(c_.attr("adaptive"));
    model_ = py::cast(ModelHandle{}, py::return_value_policy::move);
    raw_ = model_.cast<ModelHandle*>();
  }
  ~PythonCurriculum() override {
    py::gil_scoped_acquire gil;
    model_ = py::object();
    c_ = py::object();
  }
  std::string name() const override { return name_; }
  bool adaptive() const override { return adaptive_; }
  std::vector<double> next(int trial) override {
    return call([&] {
      const py::object u = c_.attr("next")(trial);
      if (u.is_none()) return std::vector<double>{};
      const Array a = real_array(u, (name_ + ".next").c_str());
      return std::vector<double>(a.data(), a.data() + a.size());
    });
  }
  experiment::Choice choose(const std::vector<experiment::Candidate>& candidates, const learn::Learner& model) override {
    return call([&] {
      py::list cands;
      for (const auto& c : candidates) cands.append(PyCandidate{c.u, states_of(c.movement), c.samples});
      raw_->m = &model;
      struct Clear {
        ModelHandle* h;
        ~Clear() { h->m = nullptr; }
      } clear{raw_};
      const py::object r = c_.attr("choose")(cands, model_);
      experiment::Choice choice;
      std::vector<double> scores;
      if (py::isinstance<py::tuple>(r) && py::len(r) == 2) {
        choice.index = r.cast<py::tuple>()[0].cast<std::size_t>();
        scores = r.cast<py::tuple>()[1].cast<std::vector<double>>();
        if (scores.size() != candidates.size())
          throw py::value_error(name_ + ".choose gave " + std::to_string(scores.size()) + " scores for " + std::to_string(candidates.size()) + " candidates");
      } else {
        choice.index = r.cast<std::size_t>();
      }
      if (choice.index >= candidates.size())
        throw py::value_error(name_ + ".choose chose candidate " + std::to_string(choice.index) + " of " + std::to_string(candidates.size()));
      if (scores.empty()) {
        scores.assign(candidates.size(), 0.0);
        scores[choice.index] = 1.0;
      }
      choice.scores = std::move(scores);
      return choice;
    });
  }
  void practised(double error) override {
    call([&] { c_.attr("practised")(error); });
  }

 private:
  template <class F>
  std::invoke_result_t<F> call(F&& f) const {
    return call_python(name_, "curriculum", *failure_, std::forward<F>(f));
  }


  py::object c_, model_;
  ModelHandle* raw_ = nullptr;
  std::string name_;
  std::shared_ptr<PythonFailure> failure_;
  bool adaptive_ = false;
};

py::tuple predict_rows(const learn::Learner& m, const py::object& X_in) {
  const Array X = real_array(X_in, "X");
  const py::ssize_t n_in = m.n_in(), n_out = m.n_out();
  if (X.ndim() != 2 || X.shape(1) != n_in) throw py::value_error("X must have shape (N, " + std::to_string(n_in) + ")");
  const py::ssize_t rows = X.shape(0);
  py::array_t<double> Y({rows, n_out}), C({rows, n_out});
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < rows; ++i)
      m.predict(std::span<const double>(X.data() + i * n_in, static_cast<std::size_t>(n_in)),
                std::span<double>(Y.mutable_data() + i * n_out, static_cast<std::size_t>(n_out)),
                std::span<double>(C.mutable_data() + i * n_out, static_cast<std::size_t>(n_out)));
  }
  return py::make_tuple(Y, C);
}

}  // namespace

experiment::CurriculumFactory python_curriculum(py::object curriculum, std::shared_ptr<PythonFailure> failure) {
  return [curriculum = std::move(curriculum), failure = std::move(failure)](const experiment::Config& resolved,
                                                                             std::size_t dims) -> std::unique_ptr<experiment::Curriculum> {
    py::gil_scoped_acquire gil;
    std::string name;
    try {
      py::object settings = py::module_::import("tomllib").attr("loads")(resolved.to_toml());
      curriculum.attr("configure")(settings, dims, experiment::practice_stream_seed(resolved.spec()));
      name = python_name(curriculum, "curriculum");
    } catch (py::error_already_set& e) {
      const std::string what = std::string("curriculum: ") + e.what();
      failure->keep(e);
      throw std::runtime_error(what);
    }
    return std::make_unique<PythonCurriculum>(curriculum, name, failure);
  };
}

void bind_curricula(py::module_& m) {
  py::class_<explore::Rng>(m, "Random",
                           "the library's seeded random numbers (mt19937_64 with its distributions written out): the same seed gives the same "
                           "numbers on every machine, and the numbers the built-in curricula and strategies draw")
      .def(py::init<std::uint64_t>(), py::arg("seed"))
      .def("uniform", [](explore::Rng& r, double lo, double hi) { return r.uniform(lo, hi); }, py::arg("lo") = 0.0, py::arg("hi") = 1.0,
           "uniform in [lo, hi)")
      .def("normal", &explore::Rng::normal, py::arg("mean") = 0.0, py::arg("std") = 1.0, "normal (Box-Muller, one value a call)");
  py::class_<PyCandidate>(m, "Candidate", "a member an adaptive curriculum may choose")
      .def_readonly("u", &PyCandidate::u, "its point in the family's [0, 1]^dims")
      .def_readonly("states", &PyCandidate::states, "(T, 3n) its desired states as the model's inputs: q, qd, qdd per row (a preview's, T of them)")
      .def_readonly("samples", &PyCandidate::samples, "the samples its movement holds at the control step");
  py::class_<ModelHandle>(m, "ModelView", "the model as it is, read-only, during a curriculum's call")
      .def_property_readonly("n_in", [](const ModelHandle& h) { return h.get().n_in(); })
      .def_property_readonly("n_out", [](const ModelHandle& h) { return h.get().n_out(); })
      .def_property_readonly("kind", [](const ModelHandle& h) { return h.get().kind(); }, "'lwpr' or 'ssgp'")
      .def(
          "predict",
          [](const ModelHandle& h, const py::object& x) {
            const learn::Learner& l = h.get();
            const Array a = real_array(x, "x");
            const auto v = vector_arg(a, l.n_in(), "x");
            std::vector<double> y(static_cast<std::size_t>(l.n_out())), c(y.size());
            l.predict(v, y, c);
            return py::make_tuple(py::array_t<double>(static_cast<py::ssize_t>(y.size()), y.data()), py::array_t<double>(static_cast<py::ssize_t>(c.size()), c.data()));
          },
          py::arg("x"), "(tau, conf) at one input (q, qd, qdd); conf = inf where the model has no bound")
      .def("predict_batch", [](const ModelHandle& h, const py::object& X) { return predict_rows(h.get(), X); }, py::arg("X"),
           "(Y, C) at the rows of X (N, n_in): the same numbers as predict, row by row");
}

}  // namespace alm::python
