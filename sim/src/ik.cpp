#include "alm/sim/ik.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>

namespace alm::sim {

namespace {

std::string point_text(const Eigen::Vector3d& p) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.4g, %.4g, %.4g)", p[0], p[1], p[2]);
  return b;
}

}  // namespace

std::vector<Eigen::VectorXd> follow_path(const MujocoPlant& plant, int site, const std::vector<Eigen::Vector3d>& path, const Eigen::VectorXd& q_start,
                                         const Eigen::VectorXd& q_rest, const IkParams& params) {
  const int n = plant.dof();
  check_vector("ik: q_start", q_start, n);
  check_vector("ik: q_rest", q_rest, n);
  if (!(params.damping >= 0) || !(params.tolerance > 0) || params.max_iterations < 1) throw Error("ik: bad parameters");
  const Eigen::MatrixX2d range = plant.joint_ranges();
  const double lambda2 = params.damping * params.damping;
  std::vector<Eigen::VectorXd> out;
  out.reserve(path.size());
  Eigen::VectorXd q = q_start;
  // every matrix and vector of an iteration, allocated once (the arithmetic is the same as with
  // temporaries: the same products, evaluated the same way)
  Eigen::MatrixXd J, damped(n, 3), exact(n, 3), projector(n, n);
  Eigen::VectorXd to_rest(n), null_step(n), step(n);
  for (std::size_t k = 0; k < path.size(); ++k) {
    const Eigen::Vector3d& target = path[k];
    double error = INFINITY;
    for (int it = 0; it < params.max_iterations; ++it) {
      const Eigen::Vector3d e = target - plant.site_position(site, q, &J);
      error = e.norm();
      // the task step damped (robust near singularities); the null-space projector exact in every
      // direction of the tip where J J^T is well conditioned, else the task would be pushed off by
      // the posture term. An arm that cannot move its tip along some direction (a planar arm's
      // normal: an eigenvalue of 0) has that direction damped and the others exact.
      const Eigen::Matrix3d JJ = J * J.transpose();
      damped.noalias() = J.transpose() * (JJ + lambda2 * Eigen::Matrix3d::Identity()).ldlt().solve(Eigen::Matrix3d::Identity());
      const double conditioned = 1e3 * lambda2;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(JJ, Eigen::EigenvaluesOnly);
      if (eig.eigenvalues()[0] > conditioned) {
        exact.noalias() = J.transpose() * JJ.ldlt().solve(Eigen::Matrix3d::Identity());
      } else if (eig.eigenvalues()[2] > conditioned) {
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> full(JJ);
        Eigen::Vector3d w;
        for (int i = 0; i < 3; ++i) {
          const double ev = full.eigenvalues()[i];
          w[i] = ev > conditioned ? 1 / ev : 1 / (ev + lambda2);
        }
        exact = J.transpose() * full.eigenvectors() * w.asDiagonal() * full.eigenvectors().transpose();
      } else {
        exact = damped;
      }
      projector.noalias() = exact * J;
      projector = Eigen::MatrixXd::Identity(n, n) - projector;
      to_rest = q_rest - q;
      null_step.noalias() = projector * to_rest;
      step = damped * e + null_step;
      q += step;
      if (!q.allFinite()) break;
      if (error < params.tolerance && null_step.norm() < params.tolerance) break;
    }
    if (!q.allFinite() || !(error < params.reach_tolerance)) {
      throw IkError("the tip cannot reach " + point_text(target) + " (sample " + std::to_string(k) + " of the path): it stays " +
                        std::to_string(error) + " m away",
                    k, error);
    }
    for (int j = 0; j < n; ++j) {
      if (q[j] < range(j, 0) - 1e-9 || q[j] > range(j, 1) + 1e-9) {
        char b[200];
        std::snprintf(b, sizeof b, "reaching %s (sample %zu of the path) needs joint %d at %.4g rad, outside its range [%.4g, %.4g]",
                      point_text(target).c_str(), k, j + 1, q[j], range(j, 0), range(j, 1));
        throw IkError(b, k, 0.0);
      }
    }
    out.push_back(q);
  }
  return out;
}

}  // namespace alm::sim
