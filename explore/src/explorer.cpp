#include "alm/explore/explorer.hpp"

#include "strategies.hpp"

#include <cctype>
#include <cmath>
#include <stdexcept>

namespace alm::explore {

const char* task_kind_name(TaskKind k) { return k == TaskKind::reach ? "reach" : "track"; }

const char* mode_name(Mode m) {
  switch (m) {
    case Mode::initial:
      return "initial";
    case Mode::controlled:
      return "controlled";
    case Mode::exploring:
      return "exploring";
  }
  return "?";
}

void Params::validate() const {
  auto positive = [](const char* field, double v) {
    if (!(v > 0) || !std::isfinite(v)) throw std::invalid_argument(std::string(field) + " must be positive and finite");
  };
  auto non_negative = [](const char* field, double v) {
    if (!(v >= 0) || !std::isfinite(v)) throw std::invalid_argument(std::string(field) + " must be >= 0 and finite");
  };
  positive("cloud.size", static_cast<double>(cloud.size));
  positive("cloud.max", static_cast<double>(cloud.max));
  positive("cloud.spread", cloud.spread);
  positive("cloud.return_steps", static_cast<double>(cloud.return_steps));
  non_negative("cloud.return_kp", cloud.return_kp);
  non_negative("cloud.return_kd", cloud.return_kd);
  auto gains = [&](const char* field, const std::vector<double>& g) {
    if (g.empty()) throw std::invalid_argument(std::string(field) + " needs one gain or one per joint");
    for (double v : g) non_negative(field, v);
  };
  gains("completion.kp", completion.kp);
  gains("completion.kd", completion.kd);
  positive("random.every", static_cast<double>(random.every));
  positive("random.spread", random.spread);
  non_negative("random.retrain_points", static_cast<double>(random.retrain_points));
  positive("random.flail_steps", static_cast<double>(random.flail_steps));
  positive("random.flail_budget", static_cast<double>(random.flail_budget));
  positive("random.eval_every", static_cast<double>(random.eval_every));
  gains("random.gains.kp", random.gains.kp);
  gains("random.gains.kd", random.gains.kd);
  positive("shift.random_actions", static_cast<double>(shift.random_actions));
  positive("shift.spread", shift.spread);
  positive("shift.lq_actions", static_cast<double>(shift.lq_actions));
  non_negative("shift.perturb", shift.perturb);
  non_negative("shift.lq_spread", shift.lq_spread);
  positive("shift.shift_rate", shift.shift_rate);
  if (shift.shift_rate > 1) throw std::invalid_argument("shift.shift_rate must be at most 1");
  positive("shift.max_shifts", static_cast<double>(shift.max_shifts));
  positive("shift.max_rounds", static_cast<double>(shift.max_rounds));
  positive("shift.tolerance", shift.tolerance);
  positive("shift.width_q", shift.width_q);
  positive("shift.width_qd", shift.width_qd);
  positive("shift.width_tau", shift.width_tau);
  non_negative("shift.ridge", shift.ridge);
  non_negative("shift.prior_sd", shift.prior_sd);
}

const std::vector<std::string>& strategy_names() {
  static const std::vector<std::string> names{"setpoint_cloud", "shifting_setpoint", "pid_completion", "pid_always", "random", "none"};
  return names;
}

const std::vector<std::string>& switchable_strategies(TaskKind kind) {
  auto of = [](TaskKind k) {
    std::vector<std::string> out;
    for (const auto& n : strategy_names()) {
      const auto e = make_explorer(n, Params{});
      if (e->supports(k) && !e->gathers(k)) out.push_back(n);
    }
    return out;
  };
  static const std::vector<std::string> reach = of(TaskKind::reach), track = of(TaskKind::track);
  return kind == TaskKind::reach ? reach : track;
}

bool is_python_strategy(const std::string& name) {
  const std::string prefix = kPythonStrategyPrefix;
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return false;
  const auto word = [](char ch, bool first) { return ch == '_' || std::isalpha(static_cast<unsigned char>(ch)) || (!first && std::isdigit(static_cast<unsigned char>(ch))); };
  for (std::size_t i = prefix.size(); i < name.size(); ++i)
    if (!word(name[i], i == prefix.size())) return false;
  return true;
}

std::unique_ptr<Explorer> make_explorer(const std::string& name, const Params& p) {
  p.validate();
  if (name == "setpoint_cloud") return make_setpoint_cloud(p.cloud);
  if (name == "shifting_setpoint") return make_shifting_setpoint(p.shift);
  if (name == "pid_completion") return make_pid_completion(p.completion);
  if (name == "pid_always") return make_pid_always(p.completion);
  if (name == "random") return make_random(p.random);
  if (name == "none") return make_none();
  std::string all;
  for (const auto& n : strategy_names()) all += (all.empty() ? "" : ", ") + n;
  throw std::invalid_argument("no strategy '" + name + "' (" + all + ")");
}

}  // namespace alm::explore
