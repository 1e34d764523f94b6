#include "doctor_command.hpp"

#include <alm/experiment/resolve.hpp>

#include <cstdio>

namespace alm::app {

int doctor(const std::string& config, const std::vector<std::string>& sets) {
  const experiment::Resolved r = experiment::resolve(experiment::Config::load(config, sets));
  std::printf("# %s as alm run would use it: every key, its value and where it came from\n", config.c_str());
  std::printf("# (default; set: the file's line or --set; derived from the model, the movement or the task)\n");
  std::fputs(r.config.to_toml(experiment::Config::Origins::every).c_str(), stdout);
  std::printf("# the learners' other parameters: the library's defaults (alm config-keys)\n");
  std::printf("\n# checked:\n");
  for (const auto& c : r.checks) std::printf("#   %s\n", c.c_str());
  if (r.warnings.empty()) {
    std::printf("# no warnings\n");
  } else {
    std::printf("# warnings: settings that may not work\n");
    for (const auto& w : r.warnings) std::printf("#   %s\n", w.c_str());
    for (const auto& w : r.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  }
  return 0;
}

}  // namespace alm::app
