// shifting_setpoint: the shifting setpoint algorithm (SSA) of Schaal & Atkeson (1994), the
// thesis's point of comparison (section 4.1.1), for a reach task on a plant that can be reset.
//
// SSA learns a one-step *forward* model x_{i+1} = f(x_i, tau) by memory-based locally weighted
// regression (LWR) and moves with a chain of LQ controllers, one per setpoint; it never uses the
// inverse model the task asks (which still learns from every action, so that every strategy is
// scored the same way). Each control step is one stage, its goal the next state of the task's
// plan, x_goal = (q + dt qd, qd + dt qdd_desired) (step 7: the goals follow the trajectory):
//   1. Where the forward model is not confident at the current state x_i and the last stage's
//      torque, `random_actions` one-step random actions N(tau_last, spread^2) from x_i, the plant
//      reset to x_i after each.
//   2. Every one-step action ever taken trains the LWR forward model (all of it is in memory).
//   3. The setpoint is the tuple (x_s = x_i, tau_s, x_{s+1}) of those actions whose prediction
//      interval is the narrowest.
//   4. The LQ controller tau = K (x - x_s) + tau_s of the setpoint's local linear model
//      x_{i+1} ~ x_{s+1} + A (x - x_s) + B (tau - tau_s): the infinite-horizon LQ regulator of
//      (A, B), state and torque weighted by the model's kernel widths. `lq_actions` one-step
//      actions with it from states x_s + N(0, perturb^2) (plus N(0, lq_spread^2) on the torque, so
//      that the data tell A from B) add to the cloud around the setpoint.
//   5. The setpoint's output x_{s+1} shifts towards x_goal by Gauss-Newton steps on the model,
//      tau_s += shift_rate (B'B + r I)^-1 B' (x_goal - x_{s+1}), re-fitting the local model (and so
//      the LQ controller) at each new tau_s, while the model stays confident there.
//   6. Where the confidence fails, `lq_actions` more one-step actions with the LQ controller
//      around the torque that failed; then step 5 again (at most max_rounds rounds), until a shift
//      would move the torque by less than `tolerance` (the setpoint's output is as close to the
//      goal as the plant's controls allow).
//   7. The stage acts: tau_s from x_s, a controlled step; the next stage has the next goal.
//
// Confidence (the thesis's "prediction interval", compared with the run's theta like every other
// strategy's bound): the LWR prediction interval of the next velocity (Schaal & Atkeson 1994:
// weighted residuals over the effective degrees of freedom, widened by the query's leverage),
// mapped into torque by the local model's (B_v)^-1, with one pseudo-sample of prior variance
// prior_sd^2 (in torque) so that a fit to few, noiseless points is not taken as certain.
//
// Where the thesis's outline leaves room, ALM's reading: step 3 chooses among the tuples of the
// current state (the robot is there; a setpoint elsewhere would need a reset the task does not
// make); step 1 is skipped where the model is already confident at the state (otherwise every
// control step would cost `random_actions` samples); and the model's inputs are the commanded
// torque (a plant that clips it, plant.max_force, is learned as the command's effect).
#include "strategies.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <cmath>
#include <limits>
#include <vector>

namespace alm::explore {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The one-step forward model: locally weighted linear regression over every transition in
// memory, inputs (q, qd, tau), outputs the change of state (q, qd)_{i+1} - (q, qd)_i.
class ForwardLwr {
 public:
  ForwardLwr(int n, const ShiftParams& p) : n_(n), p_(p) {
    h_.resize(3 * n);
    h_.head(n).setConstant(p.width_q);
    h_.segment(n, n).setConstant(p.width_qd);
    h_.tail(n).setConstant(p.width_tau);
  }

  void add(const Eigen::VectorXd& x, const Eigen::VectorXd& tau, const Eigen::VectorXd& next) {
    for (int d = 0; d < 2 * n_; ++d) z_.push_back(x[d]);
    for (int d = 0; d < n_; ++d) z_.push_back(tau[d]);
    for (int d = 0; d < 2 * n_; ++d) y_.push_back(next[d] - x[d]);
  }
  long size() const { return static_cast<long>(y_.size()) / (2 * n_); }

