// realtime_bench — an arm (the 7-DOF one of configs/arm7.toml by default) learning its inverse
// dynamics online in a 1 kHz loop against the wall clock, with the asynchronous learner
// (alm/learn/async_learner.hpp): the control thread predicts from the published model, applies
// the composite controller or, where the bound exceeds theta, completes the movement with the
// high-gain PID (pid_completion), steps the simulated plant and hands the sample over; the
// learner thread learns. Prints one JSON line.
//
//   realtime_bench [--config CONFIG] [--seconds S] [--rate HZ] [--publish-interval S] [--block S]
//                  [--fifo [--no-pin]] [--warm | --warm-read]
//
// predict_us_p50: the median prediction; first_predict_us_p50: the median of the first
// predictions from each new snapshot (the first one a tick reads from a model the learner thread
// has just copied), first_over_p50 their ratio.
// control_us_*: each tick's work (prediction with the bound, the control law, the plant's step,
// the hand-over), from waking at the tick's deadline to the end of the work. A deadline is
// missed when that work ends after the next tick's deadline, which also happens when the loop
// wakes late (wake_late_us_max); work_over_period counts the ticks whose work alone took longer
// than the period, and missed_by_work (_pct: of the ticks) the missed deadlines of ticks that
// woke in time (before the next deadline) and ended after it: those the work itself made late,
// counted on the same ticks rather than against the idle loop's. Beside the working loop the
// same loop runs for as long without its work (idle_*: the machine's own floor of late wake-ups,
// measured in the same invocation), in blocks of --block seconds (default 1) alternating with the
// working loop's, so that a stretch of the machine's own noise falls on both (--block 0: the
// whole idle loop first, before any learning; otherwise the learner's thread may still be
// learning during an idle block), and added_misses_pp is the working loop's share of missed
// deadlines less the idle loop's, in percentage points: what learning and control cost the loop.
// --idle runs the idle loop alone. --fifo sets the loop up as real-time loops are: memory locked
// (mlockall), no heap trimming, SCHED_FIFO for the control thread (root only; refused quietly
// otherwise, said in the JSON) and, with two CPUs or more, the control thread on the last CPU
// only and the learner's threads on the others ("pinned"; --no-pin: not).
// --publish-interval: the least time between
// two snapshots of the model (each is a full copy, made on the learner thread), default 0.05 s.
// --warm: after each tick's work, in its slack, the loop takes a newer snapshot if there is one
// and predicts from it at the tick's query (AsyncLearner::warm_next(near)), so that the next
// tick, a millisecond further along the movement, finds what its prediction reads in the caches;
// --warm-read: it reads the whole snapshot instead (AsyncLearner::warm_next()). warm_us_max is
// the longest such warming (not part of control_us, but late wake-ups it causes are the next
// tick's).
#include <alm/control/composite.hpp>
#include <alm/control/pid.hpp>
#include <alm/experiment/config.hpp>
#include <alm/experiment/resolve.hpp>
#include <alm/experiment/run.hpp>
#include <alm/learn/async_learner.hpp>
#include <alm/sim/plant.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <exception>
#include <string>
#include <vector>

#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

namespace {

struct Options {
  std::string config = ALM_SOURCE_DIR "/configs/arm7.toml";
  double seconds = 10, rate = 1000, publish_interval = 0.05;
  bool fifo = false;
  bool idle = false;  // the idle loop alone (the loop without its work: the machine's own floor of late wake-ups)
  bool warm = false;       // warm new snapshots in the slack (AsyncLearner::warm_next)
  bool warm_read = false;  // ... by reading the whole snapshot, not by a prediction near the last query
  double block = 1;  // seconds of the idle loop and of the working loop, alternating (0: the whole idle loop first)
  bool pin = true;         // with --fifo: the control thread on a CPU of its own (--no-pin: wherever the kernel puts it)
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--config")
      o.config = value();
    else if (a == "--seconds")
      o.seconds = std::stod(value());
    else if (a == "--rate")
      o.rate = std::stod(value());
    else if (a == "--publish-interval")
      o.publish_interval = std::stod(value());
    else if (a == "--idle")
      o.idle = true;
    else if (a == "--fifo")
      o.fifo = true;
    else if (a == "--warm")
      o.warm = true;
    else if (a == "--block")
      o.block = std::stod(value());
    else if (a == "--no-pin")
      o.pin = false;
    else if (a == "--warm-read")
      o.warm = o.warm_read = true;
    else
      throw std::runtime_error("unknown option '" + a + "' (--config CONFIG --seconds S --rate HZ --publish-interval S --block S --fifo --no-pin --idle --warm --warm-read)");
  }
  if (!(o.seconds > 0) || !(o.rate > 0)) throw std::runtime_error("--seconds and --rate must be positive");
  if (!(o.block >= 0)) throw std::runtime_error("--block must be >= 0 seconds");
  return o;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  const auto k = static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1), std::floor(p * static_cast<double>(v.size()))));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

