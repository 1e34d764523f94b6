// `alm fit --learner lwpr|ssgp` and `alm lwpr fit`: one pipeline over learn::Learner. What
// differs between the learners is only how a model is made or loaded with --set (LWPR takes
// new parameters on a loaded model; an SSGP model's are fixed once its features are drawn), the
// extra columns of --predictions (LWPR: the largest activation) and LWPR's calibration scale in
// the JSON line.
#include "fit_command.hpp"

#include "csv.hpp"
#include "evaluate.hpp"
#include "progress.hpp"

#include <alm/io/atomic_file.hpp>
#include <alm/io/gzip.hpp>
#include <alm/learn/lwpr_learner.hpp>
#include <alm/learn/novelty_scale.hpp>
#include <alm/learn/ssgp_learner.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>

namespace alm::app {

namespace {

std::unique_ptr<learn::Learner> make_lwpr(const FitOptions& o) {
  std::optional<lwpr::Model> loaded;
  if (!o.load.empty()) loaded.emplace(lwpr::Model::load_any(o.load));
  lwpr::Params p = loaded ? loaded->params() : lwpr::Params(o.inputs, o.outputs);
  apply_sets<lwpr::Error>(p, o.sets);
  try {
    if (!loaded) return std::make_unique<learn::LwprLearner>(p);
    loaded->set_params(p);
    return std::make_unique<learn::LwprLearner>(std::move(*loaded));
  } catch (const lwpr::Error& e) {
    throw std::runtime_error(std::string("--set: ") + e.what());
  }
}

std::unique_ptr<learn::Learner> make_ssgp(const FitOptions& o) {
  if (o.load.empty()) {
    ssgp::Params p;
    p.n_in = o.inputs;
    p.n_out = o.outputs;
    apply_sets<ssgp::Error>(p, o.sets);
    return std::make_unique<learn::SsgpLearner>(p);
  }
  if (!o.sets.empty()) throw std::runtime_error("--set with --load: an SSGP model's parameters are fixed when it starts (its features are drawn)");
  return std::make_unique<learn::SsgpLearner>(ssgp::Model::load(o.load));
}

// One row per test row: y for every output, then conf (one standard deviation, inf where the
// learner knows nothing), then, for LWPR, the largest activation per output.
// The learner under a novelty scale, or the learner itself.
const learn::Learner& base(const learn::Learner& m) {
  const auto* scaled = dynamic_cast<const learn::NoveltyScaled*>(&m);
  return scaled ? scaled->inner() : m;
}

// --set's novelty.* options (the bound's scale on new data) apart from the learner's own.
std::pair<learn::NoveltyParams, std::vector<std::string>> split_novelty(const std::vector<std::string>& sets) {
  learn::NoveltyParams p;
  std::vector<std::string> rest;
  for (const auto& kv : sets) {
    if (kv.rfind("novelty.", 0) != 0) {
      rest.push_back(kv);
      continue;
    }
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw std::runtime_error("--set '" + kv + "': expected key=value");
    try {
      p.set(kv.substr(8, eq - 8), kv.substr(eq + 1));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error("--set " + kv + ": " + e.what());
    }
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("--set: ") + e.what());
  }
  return {p, rest};
}

void write_predictions(const learn::Learner& m, const Table& t, const std::string& path) {
  const auto N = static_cast<std::size_t>(m.n_in()), M = static_cast<std::size_t>(m.n_out());
  const auto* lwpr = dynamic_cast<const learn::LwprLearner*>(&base(m));
  std::vector<double> y(M), conf(M), w(M);
  std::vector<std::vector<double>> rows;
  rows.reserve(t.rows());
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const std::span<const double> x(t.row(i), N);
    if (lwpr) lwpr->model().predict(x, y, {}, w);
    m.predict(x, y, conf);
    std::vector<double> r(y);
    r.insert(r.end(), conf.begin(), conf.end());
    if (lwpr) r.insert(r.end(), w.begin(), w.end());
    rows.push_back(std::move(r));
  }
  std::string header = "#";
  for (const char* what : {"y", "conf", "max_w"}) {
    if (std::string(what) == "max_w" && !lwpr) break;
    for (std::size_t d = 0; d < M; ++d) header += std::string(header.size() > 1 ? "," : " ") + what + std::to_string(d);
  }
  io::write_atomically(path, header + "\n" + to_csv(rows));
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

int learner_fit(const FitOptions& o, const std::string& kind) {
  if (kind != "lwpr" && kind != "ssgp") throw std::runtime_error("--learner: no learner '" + kind + "' (lwpr, ssgp)");
  if (o.inputs < 1 || o.outputs < 1) throw std::runtime_error("--inputs and --outputs must be >= 1");
  if (o.epochs < 0 || (o.epochs == 0 && o.load.empty())) throw std::runtime_error("--epochs must be >= 1 (or 0 with --load, to evaluate a saved model)");
  const int cols = o.inputs + o.outputs;
  const Table train = read_csv(o.train, cols);
  const Table test = read_csv(o.test, cols);
  if (test.rows() == 0) throw std::runtime_error(o.test + ": no data rows");

  auto [novelty, learner_sets] = split_novelty(o.sets);
  FitOptions lo = o;
  lo.sets = learner_sets;
  std::unique_ptr<learn::Learner> model = kind == "lwpr" ? make_lwpr(lo) : make_ssgp(lo);
  const bool has_novelty_sets = lo.sets.size() != o.sets.size();
  if (!o.load.empty() && std::filesystem::exists(learn::novelty_path(o.load))) {
    // the model's own scale goes on learning with it
    if (has_novelty_sets) throw std::runtime_error("--set novelty.* with --load: " + learn::novelty_path(o.load) + " holds the model's scale and its parameters");
    model = learn::NoveltyScaled::read(std::move(model), learn::novelty_path(o.load), io::read_text(o.load));
  } else if (novelty.rate > 0) {
    if (novelty.segment == 0)
      throw std::runtime_error("--set novelty.segment=0 takes a copy at the start of every movement, and a stream has no movements: give a segment >= 1");
    model = std::make_unique<learn::NoveltyScaled>(std::move(model), novelty);
  }
  if (model->n_in() != o.inputs || model->n_out() != o.outputs) {
    throw std::runtime_error(o.load + ": model is " + std::to_string(model->n_in()) + " -> " + std::to_string(model->n_out()) + ", but --inputs " +
                             std::to_string(o.inputs) + " --outputs " + std::to_string(o.outputs) + " were given");
  }
  // the file format --save asks for, by its extension (the learner's own format otherwise)
  std::string format;
  if (!o.save.empty()) {
    for (const auto& [name, ext] : model->formats())
      if (ends_with(o.save, "." + ext)) format = name;
    for (const auto& ext : learn::model_extensions())
      if (format.empty() && ends_with(o.save, "." + ext) && ext != model->formats().front().second)
        throw std::runtime_error("--save " + o.save + ": " + (kind == "ssgp" ? "SSGP" : "LWPR") + " writes its own format only (." +
                                 model->formats().front().second + ")");
  }

  const long total = static_cast<long>(train.rows()) * o.epochs;
  Progress bar("training", total);
  long done = 0;
  const auto t_train = Clock::now();
  Eigen::VectorXd x(o.inputs), y(o.outputs);
  for (int e = 0; e < o.epochs; ++e) {
    for (std::size_t i = 0; i < train.rows(); ++i) {
      const double* r = train.row(i);
      x = Eigen::Map<const Eigen::VectorXd>(r, o.inputs);
      y = Eigen::Map<const Eigen::VectorXd>(r + o.inputs, o.outputs);
      try {
        model->update(x, y);
      } catch (const std::exception& err) {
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
  } catch (const std::exception& err) {
    throw std::runtime_error(o.test + ": " + err.what());
  }
  if (!o.save.empty()) model->save(o.save, format);
  if (!o.predictions.empty()) write_predictions(*model, test, o.predictions);

  // n_rfs: the model's size per output (LWPR: receptive fields; SSGP: basis functions);
  // conf_scale: LWPR's calibration scale per output, null for SSGP
  nlohmann::ordered_json conf_scale = nullptr;
  if (const auto* l = dynamic_cast<const learn::LwprLearner*>(&base(*model))) {
    const auto d = l->model().diagnostics();
    conf_scale = to_json(std::vector<double>(d.conf_scale.data(), d.conf_scale.data() + d.conf_scale.size()));
  }
  auto j = fit_json(ev, model->size(), total > 0 ? 1e6 * update_s / static_cast<double>(total) : 0.0, model->diagnostics().rejected_updates,
                    std::move(conf_scale), train.rows(), test.rows(), o.epochs);
  if (kind == "ssgp") j["learner"] = "ssgp";
  if (const auto* s = dynamic_cast<const learn::NoveltyScaled*>(model.get())) {
    // nu per output and bin of novelty, and how many samples each bin scored
    auto rows = nlohmann::ordered_json::array();
    const Eigen::MatrixXd nu = s->scale();
    for (Eigen::Index d = 0; d < nu.rows(); ++d) {
      auto row = nlohmann::ordered_json::array();
      for (Eigen::Index b = 0; b < nu.cols(); ++b) row.push_back(nu(d, b));
      rows.push_back(std::move(row));
    }
    j["novelty_scale"] = rows;
    auto scored = nlohmann::ordered_json::array();
    for (auto n : s->scored()) scored.push_back(n);
    j["novelty_scored"] = scored;
  }
  std::cout << j.dump() << std::endl;
  return 0;
}

}  // namespace alm::app
