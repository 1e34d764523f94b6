// alm/learn/ssgp_learner.hpp — the sparse-spectrum GP (alm/ssgp.hpp) behind the Learner interface.
// Its bound is the GP's predictive standard deviation (noise included); its size is the number
// of basis functions, the same for every output.
#pragma once

#include "alm/learn/learner.hpp"

#include <alm/ssgp.hpp>

namespace alm::learn {

class SsgpLearner final : public Learner {
 public:
  explicit SsgpLearner(const ssgp::Params& params) : model_(params) {}
  explicit SsgpLearner(ssgp::Model model) : model_(std::move(model)) {}

  std::string kind() const override { return "ssgp"; }
  int n_in() const override { return model_.n_in(); }
  int n_out() const override { return model_.n_out(); }
  Eigen::VectorXd update(const Eigen::VectorXd& x, const Eigen::VectorXd& y) override { return model_.update(x, y); }
  Prediction predict(const Eigen::VectorXd& x) const override {
    auto p = model_.predict(x);
    return {std::move(p.y), std::move(p.std)};
  }
  void predict(std::span<const double> x, std::span<double> y, std::span<double> conf) const override { model_.predict(x, y, conf); }
  /// The weights' share of the predictive variance, the same for every output.
  void novelty(std::span<const double> x, std::span<double> out) const override;
  void warm() const override { model_.warm(); }
  std::vector<int> size() const override { return std::vector<int>(static_cast<std::size_t>(model_.n_out()), model_.params().features); }
  int total_size() const override { return model_.n_out() * model_.params().features; }
  std::string size_unit() const override { return "basis functions"; }
  Diagnostics diagnostics() const override { return {model_.rejected_updates()}; }
  /// One format: "ssgp" (ALM's, exact).
  void save(const std::string& path, const std::string& format = "") const override;
  std::vector<std::pair<std::string, std::string>> formats() const override { return {{"ssgp", "ssgp"}}; }
  std::unique_ptr<Learner> clone() const override { return std::make_unique<SsgpLearner>(model_); }
  /// Exact for the model's Bayesian linear regression (ssgp::Model::variance_reduction); before
  /// the model starts every bound is +inf: a batch that would start it (init_samples reached)
  /// bounds every reference pair.
  std::vector<InformationGain> information_gain(const std::vector<Samples>& candidates, const Eigen::MatrixXd& reference) const override;

  const ssgp::Model& model() const { return model_; }

 private:
  ssgp::Model model_;
};

}  // namespace alm::learn
