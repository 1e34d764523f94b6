// libFuzzer target: the experiment configuration loader (Config::load: the checks before
// toml++, toml++ itself with its assertions on, the schema). A configuration that loads is
// written back as TOML and must load again to the same text.
#include <alm/experiment/config.hpp>

#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto c = alm::experiment::Config::from_text(text, "/fuzz/config.toml");
    const std::string resolved = c.to_toml();
    const auto again = alm::experiment::Config::from_text(resolved, "/fuzz/config.toml");
    if (again.to_toml() != resolved) std::abort();  // the resolved configuration must reproduce itself
  } catch (const alm::experiment::ConfigError&) {   // refused with a message: fine
  }
  return 0;
}
