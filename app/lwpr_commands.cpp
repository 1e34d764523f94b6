#include "lwpr_commands.hpp"

#include "csv.hpp"
#include "evaluate.hpp"
#include "fit_command.hpp"
#include "progress.hpp"

#include <alm/io/atomic_file.hpp>
#include <alm/lwpr.hpp>
#include <alm/lwpr_streams.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <stdexcept>

namespace alm::app {

namespace {

using lwpr::Model;

Table table_of(const lwpr::streams::Stream& s) {
  Table t;
  t.cols = s.n_in + s.n_out;
  for (std::size_t i = 0; i < s.rows.size(); ++i) {
    t.values.insert(t.values.end(), s.rows[i].begin(), s.rows[i].end());
    t.line.push_back(static_cast<int>(i + 1));
  }
  return t;
}

}  // namespace

int lwpr_fit(const FitOptions& o) { return learner_fit(o, "lwpr"); }

int lwpr_demo(const DemoOptions& o) {
  if (o.rows < 1 || o.every < 1) throw std::runtime_error("--rows and --every must be >= 1");
  namespace st = lwpr::streams;
  const auto train = st::make("cross", o.rows, o.seed);
  const Table test = table_of(st::make("cross", o.rows, o.seed, true));

  // The cross benchmark's settings (Vijayakumar et al. 2005; the reference library's example).
  lwpr::Params p(2, 1);
  p.set("init_D", "50");
  p.set("init_alpha", "250");
  p.set("w_gen", "0.2");
  Model model(p);

  std::printf("LWPR demo: learning y = cross(x1, x2) online from %ld noisy samples (seed %lu)\n", o.rows, o.seed);
  std::printf("  init_D = 50 I, init_alpha = 250, w_gen = 0.2; test: noise-free 41 x 41 grid\n\n");
  std::printf("%9s %6s %14s %10s %12s\n", "samples", "RFs", "train MSE", "test nMSE", "conf. cov.");
  double sq = 0, update_s = 0;
  long window = 0;
  for (long i = 0; i < o.rows; ++i) {
    const auto& r = train.rows[static_cast<std::size_t>(i)];
    double yp = 0;
    const auto t0 = Clock::now();
    model.update(std::span<const double>(r.data(), 2), std::span<const double>(r.data() + 2, 1), std::span<double>(&yp, 1));
    update_s += seconds_since(t0);  // includes the clock's own cost, about 20 ns
    sq += (yp - r[2]) * (yp - r[2]);
    ++window;
    if ((i + 1) % o.every == 0 || i + 1 == o.rows) {
      const auto ev = evaluate(model, test, false);
      std::printf("%9ld %6d %14.6f %10.4f %12.3f\n", i + 1, model.num_fields(0), sq / static_cast<double>(window), ev.nmse[0], ev.conf_coverage);
      std::fflush(stdout);
      sq = 0;
      window = 0;
    }
  }
  const auto ev = evaluate(model, test, true);
  std::printf(
      "\nfinal: test nMSE %.4f with %d receptive fields; %.2f us per update, %.2f us per "
      "prediction with confidence\n",
      ev.nmse[0], model.num_fields(0), 1e6 * update_s / static_cast<double>(o.rows), ev.predict_conf_us);
  return 0;
}

int lwpr_stream(const StreamOptions& o) {
  lwpr::streams::Stream s;
  try {
    namespace st = lwpr::streams;
    s = st::make(o.name, o.rows, o.seed, o.test ? st::Part::test : o.held_out ? st::Part::held_out : st::Part::train);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  std::string text = "# stream " + o.name +
                     (o.test       ? " (test set)"
                      : o.held_out ? " (held-out set)"
                                   : "") +
                     ", seed " + std::to_string(o.seed) + ": " + std::to_string(s.n_in) + " inputs then " + std::to_string(s.n_out) + " outputs\n";
  text += to_csv(s.rows);
  if (o.out.empty()) {
    std::cout << text;
  } else {
    io::write_atomically(o.out, text);
  }
  return 0;
}

}  // namespace alm::app
