#include "alm/learn/ssgp_learner.hpp"

#include <stdexcept>
#include <utility>

namespace alm::learn {

void SsgpLearner::save(const std::string& path, const std::string& format) const {
  if (!format.empty() && format != "ssgp") throw std::invalid_argument("ssgp: no model format '" + format + "' (it writes: ssgp)");
  model_.save(path);
}

void SsgpLearner::novelty(std::span<const double> x, std::span<double> out) const {
  if (static_cast<int>(out.size()) != n_out()) throw std::invalid_argument("ssgp: novelty: out must have n_out entries");
  try {
    std::fill(out.begin(), out.end(), model_.novelty(x));
  } catch (const ssgp::Error& e) {
    throw std::invalid_argument(e.what());
  }
}

std::vector<InformationGain> SsgpLearner::information_gain(const std::vector<Samples>& candidates, const Eigen::MatrixXd& reference) const {
  std::vector<InformationGain> out(candidates.size());
  if (!model_.started()) {  // no posterior yet: a batch that starts the model bounds every reference pair
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      if (candidates[c].x.rows() != n_in()) throw std::invalid_argument("ssgp: information_gain: a batch has the wrong number of rows");
      const double total = static_cast<double>(model_.n_data()) + candidates[c].weight * static_cast<double>(candidates[c].x.cols());
      if (total >= model_.params().init_samples) out[c].newly_bounded = static_cast<double>(reference.cols() * n_out());
    }
    return out;
  }
  std::vector<std::pair<Eigen::MatrixXd, double>> batches;
  for (const auto& c : candidates) batches.emplace_back(c.x, c.weight);
  try {
    std::vector<double> weighted;
    const std::vector<double> r = model_.variance_reduction(batches, reference, &weighted);
    for (std::size_t c = 0; c < r.size(); ++c) out[c].variance_reduction = r[c], out[c].weighted_reduction = weighted[c];
  } catch (const ssgp::Error& e) {
    throw std::invalid_argument(e.what());
  }
  return out;
}

}  // namespace alm::learn
