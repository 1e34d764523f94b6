#include "alm/learn/lwpr_learner.hpp"

#include <stdexcept>

namespace alm::learn {

Prediction LwprLearner::predict(const Eigen::VectorXd& x) const {
  auto p = model_.predict(x);
  return {std::move(p.y), std::move(p.conf)};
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

}  // namespace alm::learn
