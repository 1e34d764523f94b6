#!/usr/bin/python3
"""pid_completion written in Python: the thesis's algorithm for a track task (section 4.2.2), step
for step as the built-in strategy (explore/src/pid_completion.cpp) does it, so that a run with
either gives the same steps.csv, byte for byte.

While the bound passes theta, the composite controller (the model's torque plus the task's
low-gain PD) acts; at the first step of a trial where it does not, the state reached is the
setpoint and a high-gain PD finishes the movement from there,

    tau = kp e + kd de/dt,   e = q_desired - q,

learning from every step. The PD is a PID without its integral term, written as the library's
(alm/control/pid.hpp) so that every sum is made in the same order.

    /usr/bin/python3 examples/pid_completion.py configs/arm2.toml runs/py-completion [key=value ...]

Start here for a strategy of your own: subclass alm.Strategy, keep what step() needs between
calls on self, and act through ctx.
"""

import sys

import numpy as np

import alm


class PidCompletion(alm.Strategy):
    name = "pid_completion"

    def configure(self, config):
        explore = config["explore"]
        self.kp, self.kd = explore["completion_kp"], explore["completion_kd"]
        self.feedforward = explore["completion_feedforward"]
        self.resume = explore["completion_resume"]

    def supports(self, task):
        return task == "track"

    def begin_trial(self, ctx):
        self.completing = False
        n = ctx.dof
        # one gain for every joint or one per joint; no integral term and no limits (a PD)
        self.gain_p = np.broadcast_to(np.asarray(self.kp, dtype=float), (n,)).copy()
        self.gain_d = np.broadcast_to(np.asarray(self.kd, dtype=float), (n,)).copy()
        self.gain_i = np.zeros(n)
        self.integral = np.zeros(n)

    def pid(self, e, e_rate, dt):
        self.integral = np.minimum(np.maximum(self.integral + dt * e, -np.inf), np.inf)
        return self.gain_p * e + self.gain_i * self.integral + self.gain_d * e_rate

    def step(self, ctx, step):
        trusted = ctx.trusted(step.p)
        if not self.completing and not trusted:
            self.completing = True  # the setpoint is the last trusted state; PID finishes from here
            ctx.begin_setpoint()
        elif self.completing and trusted and self.resume:
            self.completing = False  # ALM's variant: the model is trusted here again
            ctx.end_setpoint()
        if self.completing:
            u = self.pid(step.error, step.error_rate, ctx.dt)
            if self.feedforward and step.p.finite:
                u = step.p.tau + u
            ctx.act(u, alm.Mode.exploring, step.qdd_desired, step.p, alm.Gains.high)
            return False
        ctx.act(step.command, alm.Mode.controlled, step.qdd_desired, step.p, alm.Gains.low)
        return True

    def end_trial(self, ctx, end):
        ctx.end_setpoint()


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__.split("\n\n")[3])
    overrides = {}
    for a in argv[3:]:
        key, _, value = a.partition("=")
        overrides[key.replace(".", "__")] = int(value) if value.lstrip("-").isdigit() else float(value)
    run = alm.run(argv[1], argv[2], strategy=PidCompletion(), **overrides)
    print(f"{run.dir}: {run.summary['trials']} trials, {run.summary['samples_high_gain']} high-gain samples, nmse on the movement {run.summary['nmse_task'][-1]:.4g}")


if __name__ == "__main__":
    main(sys.argv)
