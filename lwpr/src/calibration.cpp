// The calibrated bound's statistics for a model read from a file that does not carry them (the
// reference library's XML format, ALM format 1): estimated from the reference's statistics, as
// docs/confidence.md ("Files") describes.
#include "fields.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace alm::lwpr::detail {

namespace {

// An estimate that overflowed (a model of values near the limits of a double) becomes the
// widest finite one.
double finite_or_max(double v) { return std::isfinite(v) ? v : std::numeric_limits<double>::max(); }

}  // namespace

void estimate_calibration(Model::State& m) {
  const Params& p = m.params;
  const int n = p.n_in;
  // At most the window of the residual statistics' forgetting (all of sum_w without forgetting).
  const double window = p.conf_lambda < 1.0 ? 1.0 / (1.0 - p.conf_lambda) : INFINITY;
  for (std::size_t d = 0; d < m.outputs.size(); ++d) {
    Output& o = m.outputs[d];
    o.kappa = 1.0;
    // s_0^2: the spread of the fields' output means plus their mean leave-one-out error, each
    // field weighted by its samples (normalised units).
    double sw = 0.0, mean = 0.0, spread = 0.0, mse = 0.0;
    for (Field& f : o.fields) {
      const int R = f.n_pred(n);
      const double cv = f.sum_w[R - 1] > 0.0 ? f.sum_e_cv2[R - 1] / f.sum_w[R - 1] : 0.0;
      if (cv > 0.0) {
        f.err_w = std::min(f.sum_w[R - 1], window);
        f.err_s2 = finite_or_max(f.err_w * cv);
        // the prior forgotten over the field's samples, as if each had brought a residual
        f.prior_w = p.conf_prior * std::pow(p.conf_lambda, f.n_data[0]);
      } else {
        f.err_w = f.err_s2 = 0.0;  // no residuals yet: the prior alone
        f.prior_w = p.conf_prior;
      }
      if (!(f.err_w + f.prior_w > 0.0)) f.prior_w = p.conf_prior;
      const double w = f.n_data[0];
      if (!(w > 0.0)) continue;
      sw += w;
      const double delta = f.beta0 - mean;
      mean += delta * (w / sw);
      spread += w * delta * (f.beta0 - mean);
      mse += w * cv;
    }
    const double no = p.norm_out[static_cast<Eigen::Index>(d)];
    const auto k = static_cast<Eigen::Index>(d);
    m.mean_y[k] = sw > 0.0 ? mean * no : 0.0;
    m.var_y[k] = sw > 0.0 ? finite_or_max((spread + mse) / sw * no * no) : 0.0;
  }
  m.rejected_updates = 0;
}

}  // namespace alm::lwpr::detail
