// `alm fit --learner lwpr|ssgp`: `alm lwpr fit` for either learner, the same options and JSON keys.
#include "fit_command.hpp"

#include "csv.hpp"
#include "evaluate.hpp"
#include "progress.hpp"

#include <alm/io/atomic_file.hpp>
#include <alm/learn/ssgp_learner.hpp>

#include <nlohmann/json.hpp>

#include <iostream>
#include <optional>
#include <stdexcept>

namespace alm::app {

namespace {

int ssgp_fit(const FitOptions& o) {
  if (o.inputs < 1 || o.outputs < 1) throw std::runtime_error("--inputs and --outputs must be >= 1");
  if (o.epochs < 0 || (o.epochs == 0 && o.load.empty())) throw std::runtime_error("--epochs must be >= 1 (or 0 with --load, to evaluate a saved model)");
  const int cols = o.inputs + o.outputs;
  const Table train = read_csv(o.train, cols);
  const Table test = read_csv(o.test, cols);
  if (test.rows() == 0) throw std::runtime_error(o.test + ": no data rows");

  std::optional<ssgp::Model> model;
  if (!o.load.empty()) {
    if (!o.sets.empty()) throw std::runtime_error("--set with --load: an SSGP model's parameters are fixed when it starts (its features are drawn)");
    model.emplace(ssgp::Model::load(o.load));
    if (model->n_in() != o.inputs || model->n_out() != o.outputs) {
      throw std::runtime_error(o.load + ": model is " + std::to_string(model->n_in()) + " -> " + std::to_string(model->n_out()) + ", but --inputs " +
                               std::to_string(o.inputs) + " --outputs " + std::to_string(o.outputs) + " were given");
    }
  } else {
    ssgp::Params p;
    p.n_in = o.inputs;
    p.n_out = o.outputs;
    apply_sets<ssgp::Error>(p, o.sets);
    model.emplace(p);
  }
  if (!o.save.empty() && o.save.size() >= 4 && o.save.compare(o.save.size() - 4, 4, ".xml") == 0)
    throw std::runtime_error("--save " + o.save + ": SSGP writes its own format only (.ssgp)");

  const long total = static_cast<long>(train.rows()) * o.epochs;
  Progress bar("training", total);
  long done = 0;
  const auto t_train = Clock::now();
  Eigen::VectorXd x(o.inputs), y(o.outputs);
  for (int e = 0; e < o.epochs; ++e) {
    for (std::size_t i = 0; i < train.rows(); ++i) {
      const double* r = train.row(i);
      for (int k = 0; k < o.inputs; ++k) x[k] = r[k];
      for (int k = 0; k < o.outputs; ++k) y[k] = r[o.inputs + k];
      try {
        model->update(x, y);
      } catch (const ssgp::Error& err) {
        throw std::runtime_error(o.train + ":" + std::to_string(train.line[i]) + ": " + err.what());
      }
      bar.set(++done);
    }
  }
  const double update_s = seconds_since(t_train);
  bar.finish();
  const learn::SsgpLearner learner(*model);
  Evaluation ev;
  try {
    ev = evaluate(learner, test, true);
  } catch (const ssgp::Error& err) {
    throw std::runtime_error(o.test + ": " + err.what());
  }
  if (!o.save.empty()) model->save(o.save);
  if (!o.predictions.empty()) {
    const auto M = static_cast<std::size_t>(o.outputs);
    std::vector<std::vector<double>> rows;
    std::vector<double> py(M), pc(M);
    for (std::size_t i = 0; i < test.rows(); ++i) {
      learner.predict(std::span<const double>(test.row(i), static_cast<std::size_t>(o.inputs)), py, pc);
      std::vector<double> r(py);
      r.insert(r.end(), pc.begin(), pc.end());
      rows.push_back(std::move(r));
    }
    std::string header = "#";
    for (const char* what : {"y", "conf"})
      for (std::size_t d = 0; d < M; ++d) header += std::string(header.size() > 1 ? "," : " ") + what + std::to_string(d);
    io::write_atomically(o.predictions, header + "\n" + to_csv(rows));
  }

  // the keys of alm lwpr fit: n_rfs holds the basis functions per output; the GP has no conf_scale
  auto j = fit_json(ev, learner.size(), total > 0 ? 1e6 * update_s / static_cast<double>(total) : 0.0, model->rejected_updates(), nullptr,
                    train.rows(), test.rows(), o.epochs);
  j["learner"] = "ssgp";
  std::cout << j.dump() << std::endl;
  return 0;
}

}  // namespace

int learner_fit(const FitOptions& o, const std::string& learner) {
  if (learner == "lwpr") return lwpr_fit(o);
  if (learner == "ssgp") return ssgp_fit(o);
  throw std::runtime_error("--learner: no learner '" + learner + "' (lwpr, ssgp)");
}

}  // namespace alm::app
