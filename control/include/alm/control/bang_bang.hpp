// alm/control/bang_bang.hpp — the bang-bang trajectory (thesis section 4.2.1, after Moore 1990):
// from (x0, v0) to (xg, vg) in time T with constant acceleration +a until the switch time s,
// then -a. Of all such trajectories it has the smallest peak acceleration, and it is cheap
// enough to re-plan at every control step.
//
// With dx = xg - x0 - v0 T, dv = vg - v0 and u = 2 s - T, the boundary conditions are
//   a u = dv,   a (T^2 + 2 u T - u^2) / 4 = dx,
// so u solves dv u^2 + (4 dx - 2 dv T) u - dv T^2 = 0. Its roots multiply to -T^2: exactly one
// lies in [-T, T], which makes the plan unique.
#pragma once

#include <Eigen/Core>

namespace alm::control {

struct BangBang {
  double x0 = 0, v0 = 0;  ///< start
  double T = 0;           ///< duration, s
  double a = 0;           ///< acceleration of the first phase (the second is -a)
  double s = 0;           ///< switch time, in [0, T]

  /// Throws std::invalid_argument for T <= 0 or non-finite inputs.
  static BangBang plan(double x0, double v0, double xg, double vg, double T);

  double acceleration(double t) const { return t < s ? a : -a; }
  double velocity(double t) const;
  double position(double t) const;
};

}  // namespace alm::control
