#include "alm/learn/lwpr_learner.hpp"

#include <stdexcept>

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
