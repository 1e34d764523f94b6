// The `alm` module's learners, alm.Lwpr and alm.Ssgp: one binding, written once over what every
// learner does (learn a sample or a batch, predict with the bound, Jacobians, files, pickling,
// copies), and each learner's own extras beside it (LWPR: receptive fields, the prediction cutoff,
// the reference XML format; SSGP: its hyper-parameters in use). One file over 400 lines on
// purpose: the shared binding and both learners' extras are read against each other.
#include "bind_support.hpp"

#include <alm/lwpr.hpp>
#include <alm/ssgp.hpp>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <filesystem>

namespace alm::python {

namespace {

// How each learner does what every learner does (a prediction's cutoff: LWPR's activation below
// which a field is not used; SSGP has none).
struct LwprKind {
  using Model = alm::lwpr::Model;
  static constexpr const char* name = "Lwpr";
  static Model make(alm::lwpr::Params p) { return Model(p); }
  static alm::lwpr::Params params(int n_in, int n_out) { return alm::lwpr::Params(n_in, n_out); }
  static void update(Model& m, std::span<const double> x, std::span<const double> y, std::span<double> before) { m.update(x, y, before); }
  static void predict(const Model& m, std::span<const double> x, std::span<double> y, std::span<double> conf, double cutoff) {
    m.predict(x, y, conf, {}, cutoff);
  }
  static void novelty(const Model& m, std::span<const double> x, std::span<double> u) { m.novelty(x, u); }
  static void jacobian(const Model& m, std::span<const double> x, std::vector<double>& y, std::vector<double>& J, std::vector<double>& c,
                       std::vector<double>& Jc, bool with_conf, double cutoff) {
    if (with_conf)
      m.predict_jacobian(x, y, J, c, Jc, cutoff);
    else
      m.predict_jacobian(x, y, J, {}, {}, cutoff);
  }
  static void save(const Model& m, const std::string& path) {
    if (path.size() >= 4 && path.compare(path.size() - 4, 4, ".xml") == 0)
      m.save_xml(path);
    else
      m.save(path);
  }
  static Model load(const std::string& path) { return Model::load_any(path); }
  static Model from_text(const std::string& text) { return Model::from_text(text, "(pickle)", Model::Format::alm); }
};

struct SsgpKind {
  using Model = alm::ssgp::Model;
  static constexpr const char* name = "Ssgp";
  static Model make(const alm::ssgp::Params& p) { return Model(p); }
  static alm::ssgp::Params params(int n_in, int n_out) {
    alm::ssgp::Params p;
    p.n_in = n_in;
    p.n_out = n_out;
    return p;
  }
  static void update(Model& m, std::span<const double> x, std::span<const double> y, std::span<double> before) {
    const Eigen::VectorXd b = m.update(Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size())),
                                       Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size())));
    for (std::size_t k = 0; k < before.size(); ++k) before[k] = b[static_cast<Eigen::Index>(k)];
  }
  static void predict(const Model& m, std::span<const double> x, std::span<double> y, std::span<double> conf, double) { m.predict(x, y, conf); }
  static void novelty(const Model& m, std::span<const double> x, std::span<double> u) { std::fill(u.begin(), u.end(), m.novelty(x)); }
  static void jacobian(const Model& m, std::span<const double> x, std::vector<double>& y, std::vector<double>& J, std::vector<double>& c,
                       std::vector<double>& Jc, bool with_conf, double) {
    if (with_conf)
      m.predict_jacobian(x, y, J, c, Jc);
    else
      m.predict_jacobian(x, y, J);
  }
  static void save(const Model& m, const std::string& path) { m.save(path); }
  static Model load(const std::string& path) { return Model::load(path); }
  static Model from_text(const std::string& text) { return Model::from_text(text, "(pickle)"); }
};

// A learner behind the lock (bind_support.hpp): every call checks its arguments first, then
// takes the lock with the GIL released, so that a bad call leaves the model unchanged and
// Python threads may predict while another updates.
template <class K>
class PyLearner : protected Locked {
 public:
  using Kind = K;
  using Model = typename K::Model;
  PyLearner(int n_in, int n_out, const py::kwargs& params) : model_(make(n_in, n_out, params)) {}
  explicit PyLearner(Model m) : model_(std::move(m)) {}
  // pybind11 moves a new object (load) into its holder: nobody else can hold it yet
  PyLearner(PyLearner&& o) noexcept : model_(std::move(o.model_)) {}

