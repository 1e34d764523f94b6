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
#include "strategy_support.hpp"

// Compiled as alm._alm; python/alm/__init__.py makes it the package `alm`.
PYBIND11_MODULE(_alm, m) {
  m.doc() = "ALM: active learning in motor control — LWPR with confidence bounds, and experiment runs";
  alm::python::bind_learners(m);
  alm::python::bind_runs(m);
  alm::python::bind_strategies(m);
  alm::python::bind_curricula(m);
}
