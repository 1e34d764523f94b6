#include "alm/learn/learner.hpp"
#include "alm/learn/lwpr_learner.hpp"
#include "alm/learn/ssgp_learner.hpp"

#include <fstream>

namespace alm::learn {

const std::vector<std::string>& learner_kinds() {
  static const std::vector<std::string> kinds{"lwpr", "ssgp"};
  return kinds;
}

const std::vector<std::string>& model_extensions() {
  static const std::vector<std::string> extensions{"alm", "xml", "ssgp"};
  return extensions;
}

void Learner::predict(std::span<const double> x, std::span<double> y, std::span<double> conf) const {
  const Prediction p = predict(Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size())));
  for (std::size_t i = 0; i < y.size() && i < static_cast<std::size_t>(p.y.size()); ++i) y[i] = p.y[static_cast<Eigen::Index>(i)];
  for (std::size_t i = 0; i < conf.size() && i < static_cast<std::size_t>(p.conf.size()); ++i) conf[i] = p.conf[static_cast<Eigen::Index>(i)];
}

std::unique_ptr<Learner> load(const std::string& path) {
  // An SSGP model says so in its first bytes; anything else is LWPR's (its reader names the file
  // and what is wrong with it).
  std::ifstream in(path, std::ios::binary);
  std::string head(16, '\0');
  if (in) {
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
  }
  if (ssgp::Model::looks_like(head)) return std::make_unique<SsgpLearner>(ssgp::Model::load(path));
  return std::make_unique<LwprLearner>(lwpr::Model::load_any(path));
}

}  // namespace alm::learn
