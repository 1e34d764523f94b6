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
//   g = alm.Ssgp(21, 7, features=500)   # the sparse-spectrum GP: the same update/predict/save calls
//
// Misuse (wrong shapes, NaN, unknown parameters, unreadable files) raises ValueError or
// RuntimeError with the library's message; nothing is left half-changed.
#include <alm/experiment/config.hpp>
#include <alm/experiment/run.hpp>
#include <alm/io/atomic_file.hpp>
#include <alm/learn/nmse.hpp>
#include <alm/lwpr.hpp>
#include <alm/ssgp.hpp>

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
// f() under the shared (reading) or exclusive (writing) lock, with the GIL released meanwhile;
// exceptions pass through once the GIL is held again. The base of both learners' classes.
class Locked {
 protected:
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
  // Every entry of a batch finite, or ValueError naming the first bad row.
  static void check_rows(const Array& A, std::size_t cols, const char* name) {
    for (py::ssize_t i = 0; i < A.size(); ++i)
      if (!std::isfinite(A.data()[i])) throw py::value_error(std::string(name) + " row " + std::to_string(static_cast<std::size_t>(i) / cols) + " is not finite");
  }
  // A batch's rows, all checked before the model is touched: X (n, N) and, to learn, Y (n, M),
  // where a single input or output column may also come as (n,). ValueError naming the
  // argument or the first row that is not finite.
  struct Batch {
    Array X, Y;
    std::size_t n = 0, N = 0, M = 0;
  };
  static Batch batch(const py::object& X_in, const py::object* Y_in, int n_in, int n_out) {
    Batch b;
    b.X = real_array(X_in, "X");
    b.N = static_cast<std::size_t>(n_in);
    b.M = static_cast<std::size_t>(n_out);
    if (Y_in) {
      b.Y = real_array(*Y_in, "Y");
      if (b.X.ndim() == 1 && n_in == 1) b.X = Array(std::vector<py::ssize_t>{b.X.shape(0), 1}, b.X.data());  // one input: (n,) will do
      if (b.Y.ndim() == 1 && n_out == 1) b.Y = Array(std::vector<py::ssize_t>{b.Y.shape(0), 1}, b.Y.data());  // one output: (n,) will do
    }
    matrix_arg(b.X, n_in, "X");
    if (Y_in) {
      matrix_arg(b.Y, n_out, "Y");
      if (b.X.shape(0) != b.Y.shape(0)) throw py::value_error("X and Y must have the same number of rows");
    }
    b.n = static_cast<std::size_t>(b.X.shape(0));
    check_rows(b.X, b.N, "X");
    if (Y_in) check_rows(b.Y, b.M, "Y");
    return b;
  }

 private:
  mutable std::shared_mutex mu_;
};

