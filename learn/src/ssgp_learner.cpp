#include "alm/learn/ssgp_learner.hpp"

#include <stdexcept>

namespace alm::learn {

void SsgpLearner::save(const std::string& path, const std::string& format) const {
  if (!format.empty() && format != "ssgp") throw std::invalid_argument("ssgp: no model format '" + format + "' (it writes: ssgp)");
  model_.save(path);
}

}  // namespace alm::learn
