// What a batch of samples would teach the model (alm/ssgp.hpp, Model::variance_reduction): the
// Woodbury identity on the posterior's square-root information form.
#include "state.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include <cmath>
#include <string>

namespace alm::ssgp {

std::vector<double> Model::variance_reduction(const std::vector<std::pair<Eigen::MatrixXd, double>>& batches, const Eigen::MatrixXd& reference,
                                             std::vector<double>* weighted) const {
  const State& s = *s_;
  const int n_in = s.params.n_in, D = s.params.features;
  auto check = [&](const Eigen::MatrixXd& x, const std::string& what) {
    if (x.rows() != n_in)
      throw Error("ssgp: variance_reduction: " + what + " has " + std::to_string(x.rows()) + " rows; the model has " + std::to_string(n_in) + " inputs");
    if (!x.allFinite()) throw Error("ssgp: variance_reduction: " + what + " holds a value that is not finite");
  };
  check(reference, "the reference");
  for (const auto& [x, w] : batches) {
    check(x, "a batch");
    if (!(w > 0) || !std::isfinite(w)) throw Error("ssgp: variance_reduction: a batch's weight must be positive and finite");
  }
  std::vector<double> out(batches.size(), 0.0);
  if (weighted) weighted->assign(batches.size(), 0.0);
  if (!s.started) return out;
  // R (upper, D x D) from its packed rows; Z = R^-T Phi for a set of points, one per column
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(D, D);
  for (int k = 0; k < D; ++k)
    for (int j = k; j < D; ++j) R(k, j) = s.R_row(k)[j];
  auto whitened = [&](const Eigen::MatrixXd& x) {
    Eigen::MatrixXd phi(D, x.cols());
    for (Eigen::Index c = 0; c < x.cols(); ++c) detail::features(s, x.col(c).data(), phi.col(c).data());
    R.transpose().triangularView<Eigen::Lower>().solveInPlace(phi);
    return phi;
  };
  const Eigen::MatrixXd Zr = whitened(reference);
  const double scale = s.sn * s.sn * s.std_y.cwiseProduct(s.kappa).squaredNorm();  // sn^2, each output's (kappa scale)^2, summed
  // each reference point's variance now, sn^2 (1 + |z_r|^2) per output's scale^2, over their mean
  Eigen::VectorXd weight = (1.0 + Zr.colwise().squaredNorm().array()).matrix().transpose();
  if (weight.size() > 0) weight /= weight.mean();
  for (std::size_t b = 0; b < batches.size(); ++b) {
    const auto& [x, w] = batches[b];
    if (x.cols() == 0) continue;
    const Eigen::MatrixXd Z = whitened(x);
    Eigen::MatrixXd S = Eigen::MatrixXd::Identity(x.cols(), x.cols());
    S.selfadjointView<Eigen::Lower>().rankUpdate(Z.transpose(), w);  // I + w Z^T Z
    const Eigen::MatrixXd G = std::sqrt(w) * (Z.transpose() * Zr);   // sqrt(w) Z^T z_r, one column per reference point
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    const Eigen::MatrixXd X = llt.matrixL().solve(G);  // |L^-1 G|^2 = trace(G^T S^-1 G)
    out[b] = scale * X.squaredNorm();
    if (weighted) (*weighted)[b] = scale * X.colwise().squaredNorm().dot(weight);
  }
  return out;
}

}  // namespace alm::ssgp