  int n_in() const { return model_.n_in(); }  // fixed at construction: no lock needed
  int n_out() const { return model_.n_out(); }
  std::int64_t n_data() const {
    return reading([&] { return model_.n_data(); });
  }

  py::array_t<double> update(const py::object& x_in, const py::object& y_in) {
    const Array x = real_array(x_in, "x");
    Array y = real_array(y_in, "y");
    if (y.ndim() == 0 && n_out() == 1) y = Array(std::vector<py::ssize_t>{1}, y.data());  // one output: a number will do
    const auto xs = vector_arg(x, n_in(), "x");
    const auto ys = vector_arg(y, n_out(), "y");
    py::array_t<double> out(n_out());
    const std::span<double> o(out.mutable_data(), static_cast<std::size_t>(n_out()));
    writing([&] { K::update(model_, xs, ys, o); });
    return out;
  }

  py::array_t<double> update_batch(const py::object& X_in, const py::object& Y_in) {
    const Batch b = batch(X_in, &Y_in, n_in(), n_out());
    const std::size_t n = b.n, N = b.N, M = b.M;
    py::array_t<double> out({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(M)});
    double* o = out.mutable_data();
    writing([&] {
      for (std::size_t i = 0; i < n; ++i) K::update(model_, {b.X.data() + i * N, N}, {b.Y.data() + i * M, M}, {o + i * M, M});
    });
    return out;
  }

  py::tuple predict(const py::object& x_in, double cutoff) const {
    const Array x = real_array(x_in, "x");
    const auto xs = vector_arg(x, n_in(), "x");
    const auto M = static_cast<std::size_t>(n_out());
    py::array_t<double> y(n_out()), conf(n_out());
    double *yp = y.mutable_data(), *cp = conf.mutable_data();
    reading([&] { K::predict(model_, xs, {yp, M}, {cp, M}, cutoff); });
    return py::make_tuple(y, conf);
  }

  py::array_t<double> novelty(const py::object& x_in) const {
    const Array x = real_array(x_in, "x");
    const auto xs = vector_arg(x, n_in(), "x");
    const auto M = static_cast<std::size_t>(n_out());
    py::array_t<double> u(n_out());
    double* up = u.mutable_data();
    reading([&] { K::novelty(model_, xs, {up, M}); });
    return u;
  }

  py::tuple predict_batch(const py::object& X_in, double cutoff) const {
    const Batch b = batch(X_in, nullptr, n_in(), n_out());
    const std::size_t n = b.n, N = b.N, M = b.M;
    py::array_t<double> Y({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(M)}), C({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(M)});
    double* y = Y.mutable_data();
    double* c = C.mutable_data();
    reading([&] {
      for (std::size_t i = 0; i < n; ++i) K::predict(model_, {b.X.data() + i * N, N}, {y + i * M, M}, {c + i * M, M}, cutoff);
    });
    return py::make_tuple(Y, C);
  }

  py::tuple jacobian(const py::object& x_in, bool with_conf, double cutoff) const {
    const Array x = real_array(x_in, "x");
    const auto xs = vector_arg(x, n_in(), "x");
    const auto N = static_cast<std::size_t>(n_in()), M = static_cast<std::size_t>(n_out());
    std::vector<double> y(M), J(M * N), c(M), Jc(M * N);
    reading([&] { K::jacobian(model_, xs, y, J, c, Jc, with_conf, cutoff); });
    return jacobian_tuple(y, J, c, Jc, M, N, with_conf);
  }

  /// The model in ALM's exact text format (for pickling).
  std::string text() const {
    return reading([&] { return model_.to_text(); });
  }
  Model copy() const {
    return reading([&] { return Model(model_); });
  }
  void save(const std::string& path) const {
    reading([&] { K::save(model_, path); });
  }

 protected:
  static Model make(int n_in, int n_out, const py::kwargs& params) {
    auto p = K::params(n_in, n_out);
    for (const auto& [k, v] : params) {
      const std::string key = k.template cast<std::string>();
      std::string text;
      try {
        text = as_param_text(v);
      } catch (const py::value_error& e) {
        throw py::value_error("parameter '" + key + "': " + e.what());
      }
      p.set(key, text);
    }
    return K::make(p);
  }
  Model model_;
};

