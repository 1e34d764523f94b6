"""ALM: active learning in motor control — LWPR and the sparse-spectrum GP with confidence
bounds, and experiment runs, on NumPy arrays.

    import alm
    m = alm.Lwpr(2, 1, init_D=50, init_alpha=250, w_gen=0.2)
    m.update(x, y)                 # one sample; returns the prediction made just before
    y, conf = m.predict(x)         # conf = inf where no trusted field is active
    Y, C = m.predict_batch(X)      # X (N, n_in) -> (N, n_out), (N, n_out)
    g = alm.Ssgp(21, 7, features=500)   # the same calls
    r = alm.run("configs/particle.toml", out_dir="runs/x", seed=3)   # an alm.Run: r.summary, r.steps, ...
    r = alm.load_run("runs/x")                                        # the same, read back
    alm.run("configs/arm2.toml", "runs/y", strategy=MyStrategy())     # a strategy written in Python (alm.Strategy)
    alm.run("configs/arm2.toml", "runs/z", curriculum=MyCurriculum()) # a curriculum written in Python (alm.Curriculum)

    from alm.sklearn import LwprRegressor, SsgpRegressor   # scikit-learn estimators

The learners and runs are compiled (alm._alm); alm.sklearn is Python over them.
"""

from ._alm import (  # noqa: F401
    Candidate,
    ConfigError,
    Context,
    DamagedRun,
    Gains,
    Mode,
    Prediction,
    Step,
    Lwpr,
    LwprError,
    ModelView,
    Random,
    Ssgp,
    SsgpError,
    model_file,
    nmse,
    read_steps,
    running_nmse,
    true_inverse_dynamics,
    verify_run,
)

from .runs import Run, load_run, run  # noqa: F401
from .curriculum import Curriculum  # noqa: F401
from .strategy import Strategy  # noqa: F401

# The classes say they are alm's (their repr, and what pickles name), not the compiled part's.
for _c in (Candidate, ConfigError, Context, DamagedRun, Gains, Lwpr, LwprError, Mode, ModelView, Prediction, Random, Ssgp, SsgpError, Step):
    _c.__module__ = "alm"
del _c
