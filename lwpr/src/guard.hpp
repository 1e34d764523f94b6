// The update guard: what one update of a receptive field may change, saved before the update
// and checked after it, so that no sequence of finite samples leaves a value that is not finite
// (or a metric that is not positive definite) in a model: such an update is undone, the field
// keeps its previous state.
//
// An update changes (update_means, update_regression, update_distance_metric): beta0, SSp,
// sum_e2; mean_x, var_x (N); s, beta, sum_w, SSs2, SSYres, sum_e_cv2, H, r (R); U, P,
// SXresYres, SSXres (N x R, contiguous); the metric D, M, alpha, h, b: their diagonals when
// diag_only (N each, stride N + 1), all of them (N x N each) otherwise; and the trustworthy flag.
// Projections are added and forgetting factors advanced only after the check.
//
// Templates on Nc (the input dimension when known at compile time, 0: run time) like the update
// kernels, so that for small models the copies and the check unroll.
#pragma once

#include "state.hpp"

#include <cstring>

namespace alm::lwpr::detail {

namespace guard {

// Calls op(pointer, count, stride) for each block an update may change, in a fixed order.
template <int Nc, class F, class Fld>
inline void for_each_block(Fld& f, int n_rt, bool diag_only, F&& op) {
  const int n = Nc > 0 ? Nc : n_rt;
  const int R = f.n_reg;
  op(&f.beta0, 1, 1);
  op(&f.SSp, 1, 1);
  op(&f.sum_e2, 1, 1);
  op(f.mean_x.data(), n, 1);
  op(f.var_x.data(), n, 1);
  op(f.s.data(), R, 1);
  op(f.beta.data(), R, 1);
  op(f.sum_w.data(), R, 1);
  op(f.SSs2.data(), R, 1);
  op(f.SSYres.data(), R, 1);
  op(f.sum_e_cv2.data(), R, 1);
  op(f.H.data(), R, 1);
  op(f.r.data(), R, 1);
  op(f.P.data(), n * R, 1);
  op(f.U.data(), n * R, 1);
  op(f.SXresYres.data(), n * R, 1);
  op(f.SSXres.data(), n * R, 1);
  const int m = diag_only ? n : n * n, stride = diag_only ? n + 1 : 1;
  op(f.D.data(), m, stride);
  op(f.M.data(), m, stride);
  op(f.alpha.data(), m, stride);
  op(f.h.data(), m, stride);
  op(f.b.data(), m, stride);
}

// x - x is 0 for every finite x and NaN otherwise, and NaN survives any sum: four independent
// sums (no branch, no long dependency chain) tell whether a block is finite.
struct FiniteSum {
  double acc[4] = {0.0, 0.0, 0.0, 0.0};
  void operator()(const double* p, int count, int stride) {
    int i = 0;
    if (stride == 1)
      for (; i + 4 <= count; i += 4)
        for (int k = 0; k < 4; ++k) acc[k] += p[i + k] - p[i + k];
    for (; i < count; ++i) acc[0] += p[i * stride] - p[i * stride];
  }
  bool finite() const { return acc[0] + acc[1] + acc[2] + acc[3] == 0.0; }
};

// out[0, count) = in[0, count): blocks of four as fixed-size copies (inlined as vector moves), the
// rest one by one. Most blocks are a few numbers long, where a call to the C library's memcpy
// costs more than the copy.
inline void copy_short(double* out, const double* in, int count) {
  int i = 0;
  for (; i + 4 <= count; i += 4) std::memcpy(out + i, in + i, 4 * sizeof(double));
  switch (count - i) {
    case 3: out[i + 2] = in[i + 2]; [[fallthrough]];
    case 2: out[i + 1] = in[i + 1]; [[fallthrough]];
    case 1: out[i] = in[i]; [[fallthrough]];
    default: break;
  }
}

}  // namespace guard

/// Copies what an update of f may change into the workspace's snapshot.
template <int Nc>
void save_snapshot(const Field& f, int n_rt, bool diag_only, FieldSnapshot& snap) {
  const int n = Nc > 0 ? Nc : n_rt;
  const auto need = static_cast<std::size_t>(3 + 2 * n + 8 * f.n_reg + 4 * n * f.n_reg + 5 * (diag_only ? n : n * n));
  if (snap.buf.size() < need) snap.buf.resize(need);  // grows with the largest field once, then never
  double* out = snap.buf.data();
  guard::for_each_block<Nc>(f, n, diag_only, [&](const double* p, int count, int stride) {
    if (stride == 1)
      guard::copy_short(out, p, count);
    else
      for (int i = 0; i < count; ++i) out[i] = p[i * stride];
    out += count;
  });
  snap.trustworthy = f.trustworthy;
}

/// Puts f back as save_snapshot found it.
template <int Nc>
void restore_snapshot(Field& f, int n, bool diag_only, const FieldSnapshot& snap) {
  const double* in = snap.buf.data();
  guard::for_each_block<Nc>(f, n, diag_only, [&](double* p, int count, int stride) {
    for (int i = 0; i < count; ++i) p[i * stride] = in[i];
    in += count;
  });
  f.trustworthy = snap.trustworthy;
}

/// Whether what an update changed is finite, SSs2 positive and the metric positive definite
/// (D = M^T M with M upper triangular: every M_ii != 0 and every D_ii > 0). Reads only what it
/// must, because the rest follows:
///   mean_x and beta0 are convex combinations of finite values;
///   U_r is SXresYres_r / |SXresYres_r| (|U_r| = 1) or, where that norm is not finite, unchanged;
///   SXresYres is finite exactly when every |SXresYres_r|^2 is: sxy_finite, from the regression;
///   P_r = SSXres_r / SSs2_r with SSs2_r finite and positive: P is finite only if SSXres is;
///   D = M^T M: D is finite only if M is; without meta learning alpha only halves and h, b stay.
template <int Nc>
bool healthy(const Field& f, int n_rt, bool diag_only, bool meta, bool sxy_finite) {
  if (!sxy_finite) return false;
  const int n = Nc > 0 ? Nc : n_rt;
  const int R = f.n_reg;
  guard::FiniteSum sum;
  sum(&f.SSp, 1, 1);
  sum(&f.sum_e2, 1, 1);
  sum(f.var_x.data(), n, 1);
  for (const auto* v : {&f.s, &f.beta, &f.sum_w, &f.SSs2, &f.SSYres, &f.sum_e_cv2, &f.H, &f.r}) sum(v->data(), R, 1);
  sum(f.P.data(), n * R, 1);
  const int m = diag_only ? n : n * n, stride = diag_only ? n + 1 : 1;
  sum(f.D.data(), m, stride);
  if (meta)
    for (const auto* a : {&f.alpha, &f.h, &f.b}) sum(a->data(), m, stride);
  if (!sum.finite()) return false;
  bool ok = true;
  for (int r = 0; r < R; ++r) ok &= f.SSs2[r] > 0.0;
  for (int i = 0; i < n; ++i) ok &= f.D(i, i) > 0.0 && f.M(i, i) != 0.0;
  return ok;
}

}  // namespace alm::lwpr::detail
