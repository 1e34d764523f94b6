#include "lwpr_commands.hpp"

#include "csv.hpp"
#include "evaluate.hpp"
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

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}


Table table_of(const lwpr::streams::Stream& s) {
  Table t;
  t.cols = s.n_in + s.n_out;
  for (std::size_t i = 0; i < s.rows.size(); ++i) {
    t.values.insert(t.values.end(), s.rows[i].begin(), s.rows[i].end());
    t.line.push_back(static_cast<int>(i + 1));
  }
  return t;
}

// One row per test row: y_pred for every output, then conf (one standard deviation, inf where
// no trusted field is active), then the largest activation.
void write_predictions(const Model& m, const Table& t, const std::string& path) {
  const auto M = static_cast<std::size_t>(m.n_out());
  std::vector<double> y(M), conf(M), w(M);
  std::vector<std::vector<double>> rows;
  rows.reserve(t.rows());
  for (std::size_t i = 0; i < t.rows(); ++i) {
    m.predict(std::span<const double>(t.row(i), static_cast<std::size_t>(m.n_in())), y, conf, w);
    std::vector<double> r(y);
    r.insert(r.end(), conf.begin(), conf.end());
    r.insert(r.end(), w.begin(), w.end());
    rows.push_back(std::move(r));
  }
  std::string header = "#";
  for (const char* what : {"y", "conf", "max_w"})
    for (std::size_t d = 0; d < M; ++d) header += std::string(header.size() > 1 ? "," : " ") + what + std::to_string(d);
  io::write_atomically(path, header + "\n" + to_csv(rows));
}


}  // namespace

int lwpr_fit(const FitOptions& o) {
  if (o.inputs < 1 || o.outputs < 1) throw std::runtime_error("--inputs and --outputs must be >= 1");
  if (o.epochs < 0 || (o.epochs == 0 && o.load.empty())) {
    throw std::runtime_error("--epochs must be >= 1 (or 0 with --load, to evaluate a saved model)");
  }
  const int cols = o.inputs + o.outputs;
  const Table train = read_csv(o.train, cols);
  const Table test = read_csv(o.test, cols);
  if (test.rows() == 0) throw std::runtime_error(o.test + ": no data rows");

  std::optional<Model> model;
  if (!o.load.empty()) {
    model.emplace(Model::load_any(o.load));
    if (model->n_in() != o.inputs || model->n_out() != o.outputs) {
      throw std::runtime_error(o.load + ": model is " + std::to_string(model->n_in()) + " -> " + std::to_string(model->n_out()) + ", but --inputs " +
                               std::to_string(o.inputs) + " --outputs " + std::to_string(o.outputs) + " were given");
    }
    lwpr::Params p = model->params();
    apply_sets<lwpr::Error>(p, o.sets);
    try {
      model->set_params(p);
    } catch (const lwpr::Error& e) {
      throw std::runtime_error(std::string("--set: ") + e.what());
    }
  } else {
    lwpr::Params p(o.inputs, o.outputs);
    apply_sets<lwpr::Error>(p, o.sets);
    try {
      model.emplace(p);
    } catch (const lwpr::Error& e) {
      throw std::runtime_error(std::string("--set: ") + e.what());
    }
  }

  const long total = static_cast<long>(train.rows()) * o.epochs;
  Progress bar("training", total);
  long done = 0;
  const auto t_train = Clock::now();
  for (int e = 0; e < o.epochs; ++e) {
    for (std::size_t i = 0; i < train.rows(); ++i) {
      const double* r = train.row(i);
      try {
        model->update(std::span<const double>(r, static_cast<std::size_t>(o.inputs)),
                      std::span<const double>(r + o.inputs, static_cast<std::size_t>(o.outputs)));
      } catch (const lwpr::Error& err) {
        throw std::runtime_error(o.train + ":" + std::to_string(train.line[i]) + ": " + err.what());
      }
      bar.set(++done);
    }
  }
  const double update_s = seconds_since(t_train);  // includes the progress bar's counter check
  bar.finish();

  Evaluation ev;
  try {
    ev = evaluate(*model, test, true);
  } catch (const lwpr::Error& err) {
    throw std::runtime_error(o.test + ": " + err.what());
  }
  if (!o.save.empty()) {
    if (ends_with(o.save, ".xml"))
      model->save_xml(o.save);
    else
      model->save(o.save);
  }
  if (!o.predictions.empty()) write_predictions(*model, test, o.predictions);

  const auto diag = model->diagnostics();
  auto j = fit_json(ev, model->num_fields(), total > 0 ? 1e6 * update_s / static_cast<double>(total) : 0.0, diag.rejected_updates,
                    to_json(std::vector<double>(diag.conf_scale.data(), diag.conf_scale.data() + diag.conf_scale.size())), train.rows(),
                    test.rows(), o.epochs);
  std::cout << j.dump() << std::endl;
  return 0;
}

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
