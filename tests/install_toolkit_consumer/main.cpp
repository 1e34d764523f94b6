// Runs one trial of the particle experiment through the installed alm::experiment, from a
// configuration written here (not one of ALM's files), and checks what the run wrote.
#include <alm/experiment/config.hpp>
#include <alm/experiment/run.hpp>
#include <alm/viewer/view.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  {
    std::ofstream cfg(dir / "particle.toml");
    cfg << "task = \"particle\"\nseed = 3\nmax_trials = 1\n[plant]\nsurface = \"2*sin(x)\"\n";
  }
  const auto config = alm::experiment::Config::load((dir / "particle.toml").string());
  alm::experiment::RunOptions options;
  options.out_dir = (dir / "run").string();
  const auto result = alm::experiment::run(config, options);
  std::printf("samples_total %s, complete %d, replayable %d\n", result.summary["samples_total"].dump().c_str(), result.complete,
              alm::viewer::is_replayable(options.out_dir));
  const bool ok = result.complete && result.summary["samples_total"].get<long>() > 0 && alm::viewer::is_replayable(options.out_dir) &&
                  std::filesystem::exists(dir / "run" / "summary.json");
  return ok ? 0 : 1;
}
