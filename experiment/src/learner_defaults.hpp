// The learners' defaults derived from the task, for the parameters a configuration leaves unset,
// so that a new robot needs only its model and a movement. Private to the experiment module.
//
// From the states x = (q, qd, qdd) of the movement to learn (the desired ones; never a held-out
// movement's), per input i:
//   s_i = max - min of x_i over the movement, but at least a tenth of the largest such range of
//         its kind (angles, velocities, accelerations: an input that hardly moves is not blown
//         up), and 1 for a kind that does not move at all;
// then
//   lwpr.norm_in  = s: the movement spans about one unit along every input, whatever the units
//                 (rad or m) and the robot's size and speed;
//   lwpr.init_D   = D I with D = q_gen / rho^2: LWPR's own rule for adding fields (a new field
//                 wherever no field is activated above w_gen, i.e. (x - c)^T D (x - c) >= q_gen =
//                 -2 ln w_gen for the Gaussian kernel, 4 (1 - sqrt(w_gen)) for the bisquare),
//                 run over the movement's states in order, makes kFieldsPerMovement fields when
//                 their radius in the scaled inputs is rho;
//   lwpr.update_D = false: along one movement the data lie on a curve swept again and again, and
//                 the stochastic leave-one-out gradient of the metric sees a field's samples in
//                 runs from one side at a time (hundreds of them per pass at 1 kHz): with the
//                 reference's rate (init_alpha 50) a field can widen until it spans every state
//                 (docs/robots.md, "Any robot").
//   ssgp.fit_region = the movement's box of x widened by s / 2 on either side: the
//                 standardisation and the hyper-parameter fits learn from the samples near the
//                 task only, so a runaway trial cannot stretch the length scales.
#pragma once

#include "alm/experiment/config.hpp"

#include <alm/control/min_jerk.hpp>

#include <Eigen/Core>

#include <vector>

namespace alm::experiment {

/// Fields the derived init_D gives one pass over the movement (the rule above).
inline constexpr int kFieldsPerMovement = 25;

/// s above, per input (3 dof): the movement's range of each input, floored per kind.
Eigen::VectorXd input_scales(const std::vector<control::TrajectoryPoint>& movement);

/// The radius rho (in inputs divided by `scale`) for which adding a field wherever no centre lies
/// within rho, over `states` in order, makes `fields` fields (the largest such radius found by
/// bisection; the count falls as rho grows).
double covering_radius(const std::vector<Eigen::VectorXd>& states, const Eigen::VectorXd& scale, int fields);

/// Derives the parameters above that the configuration leaves unset, for the learner it names,
/// each with its origin ("derived from the movement: ...").
void derive_learner_defaults(Config& c, const std::vector<control::TrajectoryPoint>& movement);

}  // namespace alm::experiment
