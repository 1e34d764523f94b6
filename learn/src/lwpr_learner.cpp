#include "alm/learn/lwpr_learner.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <functional>
#include <cmath>
#include <stdexcept>
#include <string>

namespace alm::learn {

Prediction LwprLearner::predict(const Eigen::VectorXd& x) const {
  // y and the bound only: asking for max_w too would cost a pass over every field wherever none
  // is near (LWPR's screening pass cannot bound the activation of the nearest one there).
  Prediction p{Eigen::VectorXd(model_.n_out()), Eigen::VectorXd(model_.n_out())};
  const auto M = static_cast<std::size_t>(model_.n_out());
  model_.predict(std::span<const double>(x.data(), static_cast<std::size_t>(x.size())), std::span<double>(p.y.data(), M),
                 std::span<double>(p.conf.data(), M));
  return p;
}

void LwprLearner::copy_into(std::unique_ptr<Learner>& into) const {
  refresh(into, [this](lwpr::Model& m) { m = model_; });
}

void LwprLearner::copy_for_prediction_into(std::unique_ptr<Learner>& into) const {
  refresh(into, [this](lwpr::Model& m) { model_.copy_for_prediction(m); });
}

// `into` as a fresh LwprLearner of this model would be (no updates counted, no reference view),
// its model made by `copy`; a learner of another kind (or none) is replaced by one of this kind.
void LwprLearner::refresh(std::unique_ptr<Learner>& into, const std::function<void(lwpr::Model&)>& copy) const {
  auto* l = dynamic_cast<LwprLearner*>(into.get());
  if (l == this) return;
  if (!l) {
    into = std::make_unique<LwprLearner>(model_.params());
    l = static_cast<LwprLearner*>(into.get());
  }
  copy(l->model_);
  l->updates_ = 0;
  const std::lock_guard<std::mutex> lock(l->view_mutex_);
  l->view_.reset();
}

int LwprLearner::total_size() const {
  int k = 0;
  for (int d = 0; d < model_.n_out(); ++d) k += model_.num_fields(d);
  return k;
}

Diagnostics LwprLearner::diagnostics() const {
  Diagnostics d;
  d.rejected_updates = static_cast<long>(model_.diagnostics().rejected_updates);
  return d;
}

void LwprLearner::save(const std::string& path, const std::string& format) const {
  if (format.empty() || format == "alm")
    model_.save(path);
  else if (format == "xml")
    model_.save_xml(path);
  else
    throw std::invalid_argument("lwpr: no model format '" + format + "' (alm or xml)");
}

std::shared_ptr<const LwprLearner::ReferenceView> LwprLearner::reference_view(
    const Eigen::MatrixXd& reference, const std::function<Eigen::MatrixXd(const Eigen::MatrixXd&)>& whitened) const {
  const int N = model_.params().n_in, M = model_.params().n_out;
  auto v = std::make_shared<ReferenceView>();
  v->updates = updates_;
  v->reference = reference;
  const Eigen::Index R = reference.cols();
  v->yr = whitened(reference);
  // the reference points as the model sees them now: their bounds and the fields active there
  auto& at_ref = v->at_ref;
  at_ref.assign(static_cast<std::size_t>(M), std::vector<std::vector<lwpr::Model::Activation>>(static_cast<std::size_t>(R)));
  Eigen::MatrixXd& conf = v->conf;
  conf.resize(M, R);
  Eigen::VectorXd y(M), sd(M);
  for (Eigen::Index r = 0; r < R; ++r) {
    const std::span<const double> x(reference.col(r).data(), static_cast<std::size_t>(N));
    model_.predict(x, std::span<double>(y.data(), static_cast<std::size_t>(M)), std::span<double>(sd.data(), static_cast<std::size_t>(M)));
    conf.col(r) = sd;
    for (int d = 0; d < M; ++d) model_.activations(x, d, at_ref[static_cast<std::size_t>(d)][static_cast<std::size_t>(r)]);
  }
  // the samples the model has near each bounded reference point: its trustworthy fields' counts,
  // weighted by their activations there
  Eigen::MatrixXd& seen = v->seen;
  seen = Eigen::MatrixXd::Zero(M, R);
  std::vector<bool>& unbounded = v->unbounded;
  unbounded.assign(static_cast<std::size_t>(M), false);
  for (int d = 0; d < M; ++d)
    for (Eigen::Index r = 0; r < R; ++r) {
      if (!std::isfinite(conf(d, r))) {
        unbounded[static_cast<std::size_t>(d)] = true;
        continue;
      }
      double sum_w = 0, sum = 0;
      for (const auto& a : at_ref[static_cast<std::size_t>(d)][static_cast<std::size_t>(r)])
        if (a.trustworthy) sum_w += a.w, sum += a.w * a.n_data;
      seen(d, r) = sum_w > 0 ? sum / sum_w : 0.0;
    }
  // each output's mean variance over its bounded reference points (the weights of weighted_reduction)
  Eigen::VectorXd& mean_var = v->mean_var;
  mean_var = Eigen::VectorXd::Zero(M);
  for (int d = 0; d < M; ++d) {
    long bounded = 0;
    for (Eigen::Index r = 0; r < R; ++r)
      if (std::isfinite(conf(d, r))) mean_var[d] += conf(d, r) * conf(d, r), ++bounded;
    if (bounded > 0) mean_var[d] /= static_cast<double>(bounded);
  }
  return v;
}

std::vector<InformationGain> LwprLearner::information_gain(const std::vector<Samples>& candidates, const Eigen::MatrixXd& reference) const {
  const lwpr::Params& p = model_.params();
  const int N = p.n_in, M = p.n_out;
  auto check = [&](const Eigen::MatrixXd& x) {
    if (x.rows() != N)
      throw std::invalid_argument("lwpr: information_gain: " + std::to_string(x.rows()) + " rows; the model has " + std::to_string(N) + " inputs");
    if (!x.allFinite()) throw std::invalid_argument("lwpr: information_gain: a value that is not finite");
  };
  check(reference);
  for (const auto& c : candidates) check(c.x);
  const double trusted_after = 2.0 * N;  // a field predicts once it has seen more than 2N samples
  // init_D's kernel between two points: q = d^T init_D d (normalised units) = |L^T d|^2, D = L L^T
  const Eigen::MatrixXd L = p.init_D.llt().matrixL();
  auto whitened = [&](const Eigen::MatrixXd& x) -> Eigen::MatrixXd { return L.transpose() * (p.norm_in.cwiseInverse().asDiagonal() * x); };
  auto kernel = [&](double q) {
    if (p.kernel == lwpr::Kernel::gaussian) return std::exp(-0.5 * q);
    const double a = 1.0 - 0.25 * q;
    return a > 0 ? a * a : 0.0;
  };
  const Eigen::Index R = reference.cols();
  // the reference points as the model sees them now (made once per model and reference: a
  // screened choice asks twice)
  std::shared_ptr<const ReferenceView> view;
  {
    const std::lock_guard lock(view_mutex_);
    if (!view_ || view_->updates != updates_ || view_->reference.rows() != reference.rows() || view_->reference.cols() != R ||
        view_->reference != reference)
      view_ = reference_view(reference, whitened);
    view = view_;
  }
  const Eigen::MatrixXd& yr = view->yr;
  const auto& at_ref = view->at_ref;
  const Eigen::MatrixXd& conf = view->conf;
  const Eigen::MatrixXd& seen = view->seen;
  const std::vector<bool>& unbounded = view->unbounded;
  const Eigen::VectorXd& mean_var = view->mean_var;
  std::vector<InformationGain> out(candidates.size());
  std::vector<lwpr::Model::Activation> act;
  std::vector<double> m;            // per field: the weighted samples the batch would give it
  std::vector<Eigen::Index> fresh;  // the batch's columns that no field reaches above w_gen
  Eigen::VectorXd near(R);
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const Samples& batch = candidates[c];
    const Eigen::MatrixXd yc = whitened(batch.x);
    // the batch's samples near each reference point, under init_D's kernel (the size of a field)
    for (Eigen::Index r = 0; r < R; ++r) {
      double sum = 0;
      for (Eigen::Index k = 0; k < yc.cols(); ++k) sum += kernel((yr.col(r) - yc.col(k)).squaredNorm());
      near[r] = batch.weight * sum;
    }
    for (int d = 0; d < M; ++d) {
      for (Eigen::Index r = 0; r < R; ++r) {  // a bounded point's variance shrinks as a mean's does: n / (n + m)
        const double s = conf(d, r);
        if (!std::isfinite(s) || !(near[r] > 0)) continue;
        const double removed = s * s * near[r] / (seen(d, r) + near[r]);
        out[c].variance_reduction += removed;
        if (mean_var[d] > 0) out[c].weighted_reduction += removed * s * s / mean_var[d];
      }
      if (!unbounded[static_cast<std::size_t>(d)]) continue;
      m.assign(static_cast<std::size_t>(model_.num_fields(d)), 0.0);
      fresh.clear();
      for (Eigen::Index k = 0; k < batch.x.cols(); ++k) {
        model_.activations(std::span<const double>(batch.x.col(k).data(), static_cast<std::size_t>(N)), d, act);
        double most = 0;
        for (const auto& a : act) {
          m[static_cast<std::size_t>(a.field)] += batch.weight * a.w;
          most = std::max(most, a.w);
        }
        if (!(most > p.w_gen)) fresh.push_back(k);
      }
      for (Eigen::Index r = 0; r < R; ++r) {
        if (std::isfinite(conf(d, r))) continue;
        const auto& here = at_ref[static_cast<std::size_t>(d)][static_cast<std::size_t>(r)];
        bool bounded = false;
        for (const auto& a : here) bounded = bounded || a.n_data + m[static_cast<std::size_t>(a.field)] > trusted_after;
        if (!bounded) {
          double mass = 0;
          for (Eigen::Index k : fresh) mass += batch.weight * kernel((yr.col(r) - yc.col(k)).squaredNorm());
          bounded = mass > trusted_after;
        }
        if (bounded) out[c].newly_bounded += 1;
      }
    }
  }
  return out;
}

}  // namespace alm::learn
