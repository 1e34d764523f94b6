#include "alm/learn/learner.hpp"
#include "alm/learn/lwpr_learner.hpp"

namespace alm::learn {

const std::vector<std::string>& learner_kinds() {
  static const std::vector<std::string> kinds{"lwpr"};
  return kinds;
}

std::unique_ptr<Learner> load(const std::string& path) { return std::make_unique<LwprLearner>(lwpr::Model::load_any(path)); }

}  // namespace alm::learn