// A number for the JSON line; null where there is none (no snapshot arrived in a short run).
std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

timespec add_ns(timespec t, long ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) t.tv_nsec -= 1000000000L, ++t.tv_sec;
  return t;
}

double us_between(const timespec& a, const timespec& b) {
  return static_cast<double>(b.tv_sec - a.tv_sec) * 1e6 + static_cast<double>(b.tv_nsec - a.tv_nsec) * 1e-3;
}

// A loop of `ticks` ticks at `period_ns` against CLOCK_MONOTONIC, doing work() at each.
struct LoopStats {
  long ticks = 0, misses = 0, work_misses = 0;
  long work_caused = 0;  // missed although the loop woke before the next deadline: the work made it miss
  double wake_max = 0;
  std::vector<double> control_us;
  double pct(long n) const { return ticks ? 100.0 * static_cast<double>(n) / static_cast<double>(ticks) : 0.0; }
  double missed_pct() const { return pct(misses); }
  void add(const LoopStats& o) {
    ticks += o.ticks, misses += o.misses, work_misses += o.work_misses, work_caused += o.work_caused;
    wake_max = std::max(wake_max, o.wake_max);
    control_us.insert(control_us.end(), o.control_us.begin(), o.control_us.end());
  }
};

template <class Work, class Slack>
LoopStats run_loop(long ticks, long period_ns, Work&& work, Slack&& slack) {
  LoopStats s;
  s.ticks = ticks;
  s.control_us.reserve(static_cast<std::size_t>(ticks));
  timespec deadline{};
  clock_gettime(CLOCK_MONOTONIC, &deadline);
  deadline = add_ns(deadline, period_ns);
  for (long tick = 0; tick < ticks; ++tick) {
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr);
    timespec start{};
    clock_gettime(CLOCK_MONOTONIC, &start);
    s.wake_max = std::max(s.wake_max, us_between(deadline, start));  // how late the loop woke
    work();
    timespec end{};
    clock_gettime(CLOCK_MONOTONIC, &end);
    s.control_us.push_back(us_between(start, end));
    const timespec next = add_ns(deadline, period_ns);
    if (us_between(next, end) > 0) {
      ++s.misses;
      if (us_between(next, start) <= 0) ++s.work_caused;
    }
    if (us_between(start, end) * 1e3 > static_cast<double>(period_ns)) ++s.work_misses;
    slack();
    deadline = next;
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) try {
  const Options o = parse(argc, argv);
  using namespace alm;
  experiment::Resolved resolved = experiment::resolve(experiment::Config::load(o.config));  // as alm run would use it
  const experiment::Config& config = resolved.config;
  if (config.spec().task != "arm") throw std::runtime_error(o.config + ": realtime_bench runs the arm task (task = \"arm\")");
  auto plant = std::move(resolved.plant);
  const auto movement = std::move(resolved.movement);
  const int n = plant->dof();
  learn::AsyncLearner::Options ao;
  ao.min_interval = o.publish_interval;
  // --fifo: the learner's threads on every CPU but the last, the control thread on the last
  // (threads inherit their creator's CPUs: the learner is started while this thread has the others)
  const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  const bool pin = o.fifo && o.pin && cpus >= 2 && cpus <= CPU_SETSIZE;
  auto set_cpus = [&](bool last) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (long c = 0; c < cpus; ++c)
      if ((c == cpus - 1) == last) CPU_SET(static_cast<int>(c), &set);
    return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
  };
  bool pinned = pin && set_cpus(false);
  learn::AsyncLearner learner(std::move(resolved.learner), ao);  // the run's learner, built once
  pinned = pinned && set_cpus(true);
  const double dt = config.spec().dt;
  const explore::TrustRule trust = experiment::trust_rule(config);
  // the gains per joint (a configuration gives one for every joint or one per joint)
  // the arm task's laws (alm/control/composite.hpp): the composite with the low gains while the model
  // is trusted, the high-gain PD for the rest of the trial once it is not (PID completion), each
  // bounded by the actuators' limits
  auto low = control::PidGains::pd(n, config.spec().arm.kp, config.spec().arm.kd);
  auto high = control::PidGains::pd(n, config.spec().explore.completion.kp, config.spec().explore.completion.kd);
  low.output_limit = high.output_limit = plant->torque_limit();
  control::Composite composite(low);
  control::Pid completion(high);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);

  bool fifo = false, locked = false;
  if (o.fifo) {  // the usual real-time set-up: memory locked, no heap trimming, a FIFO priority
    locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    sched_param sp{};
    sp.sched_priority = 80;
    fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
  }

  const long period_ns = std::lround(1e9 / o.rate);
  const long ticks = std::lround(o.seconds * o.rate);
  std::vector<double> x(3 * static_cast<std::size_t>(n)), query(x.size()), y(static_cast<std::size_t>(n)), pred(static_cast<std::size_t>(n)),
      conf(static_cast<std::size_t>(n));
  Eigen::VectorXd tau(n), q(n), qd(n), e(n), ed(n);
  long high_gain = 0, trials = 1;
  double predict_max = 0, step_max = 0;
  // each prediction's time, the first from each new snapshot apart from the others
  std::vector<double> predict_first_us, predict_rest_us;
  predict_first_us.reserve(static_cast<std::size_t>(ticks));
  predict_rest_us.reserve(static_cast<std::size_t>(ticks));
  const alm::learn::Learner* last_model = nullptr;
  std::size_t k = 0;
  bool completing = false;
  plant->set_state(movement.front().q, movement.front().qd);
  auto work = [&] {
    if (k + 1 >= movement.size()) {  // the movement again, from its start (a new trial)
      k = 0;
      completing = false;
      ++trials;
      plant->set_state(movement.front().q, movement.front().qd);
    }
    const auto& d = movement[k];
    q = plant->q();
    qd = plant->qd();
    for (int i = 0; i < n; ++i)
      x[static_cast<std::size_t>(i)] = q[i], x[static_cast<std::size_t>(n + i)] = qd[i], x[static_cast<std::size_t>(2 * n + i)] = d.qdd[i];
    timespec t_pred{}, t_pred_end{};
    clock_gettime(CLOCK_MONOTONIC, &t_pred);
    const alm::learn::Learner& model = learner.model();
    model.predict(x, pred, conf);
    clock_gettime(CLOCK_MONOTONIC, &t_pred_end);
    (&model != last_model ? predict_first_us : predict_rest_us).push_back(us_between(t_pred, t_pred_end));
    last_model = &model;
    std::copy(x.begin(), x.end(), query.begin());
    predict_max = std::max(predict_max, us_between(t_pred, t_pred_end));
    bool trusted = true;
    for (int i = 0; i < n; ++i) trusted = trusted && trust.passes(conf[static_cast<std::size_t>(i)]);
    completing = completing || !trusted;  // pid_completion: high gains for the rest of the trial
    e = d.q - q;
    ed = d.qd - qd;
    if (completing)
      completion.update(zero, e, ed, dt, tau);
    else
      composite.control(Eigen::Map<const Eigen::VectorXd>(pred.data(), n), e, ed, dt, tau);
    high_gain += completing;
    timespec t_step{}, t_step_end{};
    clock_gettime(CLOCK_MONOTONIC, &t_step);
    plant->step(tau, dt);
    clock_gettime(CLOCK_MONOTONIC, &t_step_end);
    step_max = std::max(step_max, us_between(t_step, t_step_end));
    const Eigen::VectorXd& a = plant->observed_acceleration();
    const Eigen::VectorXd& applied = plant->applied_torque();
    for (int i = 0; i < n; ++i) x[static_cast<std::size_t>(2 * n + i)] = a[i], y[static_cast<std::size_t>(i)] = applied[i];
    learner.push(x, y);
    ++k;
  };
  double warm_max = 0;
  auto slack = [&] {
    if (!o.warm) return;
    timespec a{}, b{};
    clock_gettime(CLOCK_MONOTONIC, &a);
    const bool took = o.warm_read ? learner.warm_next() : learner.warm_next(query);
    clock_gettime(CLOCK_MONOTONIC, &b);
    if (took) warm_max = std::max(warm_max, us_between(a, b));
  };
  // the machine's own floor beside the working loop: blocks of the same loop without its work
  // and blocks with it, alternating, so that what the machine does meanwhile falls on both alike
  LoopStats idle, run;
  idle.control_us.reserve(static_cast<std::size_t>(ticks));
  run.control_us.reserve(static_cast<std::size_t>(ticks));
  const long block = o.block > 0 ? std::max(1L, std::lround(o.block * o.rate)) : ticks;
  for (long done = 0; done < ticks; done += block) {
    const long b = std::min(block, ticks - done);
    idle.add(run_loop(b, period_ns, [] {}, [] {}));
    if (!o.idle) run.add(run_loop(b, period_ns, work, slack));
  }
  if (o.idle) run = idle;
  const auto c = learner.counts();
  std::printf(
      "{\"config\": \"%s\", \"rate_hz\": %g, \"seconds\": %g, \"ticks\": %ld, \"deadline_misses\": %ld, \"deadline_misses_pct\": %.4f, "
      "\"work_over_period\": %ld, \"missed_by_work\": %ld, \"missed_by_work_pct\": %.4f, \"control_us_p50\": %.1f, "
      "\"control_us_p99\": %.1f, \"control_us_max\": %.1f, \"updates_applied\": %ld, \"updates_skipped\": %ld, \"samples_pushed\": %ld, "
      "\"predict_us_max\": %.1f, \"predict_us_p50\": %s, \"first_predict_us_p50\": %s, \"first_over_p50\": %s, \"step_us_max\": %.1f, \"wake_late_us_max\": %.1f, \"snapshots_published\": %ld, \"fields\": %d, \"trials\": %ld, "
      "\"samples_high_gain\": %ld, \"idle_ticks\": %ld, \"idle_deadline_misses\": %ld, \"idle_deadline_misses_pct\": %.4f, \"idle_control_us_p99\": %.1f, "
      "\"idle_wake_late_us_max\": %.1f, \"added_misses_pp\": %.4f, \"warm\": \"%s\", \"warm_us_max\": %.1f, \"sched_fifo\": %s, \"mlockall\": %s, \"pinned\": %s}\n",
      o.config.c_str(), o.rate, o.seconds, run.ticks, run.misses, run.missed_pct(), run.work_misses, run.work_caused, run.pct(run.work_caused), percentile(run.control_us, 0.5),
      percentile(run.control_us, 0.99), *std::max_element(run.control_us.begin(), run.control_us.end()), c.applied, c.dropped_full + c.dropped_lag, c.pushed,
      predict_max, json_number(percentile(predict_rest_us, 0.5)).c_str(), json_number(percentile(predict_first_us, 0.5)).c_str(),
      json_number(percentile(predict_first_us, 0.5) / percentile(predict_rest_us, 0.5)).c_str(), step_max, run.wake_max, c.published, learner.model().total_size(), trials, high_gain, idle.ticks, idle.misses, idle.missed_pct(),
      percentile(idle.control_us, 0.99), idle.wake_max, run.missed_pct() - idle.missed_pct(), o.warm_read ? "read" : o.warm ? "near" : "off", warm_max, fifo ? "true" : "false",
      locked ? "true" : "false", pinned ? "true" : "false");
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