  // The local linear model at (x, tau).
  struct Local {
    Eigen::VectorXd next;  ///< (2n) predicted next state
    Eigen::MatrixXd A, B;  ///< d next / d x (2n x 2n), d next / d tau (2n x n)
    Eigen::VectorXd conf;  ///< (n) one sigma of the next velocity, in torque (inf: no support)
  };

  Local fit(const Eigen::VectorXd& x, const Eigen::VectorXd& tau, double prior_sd) const {
    const int in = 3 * n_, out = 2 * n_, p = in + 1;
    Eigen::VectorXd zq(in);
    zq << x, tau;
    Local L;
    L.next = x;
    L.A = Eigen::MatrixXd::Identity(out, out);
    L.B = Eigen::MatrixXd::Zero(out, n_);
    L.conf = Eigen::VectorXd::Constant(n_, kInf);
    const long N = size();
    if (N == 0) return L;

    // pass 1: the weighted normal equations in coordinates centred on the query, scaled by the widths
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(p, p), b = Eigen::MatrixXd::Zero(p, out);
    Eigen::VectorXd phi(p), w(N);
    double sum_w = 0;
    for (long i = 0; i < N; ++i) {
      w[i] = weight(i, zq, phi);
      if (w[i] == 0) continue;
      sum_w += w[i];
      M.selfadjointView<Eigen::Lower>().rankUpdate(phi, w[i]);
      b.noalias() += w[i] * phi * Eigen::Map<const Eigen::VectorXd>(&y_[i * out], out).transpose();
    }
    for (int d = 1; d < p; ++d) M(d, d) += p_.ridge;
    M.triangularView<Eigen::StrictlyUpper>() = M.transpose();
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(M);
    if (ldlt.info() != Eigen::Success || !(sum_w > 0)) return L;
    const Eigen::MatrixXd beta = ldlt.solve(b);
    const Eigen::MatrixXd P = ldlt.solve(Eigen::MatrixXd::Identity(p, p));

    // pass 2: weighted residuals and the effective number of parameters
    Eigen::VectorXd ssr = Eigen::VectorXd::Zero(out);
    double p_eff = 0;
    for (long i = 0; i < N; ++i) {
      if (w[i] == 0) continue;
      weight(i, zq, phi);
      const Eigen::VectorXd r = Eigen::Map<const Eigen::VectorXd>(&y_[i * out], out) - beta.transpose() * phi;
      ssr += w[i] * r.cwiseAbs2();
      p_eff += w[i] * w[i] * phi.dot(P * phi);
    }

    L.next = x + beta.row(0).transpose();
    for (int d = 0; d < in; ++d) {
      const Eigen::VectorXd slope = beta.row(d + 1).transpose() / h_[d];
      if (d < out)
        L.A.col(d) += slope;
      else
        L.B.col(d - out) = slope;
    }
    if (!L.next.allFinite() || !L.A.allFinite() || !L.B.allFinite()) {
      L.next = x;
      return L;
    }

    // the next velocity's interval, mapped into torque by (B_v)^-1 (velocity error -> torque error)
    const double dof = sum_w - p_eff;
    const Eigen::MatrixXd Bv = L.B.bottomRows(n_);
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(Bv);
    if (!(dof > 0) || !lu.isInvertible()) return L;
    const Eigen::MatrixXd Binv = lu.inverse();
    const double leverage = 1.0 + P(0, 0);
    for (int j = 0; j < n_; ++j) {
      double s2 = 0;
      for (int k = 0; k < n_; ++k) s2 += Binv(j, k) * Binv(j, k) * ssr[n_ + k];
      L.conf[j] = std::sqrt((s2 + prior_sd * prior_sd) / (dof + 1.0) * leverage);
    }
    return L;
  }

 private:
  // Gaussian weight of memory point i for the query zq; phi = (1, (z_i - zq) / h).
  double weight(long i, const Eigen::VectorXd& zq, Eigen::VectorXd& phi) const {
    const int in = 3 * n_;
    phi[0] = 1.0;
    double d2 = 0;
    for (int d = 0; d < in; ++d) {
      const double u = (z_[i * in + d] - zq[d]) / h_[d];
      phi[d + 1] = u;
      d2 += u * u;
    }
    return d2 > 50.0 ? 0.0 : std::exp(-0.5 * d2);
  }

