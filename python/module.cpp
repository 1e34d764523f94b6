// The `alm` Python module: the LWPR learner and experiment runs, on NumPy arrays.
//
//   import alm
//   m = alm.Lwpr(2, 1, init_D=50, init_alpha=250, w_gen=0.2)
//   m.update(x, y)                 # one sample: x (n_in,), y (n_out,); returns the prediction before
//   y, conf = m.predict(x)         # (n_out,), (n_out,); conf = inf where no trusted field is active
//   Y, C = m.predict_batch(X)      # X (N, n_in) -> (N, n_out), (N, n_out)
//   m.update_batch(X, Y)           # rows in order
//   y, J = m.jacobian(x)           # J (n_out, n_in); m.jacobian(x, with_conf=True) adds conf, dconf/dx
//   m.save(path); alm.Lwpr.load(path)   # ALM or reference XML (by content)
//   m.fields(out)                  # [{centre, metric, pls_dim, n_data, trustworthy}, ...]
//   m.diagnostics()                # {rejected_updates, conf_scale, mean_y, var_y}
//   summary, steps = alm.run("configs/particle.toml", out_dir="runs/x", seed=3)
//
// Misuse (wrong shapes, NaN, unknown parameters, unreadable files) raises ValueError or
// RuntimeError with the library's message; nothing is left half-changed.
#include <alm/experiment/config.hpp>
#include <alm/experiment/run.hpp>
#include <alm/io/atomic_file.hpp>
#include <alm/lwpr.hpp>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <mutex>
#include <shared_mutex>
#include <sstream>

namespace py = pybind11;
using alm::lwpr::Model;
using alm::lwpr::Params;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// NumPy arrays and sequences of real numbers (bool, int, float) as C-contiguous doubles. Complex
// numbers, strings and objects are refused: a forced cast would drop imaginary parts and parse
// strings.
Array real_array(const py::handle& o, const char* name) {
  py::array a = py::array::ensure(o);
  if (!a) throw py::value_error(std::string(name) + " must be an array of numbers");
  const char kind = a.dtype().kind();
  if (kind != 'b' && kind != 'i' && kind != 'u' && kind != 'f') {
    throw py::value_error(std::string(name) + " must hold real numbers (got dtype " + py::str(a.dtype()).cast<std::string>() + ")");
  }
  return Array::ensure(a);
}

std::string as_param_text(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "1" : "0";
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)) {
    double d = 0;
    try {
      d = v.cast<double>();
    } catch (...) {  // an int beyond a double's range: cast_error or OverflowError
      throw py::value_error(py::repr(v).cast<std::string>().substr(0, 40) + " is not a number a double can hold");
    }
    std::ostringstream o;
    o.precision(17);
    o << d;
    return o.str();
  }
  // sequences and arrays of real numbers
  const Array a = real_array(v, "a parameter value");
  std::ostringstream o;
  o.precision(17);
  for (py::ssize_t i = 0; i < a.size(); ++i) o << (i ? "," : "") << a.data()[i];
  return o.str();
}

// A 1-D view of exactly n doubles, or ValueError naming the argument.
std::span<const double> vector_arg(const Array& a, int n, const char* name) {
  if (a.ndim() != 1 || a.shape(0) != n) {
    throw py::value_error(std::string(name) + " must have shape (" + std::to_string(n) + ",), got " + std::to_string(a.ndim()) + "-D with " +
                          std::to_string(a.size()) + " entries");
  }
  return {a.data(), static_cast<std::size_t>(n)};
}

void matrix_arg(const Array& a, int cols, const char* name) {
  if (a.ndim() != 2 || a.shape(1) != cols) {
    throw py::value_error(std::string(name) + " must have shape (N, " + std::to_string(cols) + ")");
  }
}

// The model behind a reader-writer lock. The C++ contract (alm/lwpr.hpp) is that const calls may
// run at once and update() needs exclusive access; Python threads reach the model at the same
// time because the batch calls release the GIL. So every call takes the lock, with the GIL
// released while it waits and works (no Python object is touched then), and builds its Python
// results afterwards: updates exclude everything, predictions and inspection share.
class PyLwpr {
 private:
  // f() under the shared (reading) or exclusive (writing) lock, with the GIL released meanwhile;
  // exceptions pass through once the GIL is held again.
  template <class F>
  auto reading(F&& f) const {
    py::gil_scoped_release release;
    std::shared_lock lock(mu_);
    return f();
  }
  template <class F>
  auto writing(F&& f) {
    py::gil_scoped_release release;
    std::unique_lock lock(mu_);
    return f();
  }

