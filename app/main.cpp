// alm — the command line. It only wires modules together; docs/getting-started.md lists the commands.
#include "huge_pages.hpp"
#include "lwpr_commands.hpp"
#include "run_command.hpp"
#include "sweep_command.hpp"
#include "fit_command.hpp"
#include "doctor_command.hpp"

#include <alm/learn/novelty_scale.hpp>
#include <alm/ssgp.hpp>

#include <alm/experiment/run.hpp>
#include <alm/viewer/view.hpp>

#include <alm/experiment/config.hpp>

#include <alm/lwpr.hpp>
#include <alm/lwpr_streams.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <functional>
#include <memory>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <vector>

#include <unistd.h>

namespace {
struct DataPaths {
  std::string kind, data_dir, plot_script, python_module_dir;
};
DataPaths data_paths();
}  // namespace

namespace {

// A subcommand and what it does once the command line has been parsed into its options (which
// the closure owns).
struct Command {
  CLI::App* cli;
  std::function<int()> run;
};

// The --set keys of the bound's scale on data new to the learner, for either learner.
std::string novelty_help() {
  std::string keys;
  for (const auto& n : alm::learn::NoveltyParams::names()) keys += (keys.empty() ? "novelty." : ", novelty.") + n;
  return "the bound's scale on new data (off at rate 0): " + keys;
}

// The options of `alm lwpr fit` and `alm fit`.
void add_fit_options(CLI::App* fit_cmd, alm::app::FitOptions& fit, const std::string& set_help) {
  fit_cmd->add_option("--train", fit.train, "training CSV: x columns then y columns, rows in time order")->required();
  fit_cmd->add_option("--test", fit.test, "test CSV, same columns")->required();
  fit_cmd->add_option("--inputs", fit.inputs, "number of input columns N")->required();
  fit_cmd->add_option("--outputs", fit.outputs, "number of output columns M")->required();
  fit_cmd->add_option("--set", fit.sets, "learner parameter key=value (repeatable): " + set_help);
  fit_cmd->add_option("--epochs", fit.epochs, "passes over TRAIN")->capture_default_str();
  fit_cmd->add_option("--save", fit.save, "write the trained model (the learner's format; LWPR: .xml for the reference's XML)");
  fit_cmd->add_option("--load", fit.load, "start from a saved model");
  fit_cmd->add_option("--predictions", fit.predictions, "write the test set's predictions as CSV: y per output, conf per output (LWPR: max_w per output)");
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// alm lwpr fit | demo | stream: the learner on its own.
void add_lwpr_commands(CLI::App& app, std::vector<Command>& out) {
  auto* lwpr = app.add_subcommand("lwpr", "the LWPR learner on its own");
  lwpr->require_subcommand(1);

  auto fit = std::make_shared<alm::app::FitOptions>();
  auto* fit_cmd = lwpr->add_subcommand("fit", "train on a CSV stream, evaluate on another, print JSON");
  add_fit_options(fit_cmd, *fit, joined(alm::lwpr::Params::names()) + "; " + novelty_help());
  out.push_back({fit_cmd, [fit] { return alm::app::lwpr_fit(*fit); }});

  auto demo = std::make_shared<alm::app::DemoOptions>();
  auto* demo_cmd = lwpr->add_subcommand("demo", "learn the 2-D cross function online and report progress");
  demo_cmd->add_option("--rows", demo->rows, "training samples")->capture_default_str();
  demo_cmd->add_option("--seed", demo->seed, "random seed of the stream")->capture_default_str();
  demo_cmd->add_option("--every", demo->every, "report every this many samples")->capture_default_str();
  out.push_back({demo_cmd, [demo] { return alm::app::lwpr_demo(*demo); }});

  auto stream = std::make_shared<alm::app::StreamOptions>();
  auto* stream_cmd = lwpr->add_subcommand("stream", "write a demo/benchmark data stream as CSV");
  stream_cmd->add_option("name", stream->name, "cross, joints-2 (6 -> 2) or joints-7 (21 -> 7)")->required();
  stream_cmd->add_option("--rows", stream->rows, "training rows (or the training length the test set goes with)")->capture_default_str();
  stream_cmd->add_option("--seed", stream->seed, "random seed")->capture_default_str();
  stream_cmd->add_flag("--test", stream->test, "write the test set instead of the training stream");
  stream_cmd->add_flag("--held-out", stream->held_out, "write 2000 noisy held-out samples drawn like the training stream (for calibration)")
      ->excludes("--test");
  stream_cmd->add_option("--out", stream->out, "output file (default: standard output)");
  out.push_back({stream_cmd, [stream] { return alm::app::lwpr_stream(*stream); }});
}

// alm run | doctor | sweep | config-keys: experiments.
void add_experiment_commands(CLI::App& app, std::vector<Command>& out) {
  auto run = std::make_shared<alm::app::RunCommand>();
  auto* run_cmd = app.add_subcommand("run", "run one experiment from a TOML configuration");
  run_cmd->add_option("config", run->config, "configuration file (configs/*.toml)")->required();
  run_cmd->add_option("--set", run->sets, "override a key: section.key=value (repeatable)");
  run_cmd->add_option("--out", run->out, "run directory (default: runs/<config>-seed<seed>, numbered -2, -3, ... if taken)");
  run_cmd->add_option("--seed", run->seed, "the run's seed (the same as --set seed=N)");
  run_cmd->add_flag("--force", run->force, "replace the run directory if it exists (only a run directory is replaced)");
  out.push_back({run_cmd, [run] { return alm::app::run_experiment(*run); }});

  struct Doctor {
    std::string config;
    std::vector<std::string> sets;
  };
  auto doctor = std::make_shared<Doctor>();
  auto* doctor_cmd = app.add_subcommand("doctor", "show a configuration as alm run would use it: every value, where it came from, what was checked");
  doctor_cmd->add_option("config", doctor->config, "configuration file (configs/*.toml)")->required();
  doctor_cmd->add_option("--set", doctor->sets, "override a key: section.key=value (repeatable)");
  out.push_back({doctor_cmd, [doctor] { return alm::app::doctor(doctor->config, doctor->sets); }});

  auto sweep = std::make_shared<alm::app::SweepCommand>();
  auto* sweep_cmd = app.add_subcommand("sweep", "run a grid of experiments (seeds x groups x keys) and tabulate them");
  sweep_cmd->add_option("sweep", sweep->sweep, "sweep file (sweeps/*.toml)")->required();
  sweep_cmd->add_option("--out", sweep->out, "output directory (default: results/<name>)");
  sweep_cmd->add_option("--jobs", sweep->jobs, "parallel runs (default: one per core)");
  sweep_cmd->add_option("--set", sweep->sets, "override a key in every run: section.key=value (repeatable; after the groups' own)");
  sweep_cmd->add_flag("--force", sweep->force, "replace the sweep's run directories if they exist (only run directories are replaced)");
  sweep_cmd->add_flag("--resume", sweep->resume, "run only the runs without a summary.json (an INCOMPLETE one from scratch) and those whose files do not match their manifest (moved aside to OUT/damaged first); finished runs are untouched");
  sweep_cmd->add_flag("--tabulate", sweep->tabulate, "run nothing: score and tabulate what --out holds (runs without a result, or whose files do not match their manifest, are listed)");
  sweep_cmd->add_flag("--slurm", sweep->slurm, "submit the runs to Slurm as one array job (a task per run), wait, then tabulate");
  sweep_cmd->add_flag("--no-wait", sweep->no_wait, "with --slurm: submit, print the job id and return (then --tabulate)");
  sweep_cmd->add_option("--slurm-partition", sweep->slurm_partition, "sbatch --partition");
  sweep_cmd->add_option("--slurm-time", sweep->slurm_time, "sbatch --time, per run (e.g. 0:30:00)");
  sweep_cmd->add_option("--slurm-mem", sweep->slurm_mem, "sbatch --mem, per run (e.g. 2G)");
  sweep_cmd->add_option("--slurm-max-parallel", sweep->slurm_max_parallel, "at most N runs at once (the array's %N)");
  sweep_cmd->add_option("--slurm-arg", sweep->slurm_args, "a further sbatch argument, passed as it is (repeatable), e.g. --slurm-arg=--qos=short")
      ->allow_extra_args(false);
  sweep_cmd->add_flag("--no-pooled", sweep->no_pooled,
                      "skip nmse_pooled, the scoring of every model on the states all runs of its seed visited (it reads every steps.csv)");
  sweep_cmd->add_option("--slurm-poll", sweep->slurm_poll, "seconds between squeue calls while waiting (default 2)");
  sweep_cmd->add_option("--log", sweep->log,
                        "also write every line the sweep says into this file, appended (on a terminal the progress is one line that updates in place)");
  out.push_back({sweep_cmd, [sweep] { return alm::app::run_sweep(*sweep); }});

  auto gfit = std::make_shared<alm::app::FitOptions>();
  auto glearner = std::make_shared<std::string>("lwpr");
  auto* gfit_cmd = app.add_subcommand("fit", "train either learner on a CSV stream, evaluate on another, print JSON (alm lwpr fit's keys)");
  gfit_cmd->add_option("--learner", *glearner, "lwpr or ssgp")->capture_default_str();
  add_fit_options(gfit_cmd, *gfit, "LWPR: " + joined(alm::lwpr::Params::names()) + "; SSGP: " + joined(alm::ssgp::Params::names()) + "; " + novelty_help());
  out.push_back({gfit_cmd, [gfit, glearner] { return alm::app::learner_fit(*gfit, *glearner); }});

  auto* keys_cmd = app.add_subcommand("config-keys", "list every configuration key (Markdown)");
  out.push_back({keys_cmd, [] {
                   std::printf("| key | type | default | meaning |\n|---|---|---|---|\n");
                   for (const auto& k : alm::experiment::documented_keys()) {
                     std::printf("| `%s` | %s | `%s` | %s |\n", k.key.c_str(), k.type.c_str(), k.default_value.c_str(), k.help.c_str());
                   }
                   return 0;
                 }});
}

// alm view | plot: the live window and the figures.
void add_picture_commands(CLI::App& app, std::vector<Command>& out) {
  struct View {
    std::string config, out, shot;
    std::vector<std::string> sets;
    double speed = 1.0, after = 0.0, close = 0.0;
    long scrub = -1;
    bool density = false, force = false;
  };
  auto v = std::make_shared<View>();
  auto* view_cmd = app.add_subcommand("view", "run an experiment in a live window, or replay a run directory");
  view_cmd->add_option("config", v->config, "configuration file, or a run directory to replay")->required();
  view_cmd->add_option("--set", v->sets, "override a key: section.key=value (repeatable)");
  view_cmd->add_option("--out", v->out, "run directory (default: runs/<config>-seed<seed>-view, numbered -2, -3, ... if taken)");
  view_cmd->add_flag("--force", v->force, "replace the run directory if it exists (only a run directory is replaced)");
  view_cmd->add_option("--speed", v->speed, "simulated seconds per second (0: as fast as possible)")->capture_default_str();
  view_cmd->add_option("--screenshot", v->shot, "write a PNG of the window at --after, finish the run, exit");
  view_cmd->add_option("--after", v->after, "simulated time of the screenshot, s")->capture_default_str();
  view_cmd->add_option("--close-after", v->close, "close the window after this many seconds (for tests and demos)");
  view_cmd->add_flag("--density", v->density, "show the explored space as a density (thesis Figs. 5.1a, 5.5)");
  view_cmd
      ->add_option("--scrub", v->scrub, "replay: show the first N samples, as the scrub slider does (with --screenshot: once every record is read)")
      ->check(CLI::NonNegativeNumber);
  out.push_back({view_cmd, [v] {
                   auto options = [&](alm::experiment::Config config, std::string out_dir) {
                     alm::viewer::ViewOptions vo;
                     vo.config = std::move(config);
                     vo.out_dir = std::move(out_dir);
                     vo.speed = v->speed;
                     vo.screenshot = v->shot;
                     vo.after = v->after;
                     vo.close_after = v->close;
                     vo.density = v->density;
                     return vo;
                   };
                   if (alm::viewer::is_replayable(v->config)) {  // a run directory: shown again from its records
                     if (!v->sets.empty() || !v->out.empty() || v->force)
                       throw std::runtime_error("alm view RUN_DIR replays a run: --set, --out and --force do not apply");
                     if (v->scrub >= 0 && v->after > 0) throw std::runtime_error("--scrub and --after: give one (--scrub reads every record first)");
                     auto vo = options(alm::experiment::Config::load((std::filesystem::path(v->config) / "config.toml").string()), "");
                     vo.replay = v->config;
                     vo.scrub = v->scrub;
                     if (v->scrub >= 0) vo.after = std::numeric_limits<double>::infinity();
                     return alm::viewer::view(vo);
                   }
                   if (v->scrub >= 0) throw std::runtime_error("--scrub: only a replay (alm view RUN_DIR) can be scrubbed");
                   auto vo = options(alm::experiment::Config::load(v->config, v->sets), v->out);
                   if (vo.out_dir.empty()) {
                     const std::string base =
                         "runs/" + std::filesystem::path(v->config).stem().string() + "-seed" + std::to_string(vo.config.spec().seed) + "-view";
                     vo.out_dir = v->force ? base : alm::experiment::free_run_directory(base);
                   }
                   vo.replace = v->force;
                   return alm::viewer::view(vo);
                 }});

  auto plot_dir = std::make_shared<std::string>();
  auto* plot_cmd = app.add_subcommand("plot", "figures (PNG and SVG) of a run or sweep directory, into DIR/figures");
  plot_cmd->add_option("dir", *plot_dir, "run directory or sweep directory")->required();
  out.push_back({plot_cmd, [plot_dir]() -> int {
                   // matplotlib under Debian's Python, with the alm module of this installation or build
                   const auto d = data_paths();
                   ::setenv("PYTHONPATH", d.python_module_dir.c_str(), 1);
                   ::setenv("MPLBACKEND", "Agg", 1);
                   std::vector<std::string> args = {"/usr/bin/python3", d.plot_script, *plot_dir};
                   std::vector<char*> argv;
                   for (auto& a : args) argv.push_back(a.data());
                   argv.push_back(nullptr);
                   ::execv(argv[0], argv.data());
                   throw std::runtime_error("cannot run /usr/bin/python3 for the figures (scripts/bootstrap installs it)");
                 }});
}

}  // namespace

namespace {

// Where an installed alm finds its plotting script and Python module (PREFIX/bin/alm ->
// PREFIX/share/alm, PREFIX/lib/python3/dist-packages), or, run from the build tree, the sources'.
DataPaths data_paths() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path prefix = exe.parent_path().parent_path();
    const fs::path script = prefix / ALM_DATA_INSTALL_DIR / "python" / "alm_plot.py";
    if (fs::exists(script, ec))
      return {"installed", (prefix / ALM_DATA_INSTALL_DIR).string(), script.string(), (prefix / ALM_PYTHON_INSTALL_DIR).string()};
  }
  return {"build tree", fs::path(ALM_PLOT_SCRIPT).parent_path().parent_path().string(), ALM_PLOT_SCRIPT, ALM_PYTHON_MODULE_DIR};
}

}  // namespace

int main(int argc, char** argv) {
  alm::app::prefer_huge_pages(argc, argv);  // may start this program again, once
  CLI::App app{"ALM: active learning in motor control"};
  {
    const auto d = data_paths();
    app.set_version_flag("--version", "alm " ALM_VERSION " (" + d.kind + "; data: " + d.data_dir + ")");
  }
  app.require_subcommand(1);
  std::vector<Command> commands;
  add_lwpr_commands(app, commands);
  add_experiment_commands(app, commands);
  add_picture_commands(app, commands);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "error: %s\n(run with --help for usage)\n", e.what());
    return 2;
  }
  try {
    for (const auto& c : commands)
      if (*c.cli) return c.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 1;
}
