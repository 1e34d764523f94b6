#include "alm/control/bang_bang.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace alm::control {

BangBang BangBang::plan(double x0, double v0, double xg, double vg, double T) {
  if (!(T > 0) || !std::isfinite(T)) throw std::invalid_argument("bang-bang: duration must be positive (got " + std::to_string(T) + ")");
  if (!std::isfinite(x0) || !std::isfinite(v0) || !std::isfinite(xg) || !std::isfinite(vg)) {
    throw std::invalid_argument("bang-bang: start and goal must be finite");
  }
  BangBang b;
  b.x0 = x0, b.v0 = v0, b.T = T;
  const double dx = xg - x0 - v0 * T, dv = vg - v0;
  double u;
  if (dv == 0.0) {
    u = 0.0;  // symmetric: switch half-way, a = 4 dx / T^2
    b.a = 4.0 * dx / (T * T);
  } else {
    // dv u^2 + B u - dv T^2 = 0; take the root with |u| <= T, computed without cancellation.
    const double B = 4.0 * dx - 2.0 * dv * T;
    const double disc = std::sqrt(B * B + 4.0 * dv * dv * T * T);
    const double q = -0.5 * (B + std::copysign(disc, B == 0.0 ? 1.0 : B));
    const double r1 = q / dv, r2 = -dv * T * T / q;
    u = std::abs(r1) <= std::abs(r2) ? r1 : r2;
    u = std::clamp(u, -T, T);
    b.a = dv / u;
  }
  b.s = 0.5 * (u + T);
  return b;
}

double BangBang::velocity(double t) const {
  if (t < s) return v0 + a * t;
  return v0 + a * s - a * (t - s);
}

double BangBang::position(double t) const {
  if (t < s) return x0 + v0 * t + 0.5 * a * t * t;
  const double xs = x0 + v0 * s + 0.5 * a * s * s, vs = v0 + a * s, d = t - s;
  return xs + vs * d - 0.5 * a * d * d;
}

}  // namespace alm::control
