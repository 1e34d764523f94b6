// The `alm` module's runs: alm.run, alm.load_run, alm.read_steps, the scores and the true
// dynamics of a configuration's plant.
#include "strategy_support.hpp"

#include <alm/experiment/config.hpp>
#include <alm/experiment/family_choices.hpp>
#include <alm/experiment/manifest.hpp>
#include <alm/experiment/run.hpp>
#include <alm/experiment/steps_csv.hpp>
#include <alm/io/atomic_file.hpp>
#include <alm/learn/nmse.hpp>

#include <pybind11/stl.h>

#include <cctype>
#include <filesystem>

namespace alm::python {

namespace {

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

bool run_experiment(const py::object& config, const std::string& out_dir, const py::kwargs& overrides) {
  namespace fs = std::filesystem;
  std::vector<std::string> sets;
  std::vector<std::pair<std::string, std::string>> wording;  // "--set key" -> how Python said it
  alm::experiment::RunOptions o;
  auto failure = std::make_shared<PythonFailure>();
  for (const auto& [k, v] : overrides) {
    if (k.cast<std::string>() == "strategy" && !py::isinstance<py::str>(v)) {  // a strategy written in Python
      sets.push_back("strategy=\"" + python_name(py::reinterpret_borrow<py::object>(v), "strategy") + "\"");
      o.explorer = python_explorer(py::reinterpret_borrow<py::object>(v), failure);
      continue;
    }
    if (k.cast<std::string>() == "curriculum" && !py::isinstance<py::str>(v)) {  // a curriculum written in Python
      sets.push_back("curriculum=\"" + python_name(py::reinterpret_borrow<py::object>(v), "curriculum") + "\"");
      o.curriculum = python_curriculum(py::reinterpret_borrow<py::object>(v), failure);
      continue;
    }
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
  o.out_dir = out_dir;
  alm::experiment::RunResult r;
  try {
    py::gil_scoped_release release;
    r = alm::experiment::run(c, o);
  } catch (const std::exception&) {
    failure->raise_if_any();  // a Python strategy's or curriculum's own exception, as it raised it
    throw;
  }
  return r.complete;
}

// A run directory as NumPy: its summary, trials and steps (structured arrays, one field per
// column), its resolved configuration, and whether it finished.
PyObject* g_damaged_run = nullptr;  // alm.DamagedRun

// "verified" or "no manifest" (a run made before manifests, or one that did not finish); a
// damaged run raises alm.DamagedRun naming each file that does not match.
std::string verify_run(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) {
    PyErr_Format(PyExc_FileNotFoundError, "%s: no such run directory", dir.c_str());
    throw py::error_already_set();
  }
  alm::experiment::RunCheck c;
  {
    py::gil_scoped_release release;
    c = alm::experiment::check_run(dir);
  }
  if (c.state == alm::experiment::RunCheck::damaged) {
    PyErr_SetString(g_damaged_run, (c.what(dir) + " (alm.load_run(..., verify=False) reads it as it is)").c_str());
    throw py::error_already_set();
  }
  return c.state == alm::experiment::RunCheck::verified ? "verified" : "no manifest";
}

py::dict load_run(const std::string& dir, bool verify) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) {
    PyErr_Format(PyExc_FileNotFoundError, "%s: no such run directory", dir.c_str());
    throw py::error_already_set();
  }
  if (verify) (void)verify_run(dir);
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
    py::object t;
    try {
      t = np.attr("genfromtxt")(p.string(), py::arg("delimiter") = ",", py::arg("names") = true, py::arg("dtype") = py::none(),
                                py::arg("encoding") = "utf-8");
    } catch (py::error_already_set& e) {
      ctx.attr("__exit__")(py::none(), py::none(), py::none());
      if (!e.matches(PyExc_ValueError) && !e.matches(PyExc_UnicodeDecodeError)) throw;
      // numpy names the line ("Line #5 (got 3 columns instead of 9)"), not the file; its spacing collapsed
      std::string what;
      for (char c : py::str(e.value()).cast<std::string>())
        if (!std::isspace(static_cast<unsigned char>(c)) || (!what.empty() && what.back() != ' ')) what += std::isspace(static_cast<unsigned char>(c)) ? ' ' : c;
      throw py::value_error(p.string() + ": " + what);
    }
    ctx.attr("__exit__")(py::none(), py::none(), py::none());
    return np.attr("atleast_1d")(t);
  };
  py::dict out;
  py::object summary = py::none();
  if (fs::exists(d / "summary.json")) {
    const std::string path = (d / "summary.json").string();
    try {
      summary = json.attr("loads")(alm::io::read_file(path));
    } catch (py::error_already_set& e) {
      if (!e.matches(PyExc_ValueError)) throw;
      const py::object v = e.value();  // json.JSONDecodeError: its line, column and message
      throw py::value_error(path + ":" + py::str(v.attr("lineno")).cast<std::string>() + ": not readable JSON (" + v.attr("msg").cast<std::string>() +
                            ", column " + py::str(v.attr("colno")).cast<std::string>() + ")");
    }
  }
  out["summary"] = summary;
  out["complete"] = fs::exists(d / "summary.json");
  out["incomplete"] = fs::exists(d / "INCOMPLETE") ? py::cast(alm::io::read_file((d / "INCOMPLETE").string())) : py::none();
  out["config"] = alm::io::read_file((d / "config.toml").string());
  out["trials"] = table("trials.csv");
  out["steps"] = table("steps.csv");
  // an adaptive curriculum's choices (read by the runs' own reader: a damaged row is a ValueError
  // naming family_choices.csv:LINE), one entry per candidate of every trial
  py::object choices = py::none();
  try {
    const auto read = alm::experiment::family_choices::read(dir);
    if (!read.empty()) {
      std::vector<long> trial, candidate;
      std::vector<bool> chosen;
      std::vector<double> score;
      std::vector<const std::vector<double>*> points;
      for (const auto& [t, c] : read)
        for (std::size_t k = 0; k < c.points.size(); ++k)
          trial.push_back(t), candidate.push_back(static_cast<long>(k) + 1), chosen.push_back(k == c.chosen), score.push_back(c.scores[k]),
              points.push_back(&c.points[k]);
      const auto n = static_cast<py::ssize_t>(trial.size()), dims = static_cast<py::ssize_t>(points.front()->size());
      py::array_t<double> u({n, dims});
      for (py::ssize_t i = 0; i < n; ++i)
        for (py::ssize_t j = 0; j < dims; ++j) u.mutable_at(i, j) = (*points[static_cast<std::size_t>(i)])[static_cast<std::size_t>(j)];
      py::dict c;
      c["trial"] = py::array_t<long>(n, trial.data());
      c["candidate"] = py::array_t<long>(n, candidate.data());
      c["chosen"] = np.attr("array")(py::cast(chosen), py::arg("dtype") = "bool");
      c["score"] = py::array_t<double>(n, score.data());
      c["points"] = u;
      choices = c;
    }
  } catch (const std::runtime_error& e) {
    throw py::value_error(e.what());
  }
  out["choices"] = choices;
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