 public:
  PyLwpr(int n_in, int n_out, const py::kwargs& params) : model_(make(n_in, n_out, params)) {}
  explicit PyLwpr(Model m) : model_(std::move(m)) {}
  // pybind11 moves a new object (Lwpr.load) into its holder: nobody else can hold it yet
  PyLwpr(PyLwpr&& o) noexcept : model_(std::move(o.model_)) {}

  int n_in() const { return model_.n_in(); }  // fixed at construction: no lock needed
  int n_out() const { return model_.n_out(); }
  std::int64_t n_data() const {
    return reading([&] { return model_.n_data(); });
  }
  std::vector<int> num_fields() const {
    return reading([&] { return model_.num_fields(); });
  }

  py::array_t<double> update(const py::object& x_in, const py::object& y_in) {
    const Array x = real_array(x_in, "x"), y = real_array(y_in, "y");
    const auto xs = vector_arg(x, n_in(), "x");
    const auto ys = vector_arg(y, n_out(), "y");
    py::array_t<double> out(n_out());
    const std::span<double> o(out.mutable_data(), static_cast<std::size_t>(n_out()));
    writing([&] { model_.update(xs, ys, o); });
    return out;
  }

  py::array_t<double> update_batch(const py::object& X_in, const py::object& Y_in) {
    const Array X = real_array(X_in, "X"), Y = real_array(Y_in, "Y");
    matrix_arg(X, n_in(), "X");
    matrix_arg(Y, n_out(), "Y");
    if (X.shape(0) != Y.shape(0)) throw py::value_error("X and Y must have the same number of rows");
    const auto n = static_cast<std::size_t>(X.shape(0));
    const auto N = static_cast<std::size_t>(n_in()), M = static_cast<std::size_t>(n_out());
    // Check every row first, so that a bad row leaves the model untouched.
    for (std::size_t i = 0; i < n * N; ++i)
      if (!std::isfinite(X.data()[i])) throw py::value_error("X row " + std::to_string(i / N) + " is not finite");
    for (std::size_t i = 0; i < n * M; ++i)
      if (!std::isfinite(Y.data()[i])) throw py::value_error("Y row " + std::to_string(i / M) + " is not finite");
    py::array_t<double> out({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(M)});
    double* o = out.mutable_data();
    writing([&] {
      for (std::size_t i = 0; i < n; ++i) model_.update({X.data() + i * N, N}, {Y.data() + i * M, M}, {o + i * M, M});
    });
    return out;
  }

  py::tuple predict(const py::object& x_in, double cutoff) const {
    const Array x = real_array(x_in, "x");
    const auto xs = vector_arg(x, n_in(), "x");
    const auto M = static_cast<std::size_t>(n_out());
    py::array_t<double> y(n_out()), conf(n_out());
    double *yp = y.mutable_data(), *cp = conf.mutable_data();
    reading([&] { model_.predict(xs, {yp, M}, {cp, M}, {}, cutoff); });
    return py::make_tuple(y, conf);
  }

  py::tuple predict_batch(const py::object& X_in, double cutoff) const {
    const Array X = real_array(X_in, "X");
    matrix_arg(X, n_in(), "X");
    const auto n = static_cast<std::size_t>(X.shape(0));
    const auto N = static_cast<std::size_t>(n_in()), M = static_cast<std::size_t>(n_out());
    for (std::size_t i = 0; i < n * N; ++i)
      if (!std::isfinite(X.data()[i])) throw py::value_error("X row " + std::to_string(i / N) + " is not finite");
    py::array_t<double> Y({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(M)}), C({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(M)});
    double* y = Y.mutable_data();
    double* c = C.mutable_data();
    reading([&] {
      for (std::size_t i = 0; i < n; ++i) model_.predict({X.data() + i * N, N}, {y + i * M, M}, {c + i * M, M}, {}, cutoff);
    });
    return py::make_tuple(Y, C);
  }

  py::tuple jacobian(const py::object& x_in, bool with_conf, double cutoff) const {
    const Array x = real_array(x_in, "x");
    const auto xs = vector_arg(x, n_in(), "x");
    const auto N = static_cast<std::size_t>(n_in()), M = static_cast<std::size_t>(n_out());
    std::vector<double> y(M), J(M * N), c(M), Jc(M * N);
    reading([&] {
      if (with_conf)
        model_.predict_jacobian(xs, y, J, c, Jc, cutoff);
      else
        model_.predict_jacobian(xs, y, J, {}, {}, cutoff);
    });
    auto mat = [&](const std::vector<double>& colmajor) {
      py::array_t<double> a({static_cast<py::ssize_t>(M), static_cast<py::ssize_t>(N)});
      for (std::size_t i = 0; i < M; ++i)
        for (std::size_t j = 0; j < N; ++j) a.mutable_at(i, j) = colmajor[i + j * M];
      return a;
    };
    py::array_t<double> ya(static_cast<py::ssize_t>(M), y.data());
    if (!with_conf) return py::make_tuple(ya, mat(J));
    return py::make_tuple(ya, mat(J), py::array_t<double>(static_cast<py::ssize_t>(M), c.data()), mat(Jc));
  }

