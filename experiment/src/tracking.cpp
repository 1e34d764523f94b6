#include "tracking.hpp"

#include <alm/control/composite.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace alm::experiment {

double track(sim::Plant& twin, const std::vector<control::TrajectoryPoint>& movement, double dt, TrackingLaw law, const TrackingGains& gains,
             const learn::Learner* model, std::vector<Eigen::VectorXd>* path) {
  if (movement.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  const int n = twin.dof();
  if (path) path->clear();
  twin.reset();
  twin.set_state(movement.front().q, movement.front().qd);
  control::Composite composite(gains.low);
  control::Pid pd(gains.high);
  Eigen::VectorXd x(3 * n), feedforward(n), tau(n);
  double sq = 0;
  try {
    for (std::size_t k = 0; k + 1 < movement.size(); ++k) {
      const auto& d = movement[k];
      const Eigen::VectorXd e = d.q - twin.q(), ed = d.qd - twin.qd();
      if (law == TrackingLaw::pid) {
        tau = pd.update(e, ed, dt);
      } else {
        if (law == TrackingLaw::truth) {
          feedforward = twin.inverse_dynamics(twin.q(), twin.qd(), d.qdd);
        } else {
          x << twin.q(), twin.qd(), d.qdd;
          feedforward = model->predict(x).y;
          if (!feedforward.allFinite()) feedforward.setZero();
        }
        composite.control(feedforward, e, ed, dt, tau);
      }
      twin.step(tau, dt);
      sq += (twin.q() - movement[k + 1].q).squaredNorm();
      if (path) path->push_back(twin.q());
    }
  } catch (const sim::Diverged&) {
    return std::numeric_limits<double>::infinity();
  }
  return std::sqrt(sq / static_cast<double>(movement.size() - 1));
}

double median(std::vector<double> v) {
  std::erase_if(v, [](double x) { return std::isnan(x); });
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace alm::experiment
