#include "alm/learn/learner.hpp"
#include "alm/learn/lwpr_learner.hpp"

namespace alm::learn {

const std::vector<std::string>& learner_kinds() {
  static const std::vector<std::string> kinds{"lwpr"};
  return kinds;
}

void Learner::predict(std::span<const double> x, std::span<double> y, std::span<double> conf) const {
  const Prediction p = predict(Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size())));
  for (std::size_t i = 0; i < y.size() && i < static_cast<std::size_t>(p.y.size()); ++i) y[i] = p.y[static_cast<Eigen::Index>(i)];
  for (std::size_t i = 0; i < conf.size() && i < static_cast<std::size_t>(p.conf.size()); ++i) conf[i] = p.conf[static_cast<Eigen::Index>(i)];
}

std::unique_ptr<Learner> load(const std::string& path) { return std::make_unique<LwprLearner>(lwpr::Model::load_any(path)); }

}  // namespace alm::learn
