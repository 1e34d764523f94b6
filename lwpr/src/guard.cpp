// The update guard: what one update of a receptive field may change, saved before and checked
// after, so that no sequence of finite samples leaves a value that is not finite in a model.
//
// An update changes (update_means, update_regression, update_distance_metric): beta0, SSp,
// sum_e2; mean_x, var_x (N); s, beta, sum_w, SSs2, SSYres, sum_e_cv2, H, r (R); U, P,
// SXresYres, SSXres (N x R); and the metric D, M, alpha, h, b: their diagonals when diag_only
// (N each), all of them (N x N each) otherwise. Projections are added and forgetting factors
// advanced only after the check, from values that are then known to be finite.
#include "state.hpp"

#include <cmath>
#include <cstddef>

namespace alm::lwpr::detail {

namespace {

// Calls fn(pointer, count, stride) for every block of doubles an update may change.
template <class F, class Fld>
void for_each_mutable(Fld& f, bool diag_only, F&& fn) {
  const auto n = static_cast<std::ptrdiff_t>(f.c.size());
  const auto R = static_cast<std::ptrdiff_t>(f.n_reg);
  fn(&f.beta0, 1, 1);
  fn(&f.SSp, 1, 1);
  fn(&f.sum_e2, 1, 1);
  fn(f.mean_x.data(), n, 1);
  fn(f.var_x.data(), n, 1);
  for (auto* v : {&f.s, &f.beta, &f.sum_w, &f.SSs2, &f.SSYres, &f.sum_e_cv2, &f.H, &f.r}) fn(v->data(), R, 1);
  for (auto* m : {&f.U, &f.P, &f.SXresYres, &f.SSXres}) fn(m->data(), n * R, 1);
  for (auto* m : {&f.D, &f.M, &f.alpha, &f.h, &f.b}) {
    if (diag_only) fn(m->data(), n, n + 1);
    else fn(m->data(), n * n, 1);
  }
}

}  // namespace

void FieldSnapshot::save(const Field& f, bool diag_only) {
  std::size_t need = 0;
  for_each_mutable(f, diag_only, [&](const double*, std::ptrdiff_t count, std::ptrdiff_t) { need += static_cast<std::size_t>(count); });
  if (buf_.size() < need) buf_.resize(need);  // grows to the largest field once, then never again
  double* out = buf_.data();
  for_each_mutable(f, diag_only, [&](const double* p, std::ptrdiff_t count, std::ptrdiff_t stride) {
    for (std::ptrdiff_t i = 0; i < count; ++i) *out++ = p[i * stride];
  });
  trustworthy_ = f.trustworthy;
}

void FieldSnapshot::restore(Field& f, bool diag_only) const {
  const double* in = buf_.data();
  for_each_mutable(f, diag_only, [&](double* p, std::ptrdiff_t count, std::ptrdiff_t stride) {
    for (std::ptrdiff_t i = 0; i < count; ++i) p[i * stride] = *in++;
  });
  f.trustworthy = trustworthy_;
}

bool healthy(const Field& f, bool diag_only) {
  // x * 0 is 0 for every finite x and NaN otherwise: one sum tells whether all are finite, and
  // the loop has no branch to stop the compiler from vectorising it.
  double nan_if_any = 0.0;
  for_each_mutable(f, diag_only, [&](const double* p, std::ptrdiff_t count, std::ptrdiff_t stride) {
    for (std::ptrdiff_t i = 0; i < count; ++i) nan_if_any += p[i * stride] * 0.0;
  });
  if (nan_if_any != 0.0) return false;
  for (int r = 0; r < f.n_reg; ++r)
    if (!(f.SSs2[r] > 0.0)) return false;
  for (Eigen::Index i = 0; i < f.D.rows(); ++i)
    if (!(f.D(i, i) > 0.0) || f.M(i, i) == 0.0) return false;
  return true;
}

}  // namespace alm::lwpr::detail