  int n_;
  ShiftParams p_;
  Eigen::VectorXd h_;
  std::vector<double> z_, y_;  ///< inputs (3n) and outputs (2n) of every transition, row after row
};

class ShiftingSetpoint final : public Explorer {
 public:
  explicit ShiftingSetpoint(const ShiftParams& p) : p_(p) {}
  std::string name() const override { return "shifting_setpoint"; }
  bool supports(TaskKind k) const override { return k == TaskKind::reach; }

  void begin_trial(Context&) override { tau_last_.resize(0); }

  bool step(Context& c, const Step& s) override {
    const int n = c.dof();
    if (!model_) model_.emplace(n, p_);
    if (tau_last_.size() != n) tau_last_ = Eigen::VectorXd::Zero(n);
    Eigen::VectorXd x(2 * n), goal(2 * n);
    x << s.q, s.qd;
    goal << s.q + c.dt() * s.qd, s.qd + c.dt() * s.qdd_desired;

    Eigen::VectorXd tau = tau_last_;
    auto local = model_->fit(x, tau, p_.prior_sd);
    bool explored = false;
    if (!confident(c, tau, local)) {
      explored = true;
      c.begin_setpoint();
      // 1. one-step random actions from x, reset after each
      std::vector<Eigen::VectorXd> tried;
      for (long k = 0; k < p_.random_actions; ++k) {
        Eigen::VectorXd u = tau_last_;
        for (int j = 0; j < n; ++j) u[j] += c.rng().normal(0.0, p_.prior_sd);
        one_step(c, s.q, s.qd, u);
        tried.push_back(std::move(u));
      }
      // 2-3. the tuple with the narrowest prediction interval is the setpoint
      tau = tried.front();
      local = model_->fit(x, tau, p_.prior_sd);
      for (const auto& u : tried) {
        auto l = model_->fit(x, u, p_.prior_sd);
        if (l.conf.maxCoeff() < local.conf.maxCoeff()) {
          tau = u;
          local = std::move(l);
        }
      }
      // 4. the setpoint's LQ controller adds to the cloud around it
      lq_cloud(c, s, tau, local);
      local = model_->fit(x, tau, p_.prior_sd);
    }

    // 5-6. shift the setpoint's output towards the goal while the model is confident; clouds
    // where it stops
    for (long round = 0; round < p_.max_rounds; ++round) {
      const Shift sh = shift(c, x, goal, tau, local);
      if (sh.reached) break;
      if (!explored) {
        explored = true;
        c.begin_setpoint();
      }
      lq_cloud(c, s, sh.failed_tau, sh.failed);
      local = model_->fit(x, tau, p_.prior_sd);
    }
    if (explored) c.end_setpoint();

    // 7. act on the setpoint's controller from x_s = x
    c.set_state(s.q, s.qd);
    c.act(tau, Mode::controlled, s.qdd_desired, &s.p, Gains::low);
    remember(x, tau, c);
    tau_last_ = tau;
    return true;
  }

 private:
  struct Shift {
    bool reached = false;
    Eigen::VectorXd failed_tau;  ///< where the confidence failed
    ForwardLwr::Local failed;
  };

  bool confident(Context& c, const Eigen::VectorXd& tau, const ForwardLwr::Local& l) const {
    Prediction p;
    p.tau = tau;
    p.conf = l.conf;
    p.finite = l.conf.allFinite();
    return c.trusted(p);
  }

  // The Gauss-Newton step in torque that brings the local model's output to the goal.
  Eigen::VectorXd towards(const ForwardLwr::Local& l, const Eigen::VectorXd& goal) const {
    const int n = static_cast<int>(l.B.cols());
    const Eigen::MatrixXd G = l.B.transpose() * l.B + 1e-12 * Eigen::MatrixXd::Identity(n, n);
    return G.ldlt().solve(l.B.transpose() * (goal - l.next));
  }