// LWPR's extras: receptive fields, its diagnostics and hyper-parameters.
class PyLwpr : public PyLearner<LwprKind> {
 public:
  using PyLearner::PyLearner;

  std::vector<int> num_fields() const {
    return reading([&] { return model_.num_fields(); });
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
    const alm::lwpr::Params p = reading([&] { return model_.params(); });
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
    d["conf_extrapolation"] = p.conf_extrapolation;
    d["linear_blend"] = p.linear_blend;
    d["linear_residual"] = p.linear_residual;
    return d;
  }

  std::string repr() const {
    const auto [n, fields] = reading([&] { return std::make_pair(model_.n_data(), model_.num_fields()); });
    std::string f;
    for (int k : fields) f += (f.empty() ? "" : ", ") + std::to_string(k);
    return "alm.Lwpr(n_in=" + std::to_string(n_in()) + ", n_out=" + std::to_string(n_out()) + ", n_data=" + std::to_string(n) + ", fields=[" + f +
           "])";
  }
};

// SSGP's extras: the hyper-parameters it uses (fitted from the first samples) and its parameters.
class PySsgp : public PyLearner<SsgpKind> {
 public:
  using PyLearner::PyLearner;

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
    d["noise_std_min"] = p.noise_std_min;
    d["length_scales"] = p.length_scales;
    d["length_scale_factor"] = p.length_scale_factor;
    d["length_scale_min"] = p.length_scale_min;
    d["init_samples"] = p.init_samples;
    d["fit_hyper"] = p.fit_hyper;
    d["refit_until"] = p.refit_until;
    d["refit_lag"] = p.refit_lag;
    std::vector<double> region(p.fit_lo);
    region.insert(region.end(), p.fit_hi.begin(), p.fit_hi.end());
    d["fit_region"] = region;
    d["lambda"] = p.lambda;
    d["conf_rate"] = p.conf_rate;
    d["seed"] = p.seed;
    return d;
  }

  std::string repr() const {
    const auto [n, started] = reading([&] { return std::make_pair(model_.n_data(), model_.started()); });
    return "alm.Ssgp(n_in=" + std::to_string(n_in()) + ", n_out=" + std::to_string(n_out()) + ", n_data=" + std::to_string(n) +
           ", features=" + std::to_string(model_.params().features) + (started ? "" : ", not started") + ")";
  }
};

// What every learner's Python class has, registered once: its construction, sizes, learning,
// files, copies and pickling, and its extras' common names (params, diagnostics, repr).
template <class P>
void def_learner(py::class_<P>& c, const char* diagnostics_doc) {
  const std::string name = c.attr("__name__").template cast<std::string>();
  c.def(py::init<int, int, const py::kwargs&>(), py::arg("n_in"), py::arg("n_out"))
      .def_property_readonly(
          "n_in", [](const P& l) { return l.n_in(); }, "input dimension")
      .def_property_readonly(
          "n_out", [](const P& l) { return l.n_out(); }, "output dimension")
      .def_property_readonly(
          "n_data", [](const P& l) { return l.n_data(); }, "samples learned so far")
      .def_property_readonly("params", &P::params, ("the parameters, by the names " + name + "(...) takes (a dict)").c_str())
      .def("__repr__", &P::repr)
      .def("diagnostics", &P::diagnostics, diagnostics_doc)
      .def("novelty", &P::novelty, py::arg("x"),
           "novelty(x) -> u (n_out,): how new x is to the model, in [0, 1] (Lwpr: the share of x its active fields' projections leave "
           "unexplained, rho / (1 + rho); Ssgp: the weights' share of the predictive variance, the same for every output); 1 where "
           "nothing is known")
      .def("update", &P::update, py::arg("x"), py::arg("y"),
           "update(x, y) -> y_before: learns one sample, x (n_in,), y (n_out,) or a number; returns the prediction it made for x just "
           "before (n_out,)")
      .def("update_batch", &P::update_batch, py::arg("X"), py::arg("Y"),
           "update_batch(X, Y) -> Y_before: learns the rows of X (N, n_in) and Y (N, n_out) in order; every row is checked first, so a bad "
           "row leaves the model unchanged; returns the predictions made before each (N, n_out)")
      .def(
          "partial_fit",
          [](P& l, const py::object& X, const py::object& Y) -> P& {
            l.update_batch(X, Y);
            return l;
          },
          py::arg("X"), py::arg("Y"), py::return_value_policy::reference_internal,
          "partial_fit(X, Y) -> self: update_batch in scikit-learn's words (incremental learning, rows in order)")
      .def_static(
          "load",
          [](const std::string& path) {
            if (!std::filesystem::exists(path)) {
              PyErr_Format(PyExc_FileNotFoundError, "%s: no such model file", path.c_str());
              throw py::error_already_set();
            }
            return P(P::Kind::load(path));
          },
          py::arg("path"), (name + ".load(path) -> " + name + ": a model file save() wrote").c_str())
      .def("__copy__", [](const P& l) { return P(l.copy()); })
      .def(
          "__deepcopy__", [](const P& l, const py::dict&) { return P(l.copy()); }, py::arg("memo"))
      .def(py::pickle([](const P& l) { return py::make_tuple(py::bytes(l.text())); },
                      [name](const py::tuple& t) {
                        if (t.size() != 1) throw py::value_error(name + ": bad pickled state");
                        return P(P::Kind::from_text(t[0].cast<std::string>()));
                      }));
}

}  // namespace

