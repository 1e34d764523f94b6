#include "params.hpp"

#include <alm/learn/lwpr_learner.hpp>
#include <alm/learn/novelty_scale.hpp>
#include <alm/learn/ssgp_learner.hpp>

#include <stdexcept>

namespace alm::experiment {

explore::TrustRule trust_rule(const Config& c) { return c.spec().trust; }

explore::TaskKind task_kind(const Config& c) { return c.spec().task_kind(); }

std::unique_ptr<explore::Explorer> make_explorer(const Config& c, const ExplorerFactory& given) {
  std::unique_ptr<explore::Explorer> e;
  const std::string& name = c.spec().strategy;
  if (explore::is_python_strategy(name)) {
    if (!given) {
      throw ConfigError(c.key_at("strategy") + ": " + name + " is a strategy written in Python: run it from Python, alm.run(config, out_dir, strategy=" +
                        name.substr(std::string(explore::kPythonStrategyPrefix).size()) + "()), which supplies it");
    }
    e = given(c);
    if (!e || e->name() != name) throw ConfigError(c.key_at("strategy") + ": the strategy supplied for " + name + " is called " + (e ? e->name() : "nothing"));
  } else {
    try {
      e = explore::make_explorer(name, c.spec().explore);
    } catch (const std::invalid_argument& err) {  // the schema checks every key first: a defect if reached
      throw ConfigError(c.key_at("strategy") + ": " + err.what());
    }
  }
  const auto kind = task_kind(c);
  if (!e->supports(kind)) {
    std::string usable;
    for (const auto& n : explore::strategy_names())
      if (explore::make_explorer(n, c.spec().explore)->supports(kind)) usable += (usable.empty() ? "" : ", ") + n;
    throw ConfigError(c.key_at("strategy") + ": " + e->name() + " cannot explore the " + c.spec().task + " task (a " +
                      explore::task_kind_name(kind) + " task); it takes " + usable);
  }
  return e;
}

lwpr::Params learner_params(const Config& c, int dof) {
  lwpr::Params p(3 * dof, dof);
  p.conf_rate = kExperimentConfRate;
  for (const auto& [k, v] : c.lwpr()) p.set(k, v);
  return p;
}

namespace {

std::unique_ptr<learn::Learner> make_plain_learner(const Config& c, int dof) {
  const std::string& kind = c.spec().learner;
  if (kind == "lwpr") return std::make_unique<learn::LwprLearner>(learner_params(c, dof));
  if (kind == "ssgp") {
    ssgp::Params p;
    p.n_in = 3 * dof;
    p.n_out = dof;
    for (const auto& [k, v] : c.ssgp()) p.set(k, v);
    return std::make_unique<learn::SsgpLearner>(p);
  }
  throw ConfigError(c.key_at("learner") + ": no learner '" + kind + "'");
}

}  // namespace

std::unique_ptr<learn::Learner> make_learner(const Config& c, int dof) {
  std::unique_ptr<learn::Learner> l = make_plain_learner(c, dof);
  const NoveltySpec& n = c.spec().novelty;
  if (!(n.rate > 0)) return l;
  learn::NoveltyParams p;  // the keys' ranges are the parameters' (keys.cpp)
  p.rate = n.rate;
  p.segment = static_cast<int>(n.segment);
  p.every = static_cast<int>(n.every);
  p.bins = static_cast<int>(n.bins);
  p.max = n.max;
  return std::make_unique<learn::NoveltyScaled>(std::move(l), p);
}

}  // namespace alm::experiment
