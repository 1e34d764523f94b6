"""ALM's learners as scikit-learn estimators: LwprRegressor and SsgpRegressor.

    from alm.sklearn import LwprRegressor, SsgpRegressor
    model = LwprRegressor(init_D=50, norm_in=[1, 1, 3, 3, 10, 10]).fit(X, y)
    y_hat, sigma = model.predict(X_test, return_std=True)

Every parameter of the learner (alm.Lwpr, alm.Ssgp) is a keyword argument with the learner's
default (None: the learner's own, for parameters whose default depends on the data's
dimension). fit(X, y) learns the rows of X once, in order, from a fresh model; partial_fit(X, y)
goes on learning them; predict(X, return_std=False) gives the prediction, and with return_std
also one standard deviation of its error per output (LWPR's confidence bound, infinite where no
trusted receptive field is active; SSGP's predictive standard deviation). y may be one output
(n,) or several (n, n_outputs): one model learns them all, as scikit-learn's multi-output
regressors do. The fitted learner is `model_` (an alm.Lwpr or alm.Ssgp), so everything it offers
(fields, diagnostics, save, jacobian) stays at hand. Estimators pickle and clone.

Importing this module imports scikit-learn (Debian's python3-sklearn); `import alm` alone does not.
"""

from typing import ClassVar, Optional, Tuple, Union

import numpy as np
from sklearn.base import BaseEstimator, RegressorMixin  # type: ignore[import]
from sklearn.utils.validation import check_is_fitted  # type: ignore[import]

from . import _alm

__all__ = ["LwprRegressor", "SsgpRegressor"]


class _AlmRegressor(RegressorMixin, BaseEstimator):
    """What both estimators share: the learner class and how parameters reach it."""

    _learner: ClassVar[Optional[Union[type[_alm.Lwpr], type[_alm.Ssgp]]]] = None  # the alm class
    _renamed: ClassVar[dict[str, str]] = {}  # estimator parameter -> the learner's name, where Python needs another
    _not_learner: ClassVar[Tuple[str, ...]] = ("cutoff",)  # the estimator's own parameters

    def _learner_params(self):
        out = {}
        for name in self.get_params(deep=False):
            if name in self._not_learner:
                continue
            value = getattr(self, name)
            if value is not None:
                out[self._renamed.get(name, name)] = value
        return out

    def _new_model(self, n_in, n_out):
        return self._learner(n_in, n_out, **self._learner_params())

    def _check_xy(self, X, y, reset):
        X, y = self._validate_data(X, y, reset=reset, multi_output=True, y_numeric=True, dtype=np.float64)
        if not reset and (y.ndim == 1) != self._one_output:
            raise ValueError(
                f"y has {'one output' if y.ndim == 1 else str(y.shape[1]) + ' outputs'}, "
                f"but {type(self).__name__} was fitted with {1 if self._one_output else self.n_outputs_}"
            )
        Y = y.reshape(-1, 1) if y.ndim == 1 else y
        if not reset and Y.shape[1] != self.n_outputs_:
            raise ValueError(f"y has {Y.shape[1]} outputs, but {type(self).__name__} was fitted with {self.n_outputs_}")
        return X, Y, y.ndim == 1

    def _learn(self, X, Y):
        self.model_.update_batch(np.ascontiguousarray(X), np.ascontiguousarray(Y))

    def fit(self, X, y):
        """Learns the rows of X (n_samples, n_features) and y (n_samples,) or (n_samples,
        n_outputs) once, in order, from a fresh model; returns self."""
        X, Y, one = self._check_xy(X, y, reset=True)
        self.model_ = self._new_model(X.shape[1], Y.shape[1])
        self.n_outputs_ = Y.shape[1]
        self._one_output = one
        self._learn(X, Y)
        return self

    def partial_fit(self, X, y):
        """Goes on learning the rows of X and y in order (the first call starts a model);
        returns self."""
        if not hasattr(self, "model_"):
            return self.fit(X, y)
        X, Y, _ = self._check_xy(X, y, reset=False)
        self._learn(X, Y)
        return self

    def predict(self, X, return_std=False):
        """The prediction for each row of X, (n_samples,) or (n_samples, n_outputs) as y was;
        with return_std, also one standard deviation of its error, the same shape."""
        check_is_fitted(self, "model_")
        X = self._validate_data(X, reset=False, dtype=np.float64)
        Y, S = self._predict_batch(np.ascontiguousarray(X))
        if self._one_output:
            Y, S = Y[:, 0], S[:, 0]
        return (Y, S) if return_std else Y

    def _more_tags(self):
        return {"multioutput": True}