  // Step 5: shifts tau (and the local model with it) towards the goal.
  Shift shift(Context& c, const Eigen::VectorXd& x, const Eigen::VectorXd& goal, Eigen::VectorXd& tau, ForwardLwr::Local& local) const {
    Shift out;
    for (long k = 0; k < p_.max_shifts; ++k) {
      if (!confident(c, tau, local)) {
        out.failed_tau = tau;
        out.failed = local;
        return out;
      }
      const Eigen::VectorXd step = towards(local, goal);
      if (!step.allFinite()) break;
      if (step.cwiseAbs().maxCoeff() < p_.tolerance) {
        out.reached = true;
        return out;
      }
      const Eigen::VectorXd next = tau + p_.shift_rate * step;
      auto l = model_->fit(x, next, p_.prior_sd);
      if (!confident(c, next, l)) {
        out.failed_tau = next;
        out.failed = std::move(l);
        return out;
      }
      tau = next;
      local = std::move(l);
    }
    // out of shifts: as close as the budget allows
    out.reached = true;
    return out;
  }

  // Steps 4 and 6: one-step actions with the LQ controller around (x_s, tau_s), from perturbed
  // states, each learned by both models.
  void lq_cloud(Context& c, const Step& s, const Eigen::VectorXd& tau_s, const ForwardLwr::Local& l) {
    const int n = c.dof();
    const Eigen::MatrixXd K = lq_gain(l);
    Eigen::VectorXd dx(2 * n);
    for (long k = 0; k < p_.lq_actions; ++k) {
      for (int d = 0; d < 2 * n; ++d) dx[d] = c.rng().normal(0.0, p_.perturb);
      Eigen::VectorXd u = tau_s + K * dx;
      for (int j = 0; j < n; ++j) u[j] += c.rng().normal(0.0, p_.lq_spread);
      one_step(c, s.q + dx.head(n), s.qd + dx.tail(n), u);
    }
    c.set_state(s.q, s.qd);
  }

  // The LQ regulator of the local linear model, tau - tau_s = K (x - x_s): the gain of the
  // discrete algebraic Riccati equation for (A, B) with Q and R the inverse squares of the
  // forward model's kernel widths (its scales of state and torque), by value iteration. Zero
  // where the local model is not stabilisable (the iteration does not settle).
  Eigen::MatrixXd lq_gain(const ForwardLwr::Local& l) const {
    const int n = static_cast<int>(l.B.cols());
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, 2 * n);
    if (!l.A.allFinite() || !l.B.allFinite()) return K;
    Eigen::VectorXd q(2 * n);
    q << Eigen::VectorXd::Constant(n, 1.0 / (p_.width_q * p_.width_q)), Eigen::VectorXd::Constant(n, 1.0 / (p_.width_qd * p_.width_qd));
    const Eigen::MatrixXd Q = q.asDiagonal();
    const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(n, n) / (p_.width_tau * p_.width_tau);
    Eigen::MatrixXd P = Q;
    for (int it = 0; it < 20000; ++it) {
      const Eigen::MatrixXd BtP = l.B.transpose() * P;
      const Eigen::MatrixXd gain = (R + BtP * l.B).ldlt().solve(BtP * l.A);
      const Eigen::MatrixXd next = Q + l.A.transpose() * P * (l.A - l.B * gain);
      if (!next.allFinite()) return K;
      const double change = (next - P).cwiseAbs().maxCoeff(), size = next.cwiseAbs().maxCoeff();
      P = 0.5 * (next + next.transpose());
      if (change <= 1e-10 * size) {
        K = -gain;
        return K.allFinite() ? K : Eigen::MatrixXd::Zero(n, 2 * n);
      }
    }
    return K;
  }

  // One exploring action from (q, qd), learned by the forward model.
  void one_step(Context& c, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& u) {
    c.set_state(q, qd);
    Eigen::VectorXd x(2 * q.size());
    x << q, qd;
    c.act(u, Mode::exploring, Eigen::VectorXd(), nullptr, Gains::low);
    remember(x, u, c);
  }

  void remember(const Eigen::VectorXd& x, const Eigen::VectorXd& u, Context& c) {
    Eigen::VectorXd next(x.size());
    next << c.q(), c.qd();
    model_->add(x, u, next);
  }

  ShiftParams p_;
  std::optional<ForwardLwr> model_;
  Eigen::VectorXd tau_last_;
};

}  // namespace

std::unique_ptr<Explorer> make_shifting_setpoint(const ShiftParams& p) { return std::make_unique<ShiftingSetpoint>(p); }

}  // namespace alm::explore
