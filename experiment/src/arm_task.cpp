#include "session.hpp"

namespace alm::experiment {

void run_arm(Session& s) {
  throw ConfigError(s.config.origin("task") + ": task = \"arm\" is not implemented yet");
}

}  // namespace alm::experiment