class LwprRegressor(_AlmRegressor):
    """Locally weighted projection regression (Vijayakumar, D'Souza & Schaal 2005) as a
    scikit-learn regressor: alm.Lwpr with its confidence bound as the standard deviation.

    Parameters are alm.Lwpr's, with its defaults: norm_in, norm_out (None: all 1; else one
    number per input / output, which the inputs and outputs are divided by), init_D (a number:
    init_D times the identity; n_features numbers: a diagonal; or a matrix), init_alpha, w_gen,
    w_prune, penalty, diag_only, update_D, meta, meta_rate, init_lambda, final_lambda,
    tau_lambda, init_S2, add_threshold, kernel ("gaussian" or "bisquare"), confidence_model
    ("calibrated" or "reference"), conf_prior, conf_lambda, conf_rate, conf_extrapolation, linear_blend,
    linear_residual; and
    cutoff, the activation below which a field is left out of a prediction.

    LWPR learns incrementally and locally: the size of new receptive fields (init_D) is in the
    units of the inputs divided by norm_in, so scale the inputs (norm_in, or a StandardScaler
    before it) to the field size you want; one pass over few samples gives a rough model.
    """

    _learner = _alm.Lwpr

    def _more_tags(self):
        # With the defaults (init_D = 25: fields a fifth of a unit wide) one pass over scikit-learn's
        # 200-sample, 10-feature check set leaves every field untrusted: the score it asks for
        # (> 0.5 on the training data) needs init_D about 1 on standardised inputs.
        return {"multioutput": True, "poor_score": True}

    def __init__(
        self,
        norm_in=None,
        norm_out=None,
        init_D=25.0,
        init_alpha=50.0,
        w_gen=0.1,
        w_prune=1.0,
        penalty=1e-6,
        diag_only=True,
        update_D=True,
        meta=False,
        meta_rate=250.0,
        init_lambda=0.999,
        final_lambda=0.99999,
        tau_lambda=0.9999,
        init_S2=1e-10,
        add_threshold=0.5,
        kernel="gaussian",
        confidence_model="calibrated",
        conf_prior=1.0,
        conf_lambda=0.999,
        conf_rate=0.01,
        conf_extrapolation=0.0,
        linear_blend=False,
        linear_residual=False,
        cutoff=0.001,
    ):
        self.norm_in = norm_in
        self.norm_out = norm_out
        self.init_D = init_D
        self.init_alpha = init_alpha
        self.w_gen = w_gen
        self.w_prune = w_prune
        self.penalty = penalty
        self.diag_only = diag_only
        self.update_D = update_D
        self.meta = meta
        self.meta_rate = meta_rate
        self.init_lambda = init_lambda
        self.final_lambda = final_lambda
        self.tau_lambda = tau_lambda
        self.init_S2 = init_S2
        self.add_threshold = add_threshold
        self.kernel = kernel
        self.confidence_model = confidence_model
        self.conf_prior = conf_prior
        self.conf_lambda = conf_lambda
        self.conf_rate = conf_rate
        self.conf_extrapolation = conf_extrapolation
        self.linear_blend = linear_blend
        self.linear_residual = linear_residual
        self.cutoff = cutoff

    def _predict_batch(self, X):
        return self.model_.predict_batch(X, self.cutoff)


class SsgpRegressor(_AlmRegressor):
    """Incremental sparse-spectrum Gaussian-process regression (I-SSGPR, Gijsberts & Metta
    2013) as a scikit-learn regressor: alm.Ssgp with its predictive standard deviation.

    Parameters are alm.Ssgp's, with its defaults: features (basis functions, even),
    signal_std, noise_std, noise_std_min, length_scales (None: from the inputs' spread),
    length_scale_factor, length_scale_min, init_samples (the samples that set the
    standardisation and fit the hyper-parameters), fit_hyper, refit_until, refit_lag,
    fit_region (None: no box), forgetting (`lambda` in alm.Ssgp: 1 forgets nothing), conf_rate, seed.
    Before init_samples samples the model has not started: it predicts 0 with an infinite
    standard deviation.
    """

    _learner = _alm.Ssgp
    _renamed = {"forgetting": "lambda"}
    _not_learner = ()

    def __init__(
        self,
        features=500,
        signal_std=1.0,
        noise_std=0.1,
        noise_std_min=0.01,
        length_scales=None,
        length_scale_factor=1.0,
        length_scale_min=None,
        init_samples=100,
        fit_hyper=True,
        refit_until=25600,
        refit_lag=0,
        fit_region=None,
        forgetting=1.0,
        conf_rate=0.0,
        seed=1,
    ):
        self.features = features
        self.signal_std = signal_std
        self.noise_std = noise_std
        self.noise_std_min = noise_std_min
        self.length_scales = length_scales
        self.length_scale_factor = length_scale_factor
        self.length_scale_min = length_scale_min
        self.init_samples = init_samples
        self.fit_hyper = fit_hyper
        self.refit_until = refit_until
        self.refit_lag = refit_lag
        self.fit_region = fit_region
        self.forgetting = forgetting
        self.conf_rate = conf_rate
        self.seed = seed

    def _predict_batch(self, X):
        return self.model_.predict_batch(X)
