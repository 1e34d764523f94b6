// Plant steps per second (docs/robots.md, "Plants"): the particle at 10 ms, the arms at 1 ms. The goal:
// the arm simulates at least 200 times faster than real time, so that learning, not physics, is
// what a run costs. Counter x_realtime = simulated seconds per wall-clock second.
#include <alm/sim/mujoco_plant.hpp>
#include <alm/sim/ode_arm.hpp>
#include <alm/sim/particle.hpp>
#include <alm/sim/two_link_arm.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

namespace {

using namespace alm::sim;

void steps(benchmark::State& state, Plant& p, double dt) {
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(p.dof());
  long k = 0;
  for (auto _ : state) {
    for (int i = 0; i < p.dof(); ++i) tau[i] = std::sin(0.001 * static_cast<double>(k) + i);
    p.step(tau, dt);
    if (++k % 100000 == 0) p.reset();
    benchmark::DoNotOptimize(p.time());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["x_realtime"] = benchmark::Counter(static_cast<double>(state.iterations()) * dt, benchmark::Counter::kIsRate);
}

void particle(benchmark::State& state) {
  Particle p;
  steps(state, p, 0.01);
}

void mujoco_arm(benchmark::State& state, const char* integrator) {
  MujocoParams mp;
  mp.model = std::string(ALM_MODELS_DIR) + "/arm2.xml";
  mp.integrator = integrator;
  MujocoPlant p(mp);
  steps(state, p, 0.001);
}

void ode_arm(benchmark::State& state) {
  OdeArm p;
  steps(state, p, 0.001);
}

void analytic_arm(benchmark::State& state) {
  AnalyticArm p;
  steps(state, p, 0.001);
}

}  // namespace

BENCHMARK(particle);
BENCHMARK_CAPTURE(mujoco_arm, rk4, "rk4");
BENCHMARK_CAPTURE(mujoco_arm, euler, "euler");
BENCHMARK(ode_arm);
BENCHMARK(analytic_arm);

BENCHMARK_MAIN();