  py::list fields(int out) const {
    const auto infos = reading([&] {
      std::vector<alm::lwpr::FieldInfo> v;
      const int k = model_.num_fields(out);
      for (int i = 0; i < k; ++i) v.push_back(model_.field(out, i));
      return v;
    });
    py::list l;
    for (const auto& f : infos) {
      py::dict d;
      d["centre"] = f.centre;
      d["metric"] = f.metric;
      d["pls_dim"] = f.pls_dim;
      d["n_data"] = f.n_data;
      d["trustworthy"] = f.trustworthy;
      l.append(d);
    }
    return l;
  }

  py::dict diagnostics() const {
    const auto d = reading([&] { return model_.diagnostics(); });
    py::dict out;
    out["rejected_updates"] = d.rejected_updates;
    out["conf_scale"] = d.conf_scale;
    out["mean_y"] = d.mean_y;
    out["var_y"] = d.var_y;
    return out;
  }

  void save(const std::string& path) const {
    reading([&] {
      if (path.size() >= 4 && path.compare(path.size() - 4, 4, ".xml") == 0)
        model_.save_xml(path);
      else
        model_.save(path);
    });
  }

 private:
  static Model make(int n_in, int n_out, const py::kwargs& params) {
    Params p(n_in, n_out);
    for (const auto& [k, v] : params) {
      const std::string key = k.cast<std::string>();
      std::string text;
      try {
        text = as_param_text(v);
      } catch (const py::value_error& e) {
        throw py::value_error("parameter '" + key + "': " + e.what());
      }
      p.set(key, text);
    }
    return Model(p);
  }
  Model model_;
  mutable std::shared_mutex mu_;
};

py::tuple run_experiment(const py::object& config, const std::string& out_dir, const py::kwargs& overrides) {
  namespace fs = std::filesystem;
  std::vector<std::string> sets;
  for (const auto& [k, v] : overrides) {
    std::string text;
    if (py::isinstance<py::str>(v))
      text = "\"" + v.cast<std::string>() + "\"";
    else if (py::isinstance<py::bool_>(v))
      text = v.cast<bool>() ? "true" : "false";
    else
      text = py::str(v).cast<std::string>();
    // Python names cannot hold dots: plant__mass means plant.mass
    std::string key = k.cast<std::string>();
    for (std::size_t p = key.find("__"); p != std::string::npos; p = key.find("__")) key.replace(p, 2, ".");
    sets.push_back(key + "=" + text);
  }
  std::string path;
  if (py::isinstance<py::str>(config) || py::hasattr(config, "__fspath__")) {
    path = py::str(config).cast<std::string>();
  } else if (py::isinstance<py::dict>(config)) {
    // a dict of key -> value (dotted keys), written as a TOML file of overrides on the defaults
    const fs::path tmp = fs::temp_directory_path() / ("alm_py_config." + std::to_string(::getpid()) + ".toml");
    alm::io::write_atomically(tmp.string(), "# from alm.run(dict)\n");
    path = tmp.string();
    std::vector<std::string> dict_sets;
    for (const auto& [k, v] : config.cast<py::dict>()) {
      std::string text = py::isinstance<py::str>(v) ? "\"" + v.cast<std::string>() + "\"" : py::str(v).cast<std::string>();
      if (py::isinstance<py::bool_>(v)) text = v.cast<bool>() ? "true" : "false";
      dict_sets.push_back(k.cast<std::string>() + "=" + text);
    }
    sets.insert(sets.begin(), dict_sets.begin(), dict_sets.end());
  } else {
    throw py::type_error("alm.run takes a configuration file path or a dict of keys");
  }
  const bool from_dict = py::isinstance<py::dict>(config);
  alm::experiment::Config c;
  try {
    c = alm::experiment::Config::load(path, sets);
  } catch (...) {
    if (from_dict) fs::remove(path);
    throw;
  }
  if (from_dict) fs::remove(path);
  alm::experiment::RunOptions o;
  o.out_dir = out_dir;
  alm::experiment::RunResult r;
  {
    py::gil_scoped_release release;
    r = alm::experiment::run(c, o);
  }
  py::object json = py::module_::import("json");
  py::object summary = json.attr("loads")(r.summary.dump());
  // the step log as NumPy arrays (one per column), read back from steps.csv
  py::object np = py::module_::import("numpy");
  const std::string steps_path = (fs::path(out_dir) / "steps.csv").string();
  py::object table = np.attr("genfromtxt")(steps_path, py::arg("delimiter") = ",", py::arg("names") = true, py::arg("dtype") = py::none(),
                                           py::arg("encoding") = "utf-8");
  py::dict steps;
  for (const auto& name : table.attr("dtype").attr("names")) steps[name] = table[name];
  return py::make_tuple(summary, steps);
}