// (y, J) or (y, J, conf, J_conf) for Python, the Jacobians (M x N, stored column by column as
// both learners give them) as (M, N) arrays.
py::tuple jacobian_tuple(const std::vector<double>& y, const std::vector<double>& J, const std::vector<double>& c,
                         const std::vector<double>& Jc, std::size_t M, std::size_t N, bool with_conf) {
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

class PyLwpr : private Locked {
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
    const Array x = real_array(x_in, "x");
    Array y = real_array(y_in, "y");
    if (y.ndim() == 0 && n_out() == 1) y = Array(std::vector<py::ssize_t>{1}, y.data());  // one output: a number will do
    const auto xs = vector_arg(x, n_in(), "x");
    const auto ys = vector_arg(y, n_out(), "y");
    py::array_t<double> out(n_out());
    const std::span<double> o(out.mutable_data(), static_cast<std::size_t>(n_out()));
    writing([&] { model_.update(xs, ys, o); });
    return out;
  }

  py::array_t<double> update_batch(const py::object& X_in, const py::object& Y_in) {
    const Batch b = batch(X_in, &Y_in, n_in(), n_out());
    const Array &X = b.X, &Y = b.Y;
    const std::size_t n = b.n, N = b.N, M = b.M;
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
    const Batch b = batch(X_in, nullptr, n_in(), n_out());
    const Array& X = b.X;
    const std::size_t n = b.n, N = b.N, M = b.M;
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
    return jacobian_tuple(y, J, c, Jc, M, N, with_conf);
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

  // The hyper-parameters, by the names Lwpr(...) takes.
  py::dict params() const {
    const Params p = reading([&] { return model_.params(); });
    py::dict d;
    d["norm_in"] = Eigen::VectorXd(p.norm_in);
    d["norm_out"] = Eigen::VectorXd(p.norm_out);
    d["init_D"] = Eigen::MatrixXd(p.init_D);
    d["init_alpha"] = Eigen::MatrixXd(p.init_alpha);
    d["w_gen"] = p.w_gen;
    d["w_prune"] = p.w_prune;
    d["penalty"] = p.penalty;
    d["diag_only"] = p.diag_only;
    d["update_D"] = p.update_D;
    d["meta"] = p.meta;
    d["meta_rate"] = p.meta_rate;
    d["init_lambda"] = p.init_lambda;
    d["final_lambda"] = p.final_lambda;
    d["tau_lambda"] = p.tau_lambda;
    d["init_S2"] = p.init_S2;
    d["add_threshold"] = p.add_threshold;
    d["kernel"] = p.kernel == alm::lwpr::Kernel::gaussian ? "gaussian" : "bisquare";
    d["confidence_model"] = p.confidence_model == alm::lwpr::ConfidenceModel::calibrated ? "calibrated" : "reference";
    d["conf_prior"] = p.conf_prior;
    d["conf_lambda"] = p.conf_lambda;
    d["conf_rate"] = p.conf_rate;
    return d;
  }

  std::string repr() const {
    const auto [n, fields] = reading([&] { return std::make_pair(model_.n_data(), model_.num_fields()); });
    std::string f;
    for (int k : fields) f += (f.empty() ? "" : ", ") + std::to_string(k);
    return "alm.Lwpr(n_in=" + std::to_string(n_in()) + ", n_out=" + std::to_string(n_out()) + ", n_data=" + std::to_string(n) + ", fields=[" + f +
           "])";
  }

  /// The model in ALM's exact text format (for pickling).
  std::string text() const {
    return reading([&] { return model_.to_text(); });
  }
  Model copy() const {
    return reading([&] { return Model(model_); });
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
};

// A run's steps.csv as a NumPy structured array, one field per column, read by the run's own
// reader (alm/experiment/steps_csv.hpp): integers for step, trial, trusted, setpoint and rfs,
// text for mode, floats for the rest. A damaged row is a ValueError naming steps.csv:LINE.
py::object read_steps(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    PyErr_Format(PyExc_FileNotFoundError, "%s: no such file", path.c_str());
    throw py::error_already_set();
  }
  std::vector<std::string> columns;
  std::vector<std::vector<double>> values;
  std::vector<std::string> modes;
  int n = 0;
  try {
    alm::experiment::StepsReader in(path);
    columns = in.columns();
    n = in.dof();
    values.resize(columns.size());
    alm::experiment::StepRecord r;
    while (in.next(r)) {
      std::size_t k = 0;
      values[k++].push_back(static_cast<double>(r.step));
      values[k++].push_back(r.trial);
      values[k++].push_back(r.time);
      for (const Eigen::VectorXd* v : {&r.q, &r.qd, &r.qdd_desired, &r.qdd_observed, &r.tau, &r.tau_predicted, &r.conf, &r.tau_before, &r.tau_true})
        for (int i = 0; i < n; ++i) values[k++].push_back((*v)[i]);
      values[k++].push_back(r.trusted);
      modes.emplace_back(r.mode);
      ++k;
      values[k++].push_back(r.setpoint);
      values[k++].push_back(r.rfs);
    }
  } catch (const std::runtime_error& e) {
    throw py::value_error(e.what());
  }
  py::object np = py::module_::import("numpy");
  py::list dtype;
  auto integer = [](const std::string& c) { return c == "step" || c == "trial" || c == "trusted" || c == "setpoint" || c == "rfs"; };
  for (const auto& c : columns) dtype.append(py::make_tuple(c, c == "mode" ? "U10" : integer(c) ? "i8" : "f8"));
  py::object out = np.attr("zeros")(modes.size(), py::arg("dtype") = dtype);
  for (std::size_t k = 0; k < columns.size(); ++k) {
    if (columns[k] == "mode")
      out[py::str(columns[k])] = py::cast(modes);
    else
      out[py::str(columns[k])] = py::array_t<double>(static_cast<py::ssize_t>(values[k].size()), values[k].data());
  }
  return out;
}

// The sparse-spectrum GP behind the same lock as PyLwpr (alm/ssgp.hpp's contract is the same):
// the methods of Lwpr that belong to any learner, with the same names and shapes.
class PySsgp : private Locked {
 public:
  PySsgp(int n_in, int n_out, const py::kwargs& params) : model_(make(n_in, n_out, params)) {}
  explicit PySsgp(alm::ssgp::Model m) : model_(std::move(m)) {}
  PySsgp(PySsgp&& o) noexcept : model_(std::move(o.model_)) {}

  int n_in() const { return model_.n_in(); }
  int n_out() const { return model_.n_out(); }
  std::int64_t n_data() const {
    return reading([&] { return model_.n_data(); });
  }

  py::array_t<double> update(const py::object& x_in, const py::object& y_in) {
    const Array x = real_array(x_in, "x");
    Array y = real_array(y_in, "y");
    if (y.ndim() == 0 && n_out() == 1) y = Array(std::vector<py::ssize_t>{1}, y.data());
    const auto xs = vector_arg(x, n_in(), "x");
    const auto ys = vector_arg(y, n_out(), "y");
    const Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(xs.data(), n_in()), yv = Eigen::Map<const Eigen::VectorXd>(ys.data(), n_out());
    const Eigen::VectorXd before = writing([&] { return model_.update(xv, yv); });
    return py::array_t<double>(n_out(), before.data());
  }

  py::array_t<double> update_batch(const py::object& X_in, const py::object& Y_in) {
    const Batch b = batch(X_in, &Y_in, n_in(), n_out());
    const Array &X = b.X, &Y = b.Y;
    const std::size_t n = b.n, N = b.N, M = b.M;
    py::array_t<double> out({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(M)});
    double* o = out.mutable_data();
    writing([&] {
      for (std::size_t i = 0; i < n; ++i) {
        const Eigen::VectorXd b = model_.update(Eigen::Map<const Eigen::VectorXd>(X.data() + i * N, static_cast<Eigen::Index>(N)),
                                                Eigen::Map<const Eigen::VectorXd>(Y.data() + i * M, static_cast<Eigen::Index>(M)));
        for (std::size_t k = 0; k < M; ++k) o[i * M + k] = b[static_cast<Eigen::Index>(k)];
      }
    });
    return out;
  }

  py::tuple predict(const py::object& x_in) const {
    const Array x = real_array(x_in, "x");
    const auto xs = vector_arg(x, n_in(), "x");
    const auto M = static_cast<std::size_t>(n_out());
    py::array_t<double> y(n_out()), sd(n_out());
    double *yp = y.mutable_data(), *sp = sd.mutable_data();
    reading([&] { model_.predict(xs, {yp, M}, {sp, M}); });
    return py::make_tuple(y, sd);
  }

  py::tuple predict_batch(const py::object& X_in) const {
    const Batch b = batch(X_in, nullptr, n_in(), n_out());
    const Array& X = b.X;
    const std::size_t n = b.n, N = b.N, M = b.M;
    py::array_t<double> Y({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(M)}), S({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(M)});
    double* y = Y.mutable_data();
    double* sd = S.mutable_data();
    reading([&] {
      for (std::size_t i = 0; i < n; ++i) model_.predict({X.data() + i * N, N}, {y + i * M, M}, {sd + i * M, M});
    });
    return py::make_tuple(Y, S);
  }

  py::tuple jacobian(const py::object& x_in, bool with_std) const {
    const Array x = real_array(x_in, "x");
    const auto xs = vector_arg(x, n_in(), "x");
    const auto N = static_cast<std::size_t>(n_in()), M = static_cast<std::size_t>(n_out());
    std::vector<double> y(M), J(M * N), c(M), Jc(M * N);
    reading([&] {
      if (with_std)
        model_.predict_jacobian(xs, y, J, c, Jc);
      else
        model_.predict_jacobian(xs, y, J);
    });
    return jacobian_tuple(y, J, c, Jc, M, N, with_std);
  }

  py::dict diagnostics() const {
    py::dict out;
    const auto [rejected, started, scales, sf, sn] = reading(
        [&] { return std::make_tuple(model_.rejected_updates(), model_.started(), model_.length_scales(), model_.signal_std(), model_.noise_std()); });
    out["rejected_updates"] = rejected;
    out["started"] = started;
    out["length_scales"] = scales;
    out["signal_std"] = sf;
    out["noise_std"] = sn;
    return out;
  }

  py::dict params() const {
    const alm::ssgp::Params p = reading([&] { return model_.params(); });
    py::dict d;
    d["features"] = p.features;
    d["signal_std"] = p.signal_std;
    d["noise_std"] = p.noise_std;
    d["length_scales"] = p.length_scales;
    d["length_scale_factor"] = p.length_scale_factor;
    d["init_samples"] = p.init_samples;
    d["fit_hyper"] = p.fit_hyper;
    d["refit_until"] = p.refit_until;
    std::vector<double> region(p.fit_lo);
    region.insert(region.end(), p.fit_hi.begin(), p.fit_hi.end());
    d["fit_region"] = region;
    d["lambda"] = p.lambda;
    d["seed"] = p.seed;
    return d;
  }

  std::string repr() const {
    const auto [n, started] = reading([&] { return std::make_pair(model_.n_data(), model_.started()); });
    return "alm.Ssgp(n_in=" + std::to_string(n_in()) + ", n_out=" + std::to_string(n_out()) + ", n_data=" + std::to_string(n) +
           ", features=" + std::to_string(model_.params().features) + (started ? "" : ", not started") + ")";
  }
  std::string text() const {
    return reading([&] { return model_.to_text(); });
  }
  alm::ssgp::Model copy() const {
    return reading([&] { return alm::ssgp::Model(model_); });
  }
  void save(const std::string& path) const {
    reading([&] { model_.save(path); });
  }

 private:
  static alm::ssgp::Model make(int n_in, int n_out, const py::kwargs& params) {
    alm::ssgp::Params p;
    p.n_in = n_in;
    p.n_out = n_out;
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
    return alm::ssgp::Model(p);
  }
  alm::ssgp::Model model_;
};

py::tuple run_experiment(const py::object& config, const std::string& out_dir, const py::kwargs& overrides) {
  namespace fs = std::filesystem;
  std::vector<std::string> sets;
  std::vector<std::pair<std::string, std::string>> wording;  // "--set key" -> how Python said it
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
    const std::string python_name = key;
    for (std::size_t p = key.find("__"); p != std::string::npos; p = key.find("__")) key.replace(p, 2, ".");
    sets.push_back(key + "=" + text);
    wording.emplace_back("--set " + key, "keyword argument " + python_name);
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
      wording.emplace_back("--set " + k.cast<std::string>(), "config['" + k.cast<std::string>() + "']");
    }
    sets.insert(sets.begin(), dict_sets.begin(), dict_sets.end());
  } else {
    throw py::type_error("alm.run takes a configuration file path or a dict of keys");
  }
  const bool from_dict = py::isinstance<py::dict>(config);
  if (!from_dict && !fs::exists(path)) {
    PyErr_Format(PyExc_FileNotFoundError, "%s: no such configuration file", path.c_str());
    throw py::error_already_set();
  }
  alm::experiment::Config c;
  try {
    c = alm::experiment::Config::load(path, sets);
  } catch (const alm::experiment::ConfigError& e) {
    if (from_dict) fs::remove(path);
    std::string m = e.what();  // said as Python said it: no --set
    for (const auto& [from, to] : wording)
      for (std::size_t p = m.find(from); p != std::string::npos; p = m.find(from, p + to.size())) m.replace(p, from.size(), to);
    throw alm::experiment::ConfigError(m);
  } catch (...) {
    if (from_dict) fs::remove(path);
    throw;
  }
  if (from_dict) fs::remove(path);
  {
    std::error_code ec;
    if (fs::exists(out_dir, ec) && !(fs::is_directory(out_dir, ec) && fs::is_empty(out_dir, ec))) {
      PyErr_Format(PyExc_FileExistsError, "%s: exists and is not empty (choose another out_dir, or remove it)", out_dir.c_str());
      throw py::error_already_set();
    }
  }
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
  py::object table = read_steps((fs::path(out_dir) / "steps.csv").string());
  py::dict steps;
  for (const auto& name : table.attr("dtype").attr("names")) steps[name] = table[name];
  return py::make_tuple(summary, steps);
}

