// alm/learn/lwpr_learner.hpp — LWPR (alm/lwpr.hpp) behind the Learner interface.
#pragma once

#include "alm/learn/learner.hpp"

#include <alm/lwpr.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

namespace alm::learn {

class LwprLearner final : public Learner {
 public:
  explicit LwprLearner(const lwpr::Params& params) : model_(params) {}
  explicit LwprLearner(lwpr::Model model) : model_(std::move(model)) {}
  LwprLearner(const LwprLearner&) = delete;
  LwprLearner& operator=(const LwprLearner&) = delete;

  std::string kind() const override { return "lwpr"; }
  int n_in() const override { return model_.n_in(); }
  int n_out() const override { return model_.n_out(); }
  Eigen::VectorXd update(const Eigen::VectorXd& x, const Eigen::VectorXd& y) override {
    ++updates_;
    return model_.update(x, y);
  }
  Prediction predict(const Eigen::VectorXd& x) const override;
  void predict(std::span<const double> x, std::span<double> y, std::span<double> conf) const override { model_.predict(x, y, conf); }
  /// lwpr::Model::novelty: the share of x that the active fields' projections leave unexplained.
  void novelty(std::span<const double> x, std::span<double> out) const override { model_.novelty(x, out); }
  void warm() const override { model_.warm(); }
  std::vector<int> size() const override { return model_.num_fields(); }
  int total_size() const override;
  std::string size_unit() const override { return "receptive fields"; }
  Diagnostics diagnostics() const override;
  /// Formats: "alm" (exact, ALM's own) and "xml" (the reference library's).
  void save(const std::string& path, const std::string& format = "") const override;
  std::vector<std::pair<std::string, std::string>> formats() const override { return {{"alm", "alm"}, {"xml", "xml"}}; }
  std::unique_ptr<Learner> clone() const override { return std::make_unique<LwprLearner>(model_); }
  /// Into an LwprLearner: its model assigned field by field (lwpr::Model's copy assignment
  /// reuses the fields' memory), its reference view dropped, as a clone's.
  void copy_into(std::unique_ptr<Learner>& into) const override;
  /// lwpr::Model::copy_for_prediction: without the fields' learning state (about a fifth of the
  /// memory at N = 21); the copy refuses update() and save().
  void copy_for_prediction_into(std::unique_ptr<Learner>& into) const override;
  /// An approximation (LWPR has no posterior to update exactly), per output d:
  ///  - near a reference point r the model has seen n(r) = sum_k w_k(r) n_k / sum_k w_k(r)
  ///    samples (its trustworthy fields' counts n_k, weighted by their activations at r), and the
  ///    batch would add m(r) = weight sum_x K(x, r), K init_D's kernel (the size of a new field):
  ///    only samples near r teach r;
  ///  - a bounded r loses the share of its variance a mean's would: sigma_d(r)^2 m / (n + m);
  ///  - an unbounded one is newly bounded when a field active there would pass 2N samples
  ///    (trustworthy) with the batch's (m_k = weight sum_x w_k(x)), or when the batch's samples
  ///    that no field reaches above w_gen (each would start a field) weigh more than 2N at r
  ///    under init_D's kernel.
  /// What it reads of the reference points (their bounds, the fields active there) is kept until
  /// the next update: a choice that asks twice (screened) reads them once.
  std::vector<InformationGain> information_gain(const std::vector<Samples>& candidates, const Eigen::MatrixXd& reference) const override;

  /// LWPR's own calls (fields, Jacobians, parameters).
  const lwpr::Model& model() const { return model_; }

 private:
  // The reference points as the model saw them after `updates` updates.
  struct ReferenceView {
    std::uint64_t updates = 0;
    Eigen::MatrixXd reference, yr, conf, seen;
    std::vector<std::vector<std::vector<lwpr::Model::Activation>>> at_ref;  // [output][point]: the fields active there
    std::vector<bool> unbounded;                                            // per output: a reference point without a bound
    Eigen::VectorXd mean_var;
  };
  std::shared_ptr<const ReferenceView> reference_view(const Eigen::MatrixXd& reference,
                                                      const std::function<Eigen::MatrixXd(const Eigen::MatrixXd&)>& whitened) const;

  void refresh(std::unique_ptr<Learner>& into, const std::function<void(lwpr::Model&)>& copy) const;

  lwpr::Model model_;
  std::uint64_t updates_ = 0;
  mutable std::mutex view_mutex_;
  mutable std::shared_ptr<const ReferenceView> view_;
};

}  // namespace alm::learn