void bind_runs(py::module_& m) {
  py::register_exception<alm::experiment::ConfigError>(m, "ConfigError", PyExc_ValueError);
  m.def("read_steps", &read_steps, py::arg("path"),
        R"(read_steps(path) -> numpy structured array: a run's steps.csv, one field per column.
    Integers for step, trial, trusted, setpoint and rfs, text for mode, floats for the rest (nan
    where a step has no value). Read by the runs' own reader: a damaged file is a ValueError
    naming steps.csv:LINE; a missing one FileNotFoundError.)");
  g_damaged_run = PyErr_NewExceptionWithDoc("alm._alm.DamagedRun",
                                            "A finished run whose files do not match its manifest (manifest.json): a file truncated, "
                                            "edited or missing. A ValueError.",
                                            PyExc_ValueError, nullptr);
  m.attr("DamagedRun") = py::handle(g_damaged_run);
  m.def("verify_run", &verify_run, py::arg("run_dir"),
        R"(verify_run(run_dir) -> str: checks a run's files against its manifest (manifest.json:
    the size and SHA-256 of every file the run wrote, written when it finished). "verified", or
    "no manifest" for a run that has none (it did not finish, or was made by ALM 0.9 or earlier).
    A file that does not match raises alm.DamagedRun (a ValueError) naming it.)");
  m.def("_load_run", &load_run, py::arg("run_dir"), py::arg("verify") = true,
        R"(load_run(run_dir, verify=True) -> dict: a run directory as NumPy.
    summary: summary.json as a dict (None if the run did not finish); complete: whether it did;
    incomplete: why it stopped (INCOMPLETE's text) or None; config: the resolved configuration
    (TOML text); trials, steps: trials.csv and steps.csv as structured arrays, one field per
    column (steps["q0"], steps["mode"], ...; steps as read_steps reads it); choices: an adaptive
    curriculum's family_choices.csv as a dict of arrays, one entry per candidate of every trial
    (trial, candidate from 1, chosen (bool), score (larger: preferred), points (n x d, the
    candidate's point in the family's [0, 1]^d)), or None where the run has none.
    Raises FileNotFoundError for a missing directory, ValueError for one that is not a run's,
    alm.DamagedRun where verify and a file does not match the run's manifest.)");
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
  m.def("_run", &run_experiment, py::arg("config"), py::arg("out_dir"),
        "_run(config, out_dir, **overrides) -> bool: the run alm.run makes (whether it finished); alm.run reads its records back");
}

}  // namespace alm::python