// A run directory as NumPy: its summary, trials and steps (structured arrays, one field per
// column), its resolved configuration, and whether it finished.
py::dict load_run(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) {
    PyErr_Format(PyExc_FileNotFoundError, "%s: no such run directory", dir.c_str());
    throw py::error_already_set();
  }
  const fs::path d(dir);
  if (!fs::exists(d / "steps.csv") || !fs::exists(d / "config.toml"))
    throw py::value_error(dir + ": not a run directory (it has no steps.csv and config.toml)");
  py::object json = py::module_::import("json"), np = py::module_::import("numpy"), warnings = py::module_::import("warnings");
  auto table = [&](const char* name) -> py::object {
    const fs::path p = d / name;
    if (!fs::exists(p)) return py::none();
    if (std::string(name) == "steps.csv") return read_steps(p.string());
    py::object ctx = warnings.attr("catch_warnings")();
    ctx.attr("__enter__")();
    warnings.attr("simplefilter")("ignore");  // a header without rows is an empty table, not a warning
    py::object t = np.attr("genfromtxt")(p.string(), py::arg("delimiter") = ",", py::arg("names") = true, py::arg("dtype") = py::none(),
                                         py::arg("encoding") = "utf-8");
    ctx.attr("__exit__")(py::none(), py::none(), py::none());
    return np.attr("atleast_1d")(t);
  };
  py::dict out;
  out["summary"] = fs::exists(d / "summary.json") ? json.attr("loads")(alm::io::read_file((d / "summary.json").string())) : py::none();
  out["complete"] = fs::exists(d / "summary.json");
  out["incomplete"] = fs::exists(d / "INCOMPLETE") ? py::cast(alm::io::read_file((d / "INCOMPLETE").string())) : py::none();
  out["config"] = alm::io::read_file((d / "config.toml").string());
  out["trials"] = table("trials.csv");
  out["steps"] = table("steps.csv");
  return out;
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

  py::class_<PyLwpr>(m, "Lwpr", R"(Locally weighted projection regression (Vijayakumar, D'Souza & Schaal 2005) with a
confidence bound for every prediction (thesis eq. 4.4, or ALM's calibrated bound).

Lwpr(n_in, n_out, **params)
    n_in, n_out: input and output dimensions (>= 1).
    params: hyper-parameters by name, as the reference library's, e.g. init_D=50 (the distance
    metric of new receptive fields: a number, n_in numbers for a diagonal or an n_in x n_in
    matrix), init_alpha=250, w_gen=0.2, meta=True, norm_in=[...] (n_in numbers: inputs are
    divided by them), confidence_model="calibrated" or "reference". `params` reads them back.

Shapes: x is (n_in,), y is (n_out,) (a number for one output); batches are (N, n_in) and
(N, n_out) ((N,) for one input or output). Bad shapes, NaN and unknown parameters raise
ValueError and leave the model unchanged. Thread-safe: predictions may run while another thread
updates. Picklable; copy.deepcopy makes an independent model.)")
      .def(py::init<int, int, const py::kwargs&>(), py::arg("n_in"), py::arg("n_out"))
      .def_property_readonly(
          "n_in", [](const PyLwpr& l) { return l.n_in(); }, "input dimension")
      .def_property_readonly(
          "n_out", [](const PyLwpr& l) { return l.n_out(); }, "output dimension")
      .def_property_readonly(
          "n_data", [](const PyLwpr& l) { return l.n_data(); }, "samples learned so far")
      .def_property_readonly("params", &PyLwpr::params, "the hyper-parameters, by the names Lwpr(...) takes (a dict)")
      .def("__repr__", &PyLwpr::repr)
      .def(
          "num_fields", [](const PyLwpr& l) { return l.num_fields(); }, "receptive fields per output: a list of n_out counts")
      .def("update", &PyLwpr::update, py::arg("x"), py::arg("y"),
           "update(x, y) -> y_before: learns one sample, x (n_in,), y (n_out,) or a number; returns the prediction it made for x just "
           "before (n_out,)")
      .def("update_batch", &PyLwpr::update_batch, py::arg("X"), py::arg("Y"),
           "update_batch(X, Y) -> Y_before: learns the rows of X (N, n_in) and Y (N, n_out) in order; every row is checked first, so a bad "
           "row leaves the model unchanged; returns the predictions made before each (N, n_out)")
      .def(
          "partial_fit",
          [](PyLwpr& l, const py::object& X, const py::object& Y) -> PyLwpr& {
            l.update_batch(X, Y);
            return l;
          },
          py::arg("X"), py::arg("Y"), py::return_value_policy::reference_internal,
          "partial_fit(X, Y) -> self: update_batch in scikit-learn's words (incremental learning, rows in order)")
      .def("predict", &PyLwpr::predict, py::arg("x"), py::arg("cutoff") = 0.001,
           "predict(x, cutoff=0.001) -> (y, conf): y (n_out,) and one standard deviation of its error (n_out,), +inf where no trusted field "
           "is active above cutoff")
      .def("predict_batch", &PyLwpr::predict_batch, py::arg("X"), py::arg("cutoff") = 0.001,
           "predict_batch(X, cutoff=0.001) -> (Y, C): predict for every row of X (N, n_in); Y and C are (N, n_out)")
      .def("jacobian", &PyLwpr::jacobian, py::arg("x"), py::arg("with_conf") = false, py::arg("cutoff") = 0.001,
           "jacobian(x, with_conf=False) -> (y, J) or (y, J, conf, J_conf): J = dy/dx has shape (n_out, n_in)")
      .def("fields", &PyLwpr::fields, py::arg("out") = 0,
           "fields(out=0) -> list of dicts: centre (n_in,), metric D (n_in, n_in), pls_dim, n_data, trustworthy of each receptive field of "
           "one output")
      .def("diagnostics", &PyLwpr::diagnostics,
           "diagnostics() -> dict: rejected_updates (updates the numerical guard refused), conf_scale (kappa per output), mean_y, var_y")
      .def("save", &PyLwpr::save, py::arg("path"), "save(path): ALM's exact format, or the reference library's XML if path ends in .xml")
      .def_static(
          "load",
          [](const std::string& path) {
            if (!std::filesystem::exists(path)) {
              PyErr_Format(PyExc_FileNotFoundError, "%s: no such model file", path.c_str());
              throw py::error_already_set();
            }
            return PyLwpr(Model::load_any(path));
          },
          py::arg("path"), "Lwpr.load(path) -> Lwpr: ALM's format or the reference XML, told apart by the content")
      .def("__copy__", [](const PyLwpr& l) { return PyLwpr(l.copy()); })
      .def(
          "__deepcopy__", [](const PyLwpr& l, const py::dict&) { return PyLwpr(l.copy()); }, py::arg("memo"))
      .def(py::pickle([](const PyLwpr& l) { return py::make_tuple(py::bytes(l.text())); },
                      [](const py::tuple& t) {
                        if (t.size() != 1) throw py::value_error("Lwpr: bad pickled state");
                        return PyLwpr(Model::from_text(t[0].cast<std::string>(), "(pickle)", Model::Format::alm));
                      }));


  py::register_exception<alm::ssgp::Error>(m, "SsgpError", PyExc_ValueError);
  py::class_<PySsgp>(m, "Ssgp", R"(Incremental sparse-spectrum Gaussian-process regression (I-SSGPR, Gijsberts & Metta 2013):
random Fourier features of a squared-exponential kernel, the exact posterior on them updated
per sample, and a predictive standard deviation (noise plus the weights' uncertainty).

Ssgp(n_in, n_out, **params)
    params by name: features=500 (basis functions, even), signal_std, noise_std, length_scales
    ([n_in numbers]; default: from the inputs' spread), length_scale_factor, init_samples=100
    (the samples that set the standardisation and fit the hyper-parameters), fit_hyper=True,
    refit_until=25600 (refit at 2, 4, 8, ... x init_samples up to this many samples),
    fit_region ([lower bounds..., upper bounds...], 2 n_in numbers; default none: the fits learn
    from the kept samples inside this box only), lambda=1 (forgetting), seed.
Methods as Lwpr's: update, update_batch, predict, predict_batch, jacobian (no cutoff), save,
load, diagnostics, params; pickle and copy.)")
      .def(py::init<int, int, const py::kwargs&>(), py::arg("n_in"), py::arg("n_out"))
      .def_property_readonly("n_in", &PySsgp::n_in)
      .def_property_readonly("n_out", &PySsgp::n_out)
      .def_property_readonly("n_data", &PySsgp::n_data)
      .def("__repr__", &PySsgp::repr)
      .def("update", &PySsgp::update, py::arg("x"), py::arg("y"), "update(x, y) -> the prediction for x made before learning it")
      .def("update_batch", &PySsgp::update_batch, py::arg("X"), py::arg("Y"), "update_batch(X, Y): the rows in order; returns the predictions before")
      .def("predict", &PySsgp::predict, py::arg("x"), "predict(x) -> (y, std): mean and predictive standard deviation (inf before the start)")
      .def("predict_batch", &PySsgp::predict_batch, py::arg("X"), "predict_batch(X) -> (Y, STD)")
      .def("jacobian", &PySsgp::jacobian, py::arg("x"), py::arg("with_conf") = false,
           "jacobian(x, with_conf=False) -> (y, J) or (y, J, std, J_std): J = dy/dx has shape (n_out, n_in)")
      .def("diagnostics", &PySsgp::diagnostics, "{rejected_updates, started, length_scales, signal_std, noise_std} (the last three in use)")
      .def("params", &PySsgp::params, "the parameters, by the names Ssgp(...) takes")
      .def("save", &PySsgp::save, py::arg("path"), "save(path): ALM's SSGP format")
      .def_static(
          "load",
          [](const std::string& path) {
            if (!std::filesystem::exists(path)) {
              PyErr_Format(PyExc_FileNotFoundError, "%s: no such model file", path.c_str());
              throw py::error_already_set();
            }
            return PySsgp(alm::ssgp::Model::load(path));
          },
          py::arg("path"), "Ssgp.load(path) -> Ssgp")
      .def("__copy__", [](const PySsgp& l) { return PySsgp(l.copy()); })
      .def(
          "__deepcopy__", [](const PySsgp& l, const py::dict&) { return PySsgp(l.copy()); }, py::arg("memo"))
      .def(py::pickle([](const PySsgp& l) { return py::make_tuple(py::bytes(l.text())); },
                      [](const py::tuple& t) {
                        if (t.size() != 1) throw py::value_error("Ssgp: bad pickled state");
                        return PySsgp(alm::ssgp::Model::from_text(t[0].cast<std::string>(), "(pickle)"));
                      }));

  m.def("read_steps", &read_steps, py::arg("path"),
        R"(read_steps(path) -> numpy structured array: a run's steps.csv, one field per column.
    Integers for step, trial, trusted, setpoint and rfs, text for mode, floats for the rest (nan
    where a step has no value). Read by the runs' own reader: a damaged file is a ValueError
    naming steps.csv:LINE; a missing one FileNotFoundError.)");
  m.def("load_run", &load_run, py::arg("run_dir"),
        R"(load_run(run_dir) -> dict: a run directory as NumPy.
    summary: summary.json as a dict (None if the run did not finish); complete: whether it did;
    incomplete: why it stopped (INCOMPLETE's text) or None; config: the resolved configuration
    (TOML text); trials, steps: trials.csv and steps.csv as structured arrays, one field per
    column (steps["q0"], steps["mode"], ...; steps as read_steps reads it).
    Raises FileNotFoundError for a missing directory, ValueError for one that is not a run's.)");
  m.def(
      "model_file", [](const std::string& run_dir) -> py::object {
        const std::string f = alm::experiment::model_file(run_dir);
        return f.empty() ? py::object(py::none()) : py::object(py::str(f));
      },
      py::arg("run_dir"), "model_file(run_dir) -> str or None: the run's final model file (model.alm, model.xml or model.ssgp)");
  m.def(
      "nmse",
      [](const py::object& truth_in, const py::object& pred_in) {
        const Array t = real_array(truth_in, "truth"), p = real_array(pred_in, "pred");
        if (t.ndim() > 2 || t.ndim() != p.ndim() || t.size() != p.size())
          throw py::value_error("nmse: truth and pred must have the same shape, (N,) or (N, M)");
        const py::ssize_t rows = t.ndim() == 0 ? 1 : t.shape(0), cols = t.ndim() == 2 ? t.shape(1) : 1;
        alm::learn::Nmse e;
        for (py::ssize_t i = 0; i < rows; ++i)
          e.add(std::span<const double>(t.data() + i * cols, static_cast<std::size_t>(cols)), std::span<const double>(p.data() + i * cols, static_cast<std::size_t>(cols)));
        return e.value();
      },
      py::arg("truth"), py::arg("pred"),
      R"(nmse(truth, pred) -> float: the normalised mean squared error of thesis eq. 5.2, ALM's one
    definition (every score of a run, a sweep and `alm fit`): per output, the squared error's sum
    over N var(truth) (the population variance), averaged over the outputs; NaN for fewer than
    two rows or an output whose truth does not vary. truth, pred: (N,) or (N, M).)");
  m.def(
      "running_nmse",
      [](const py::object& truth_in, const py::object& pred_in, std::size_t window) {
        const Array t = real_array(truth_in, "truth"), p = real_array(pred_in, "pred");
        if (t.ndim() != 1 || p.ndim() != 1 || t.size() != p.size()) throw py::value_error("running_nmse: truth and pred must be (N,) arrays of one length");
        std::vector<double> out;
        try {
          out = alm::learn::running_nmse(std::span<const double>(t.data(), static_cast<std::size_t>(t.size())),
                                         std::span<const double>(p.data(), static_cast<std::size_t>(p.size())), window);
        } catch (const std::invalid_argument& e) {
          throw py::value_error(e.what());
        }
        return py::array_t<double>(static_cast<py::ssize_t>(out.size()), out.data());
      },
      py::arg("truth"), py::arg("pred"), py::arg("window"),
      R"(running_nmse(truth, pred, window) -> (N,) array: the learning curve of thesis Fig. 5.3b as
    `alm plot` and the live view draw it: element i is the mean squared error over samples
    (i - window, i] with a finite prediction, over the variance of truth over the whole series;
    NaN for i < window and where the window has no prediction.)");
  m.def("true_inverse_dynamics", &true_inverse_dynamics, py::arg("config"), py::arg("Q"), py::arg("QD"), py::arg("QDD"),
        "the plant's true tau at each row (for scoring and plots only)");
  m.def("run", &run_experiment, py::arg("config"), py::arg("out_dir"),
        R"(run(config, out_dir, **overrides) -> (summary, steps): one experiment, as `alm run`.
    config: a TOML file's path, or a dict of keys ({"task": "arm", "plant.engine": "ode"}).
    out_dir: the run directory (it must not exist or be empty: FileExistsError otherwise).
    overrides: keys with __ for dots (plant__mass=2.0, seed=3), applied together after the file.
    Returns summary.json as a dict and the steps as a dict of NumPy arrays, one per column.
    Errors: FileNotFoundError (no such file), alm.ConfigError (a ValueError) naming the key.)");
}