void bind_learners(py::module_& m) {
  py::register_exception<alm::lwpr::Error>(m, "LwprError", PyExc_ValueError);
  py::register_exception<alm::ssgp::Error>(m, "SsgpError", PyExc_ValueError);
  py::class_<PyLwpr> lwpr(m, "Lwpr", R"(Locally weighted projection regression (Vijayakumar, D'Souza & Schaal 2005) with a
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
updates. Picklable; copy.deepcopy makes an independent model.)");
  def_learner(lwpr, "diagnostics() -> dict: rejected_updates (updates the numerical guard refused), conf_scale (kappa per output), mean_y, var_y");
  lwpr.def(
          "num_fields", [](const PyLwpr& l) { return l.num_fields(); }, "receptive fields per output: a list of n_out counts")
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
      .def("save", &PyLwpr::save, py::arg("path"), "save(path): ALM's exact format, or the reference library's XML if path ends in .xml");

  py::class_<PySsgp> ssgp(m, "Ssgp", R"(Incremental sparse-spectrum Gaussian-process regression (I-SSGPR, Gijsberts & Metta 2013):
random Fourier features of a squared-exponential kernel, the exact posterior on them updated
per sample, and a predictive standard deviation (noise plus the weights' uncertainty).

Ssgp(n_in, n_out, **params)
    params by name: features=500 (basis functions, even), signal_std, noise_std, length_scales
    ([n_in numbers]; default: from the inputs' spread), length_scale_factor, init_samples=100
    (the samples that set the standardisation and fit the hyper-parameters), fit_hyper=True,
    refit_until=25600 (refit at 2, 4, 8, ... x init_samples up to this many samples),
    refit_lag=0 (> 0: each fit on a thread of its own, swapped in this many samples later),
    fit_region ([lower bounds..., upper bounds...], 2 n_in numbers; default none: the fits learn
    from the kept samples inside this box only), lambda=1 (forgetting), noise_std_min=0.01,
    length_scale_min ([n_in numbers]; default none), conf_rate=0 (the bound's online scale), seed.
Methods as Lwpr's: update, update_batch, partial_fit, predict, predict_batch, jacobian (no
cutoff), save, load, diagnostics, params; pickle and copy.)");
  def_learner(ssgp, "diagnostics() -> dict: rejected_updates, started, length_scales, signal_std, noise_std (the last three in use)");
  ssgp.def(
          "predict", [](const PySsgp& l, const py::object& x) { return l.predict(x, 0); }, py::arg("x"),
          "predict(x) -> (y, std): mean and predictive standard deviation (inf before the start)")
      .def(
          "predict_batch", [](const PySsgp& l, const py::object& X) { return l.predict_batch(X, 0); }, py::arg("X"),
          "predict_batch(X) -> (Y, STD)")
      .def(
          "jacobian", [](const PySsgp& l, const py::object& x, bool with_conf) { return l.jacobian(x, with_conf, 0); }, py::arg("x"),
          py::arg("with_conf") = false, "jacobian(x, with_conf=False) -> (y, J) or (y, J, std, J_std): J = dy/dx has shape (n_out, n_in)")
      .def("save", &PySsgp::save, py::arg("path"), "save(path): ALM's SSGP format");
}

}  // namespace alm::python