// The true inverse dynamics of a configuration's plant at the rows of Q, QD, QDD (N x dof).
py::array_t<double> true_inverse_dynamics(const std::string& config, const py::object& Q_in, const py::object& QD_in, const py::object& QDD_in) {
  const Array Q = real_array(Q_in, "Q"), QD = real_array(QD_in, "QD"), QDD = real_array(QDD_in, "QDD");
  const auto c = alm::experiment::Config::load(config);
  const auto plant = alm::experiment::make_plant(c);
  const int d = plant->dof();
  for (const auto* a : {&Q, &QD, &QDD}) matrix_arg(*a, d, "Q, QD and QDD");
  if (QD.shape(0) != Q.shape(0) || QDD.shape(0) != Q.shape(0)) throw py::value_error("Q, QD and QDD must have the same rows");
  const auto n = Q.shape(0);
  py::array_t<double> out({n, static_cast<py::ssize_t>(d)});
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto row = [&](const Array& a) { return Eigen::Map<const Eigen::VectorXd>(a.data() + i * d, d); };
    const Eigen::VectorXd tau = plant->inverse_dynamics(row(Q), row(QD), row(QDD));
    for (int j = 0; j < d; ++j) out.mutable_at(i, j) = tau[j];
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(alm, m) {
  m.doc() = "ALM: active learning in motor control — LWPR with confidence bounds, and experiment runs";
  py::register_exception<alm::lwpr::Error>(m, "LwprError", PyExc_ValueError);
  py::register_exception<alm::experiment::ConfigError>(m, "ConfigError", PyExc_ValueError);

  py::class_<PyLwpr>(m, "Lwpr", "LWPR (Vijayakumar et al. 2005) with the reference library's parameters and defaults")
      .def(py::init<int, int, const py::kwargs&>(), py::arg("n_in"), py::arg("n_out"),
           "Lwpr(n_in, n_out, **params): params by name, e.g. init_D=50, init_alpha=250, w_gen=0.2, meta=True")
      .def_property_readonly("n_in", [](const PyLwpr& l) { return l.n_in(); })
      .def_property_readonly("n_out", [](const PyLwpr& l) { return l.n_out(); })
      .def_property_readonly("n_data", [](const PyLwpr& l) { return l.n_data(); })
      .def(
          "num_fields", [](const PyLwpr& l) { return l.num_fields(); }, "receptive fields per output")
      .def("update", &PyLwpr::update, py::arg("x"), py::arg("y"), "learn one sample; returns the prediction made before it")
      .def("update_batch", &PyLwpr::update_batch, py::arg("X"), py::arg("Y"), "learn the rows of X, Y in order; returns the predictions")
      .def("predict", &PyLwpr::predict, py::arg("x"), py::arg("cutoff") = 0.001, "(y, conf) for one input")
      .def("predict_batch", &PyLwpr::predict_batch, py::arg("X"), py::arg("cutoff") = 0.001, "(Y, C) for the rows of X")
      .def("jacobian", &PyLwpr::jacobian, py::arg("x"), py::arg("with_conf") = false, py::arg("cutoff") = 0.001,
           "(y, J) or, with_conf, (y, J, conf, J_conf); J has shape (n_out, n_in)")
      .def("fields", &PyLwpr::fields, py::arg("out") = 0, "the receptive fields of one output, as dicts")
      .def("diagnostics", &PyLwpr::diagnostics, "rejected_updates, conf_scale (kappa), mean_y, var_y")
      .def("save", &PyLwpr::save, py::arg("path"), "ALM's format, or the reference XML if path ends in .xml")
      .def_static(
          "load", [](const std::string& path) { return PyLwpr(Model::load_any(path)); }, py::arg("path"));

  m.def("true_inverse_dynamics", &true_inverse_dynamics, py::arg("config"), py::arg("Q"), py::arg("QD"), py::arg("QDD"),
        "the plant's true tau at each row (for scoring and plots only)");
  m.def("run", &run_experiment, py::arg("config"), py::arg("out_dir"),
        "run(config, out_dir, **overrides) -> (summary, steps): config is a TOML path or a dict of keys; overrides "
        "use __ for dots (plant__mass=2); steps maps column names to NumPy arrays");
}
