// The state behind alm::ssgp::Model and the kernels that work on it.
#pragma once

#include "alm/ssgp.hpp"

#include <Eigen/Core>

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

namespace alm::ssgp::detail {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct RefitJob;
/// The pending fit (Params::refit_lag) and the thread that makes it: one worker per model,
/// started with the model's first fit and kept for the next ones (starting a thread costs 70 to
/// 160 us on this machine, more than an update). A copy of a model holds neither: the copy
/// makes its own fit when it next learns (the fit depends on the samples only). Ending stops
/// and joins the worker.
class RefitSlot {
 public:
  RefitSlot() = default;
  RefitSlot(const RefitSlot&) noexcept {}
  RefitSlot& operator=(const RefitSlot&) {
    reset();
    return *this;
  }
  ~RefitSlot();
  /// Runs task on the worker (starting it if there is none), after what was handed to it before.
  void post(std::function<void()> task);
  void start();  ///< starts the worker if there is none
  void reset();  ///< stops the pending fit (if any) and drops it and the spare; the worker stays
  std::shared_ptr<RefitJob> job;  // never shared: a copy holds none (shared_ptr for the incomplete type)
  std::shared_ptr<Model::State> spare;  ///< the posterior the last swap replaced: the next fit's memory

 private:
  std::thread worker_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> tasks_;
  bool quit_ = false;
};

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
  /// With refit_lag: a fit of the first fit_at kept samples is pending, swapped in just before
  /// sample fit_at + refit_lag is learned (0: none pending; next_refit is 0 meanwhile).
  std::int64_t fit_at = 0;
  detail::RefitSlot refit;  ///< after the buffers, so that its thread ends before they go
  /// With refit_lag, after the last fit: the kept samples being freed, a few per update.
  std::vector<Eigen::VectorXd> freeing_x, freeing_y;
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
/// The first n of a run of kept samples (x (N), y (M) each).
struct Samples {
  const Eigen::VectorXd* x;
  const Eigen::VectorXd* y;
  std::size_t n;
};
inline Samples kept_samples(const State& s) { return {s.buffer_x.data(), s.buffer_y.data(), s.buffer_x.size()}; }

/// Fixes the standardisation and the scales from the buffered samples, draws the frequencies,
/// and learns the buffer; keeps it if refits are due.
void start(State& s);
/// The standardisation and hyper-parameters from `kept`, new frequencies, R and u rebuilt from it.
void fit_and_rebuild(State& s, Samples kept);
/// R and u from `kept` (with the scales, sf, sn and frequencies in use).
void rebuild(State& s, Samples kept);
/// The kept-sample count at which the next refit is due after `kept`, 0 if none is.
std::int64_t next_refit(const Params& p, std::int64_t kept);
/// Where the fits stand with `kept` samples kept (refit_lag included): the pending fit's sample
/// count (0: none) and the next one due (0: none, or one is pending).
struct Schedule {
  std::int64_t pending = 0, next = 0;
};
Schedule schedule_at(const Params& p, std::int64_t kept, bool started);
/// With refit_lag: starts the thread for the pending fit (s.fit_at), the samples kept so far
/// handed to it; reserves the buffers so that they do not move until the swap.
void launch_refit(State& s);
/// With refit_lag: reserves the kept buffers for every sample they will hold before the last
/// fit's swap, so that they never move (the start's update calls it).
void reserve_kept(State& s);
/// Frees a few of the samples kept before the last fit (with refit_lag), so that no update
/// frees tens of thousands at once.
void free_some_kept(State& s);
/// Hands the samples kept since to the pending fit's thread.
void publish_kept(State& s);
/// Waits for the pending fit (making it here if no thread is on it) and swaps it in.
void finish_refit(State& s);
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
