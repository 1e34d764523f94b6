// The state behind alm::ssgp::Model and the kernels that work on it.
#pragma once

#include "alm/ssgp.hpp"

#include <Eigen/Core>

#include <random>
#include <vector>

namespace alm::ssgp::detail {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace alm::ssgp::detail

namespace alm::ssgp {

struct Model::State {
  Params params;
  std::int64_t n_data = 0;
  long rejected = 0;
  bool started = false;
  // Before the start: the samples that will set the standardisation and the hyper-parameters;
  // after it, while refits are due (next_refit > 0), every sample so far (the next refit's).
  std::vector<Eigen::VectorXd> buffer_x, buffer_y;
  std::int64_t next_refit = 0;  ///< refit when this many samples are kept; 0: no more refits
  // after it
  std::vector<double> scales;  ///< (N) length scales in use
  double sf = 1.0, sn = 0.1;   ///< signal and noise standard deviations in use (standardised units)
  Eigen::VectorXd mean_y, std_y;  ///< (M) output standardisation
  detail::RowMatrix omega;     ///< (D/2 x N) frequencies
  /// The upper Cholesky factor of A = sn^2 I + sum phi phi^T, packed by rows: row k's entries
  /// k..D-1 are contiguous (D (D + 1) / 2 numbers); R_row(k)[j] is R(k, j) for j >= k.
  std::vector<double> R;
  double* R_row(int k) { return R.data() + row_offset(k); }
  const double* R_row(int k) const { return R.data() + row_offset(k); }
  std::size_t row_offset(int k) const {
    const auto d = static_cast<std::size_t>(params.features), kk = static_cast<std::size_t>(k);
    return kk * (d - 1) - kk * (kk - 1) / 2;  // (offset of row k) - k; 0 for k = 0
  }
  detail::RowMatrix u;         ///< (D x M) R^-T b
  Eigen::VectorXd kappa;       ///< (M) the bound's online scale (Params::conf_rate)
  // update scratch
  Eigen::VectorXd phi, yn;
};

}  // namespace alm::ssgp

namespace alm::ssgp::detail {

using State = Model::State;

void draw_frequencies(State& s);
/// Fixes the standardisation and the scales from the buffered samples, draws the frequencies,
/// and learns the buffer; keeps it if refits are due.
void start(State& s);
/// The standardisation and hyper-parameters from the kept samples, new frequencies, R and u rebuilt.
void fit_and_rebuild(State& s);
/// R and u from the kept samples (with the scales, sf, sn and frequencies in use).
void rebuild(State& s);
/// The kept-sample count at which the next refit is due after `kept`, 0 if none is.
std::int64_t next_refit(const Params& p, std::int64_t kept);
void release_kept(State& s);
/// The D basis functions at x into phi.
void features(const State& s, const double* x, double* phi);
/// One sample into R and u (after the start); false (and counted if `count`) if it is refused.
/// With `before`, the prediction's mean for x just before it, from the rotations.
bool learn(State& s, const Eigen::VectorXd& x, const Eigen::VectorXd& y, bool count, Eigen::VectorXd* before);
struct Hyper {
  std::vector<double> ell;
  double sf = 1.0, sn = 0.1;
  double nlml = 0.0;  ///< the negative log marginal likelihood there (without its constant)
};
/// Maximises the exact GP's marginal likelihood on (X, Y) (Y: standardised, one column per
/// output, all sharing K) from `start`; returns the best point found. Each length scale stays
/// within a factor of 1000 of its start and at or above ell_min (empty: no floor; start at or
/// above it); sf within [0.1, 10], sn within [sn_min, 2] (sn_min < 2).
Hyper fit_hyper(const std::vector<Eigen::VectorXd>& X, const Eigen::MatrixXd& Y, const Hyper& start, int iterations,
                const std::vector<double>& ell_min = {}, double sn_min = 0.01);

/// z = R^-T phi; returns |z|^2.
double solve_transposed(const State& s, const double* phi, double* z);

}  // namespace alm::ssgp::detail
