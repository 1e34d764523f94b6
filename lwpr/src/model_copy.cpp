// Copies of an LWPR model: the whole state (copy construction, and assignment member by member
// into the storage a model already has), and a copy for prediction only, which leaves out what
// only learning reads.
#include "state.hpp"

#include <memory>

namespace alm::lwpr {

using detail::Field;
using detail::Output;

Model::Model(const Model& o) : s_(std::make_unique<State>(*o.s_)) {}
Model& Model::operator=(const Model& o) {
  // Member by member, into the storage this model already has: a model copied into the same
  // object again and again (a snapshot refreshed) reuses its fields' memory instead of
  // allocating and touching every page anew.
  if (this != &o) {
    if (s_)
      *s_ = *o.s_;
    else
      s_ = std::make_unique<State>(*o.s_);
  }
  return *this;
}
// A member added to Field (or to State) must be copied by copy_for_prediction if anything it
// keeps (predict, predict_jacobian, novelty, activations, field, diagnostics) reads it.
static_assert(sizeof(void*) != 8 || sizeof(Field) == 520, "Field changed: does copy_for_prediction copy the new member?");

void Model::warm() const {
  const State& m = *s_;
  const auto n = static_cast<Eigen::Index>(m.params.n_in);
  double s = 0.0;
  for (const auto& o : m.outputs) {
    s += o.geo.touch();
    for (const auto& f : o.fields) {
      const Eigen::Index R = f.n_reg;
      s += f.beta0 + f.lin0 + f.err_s2 + f.err_w + f.prior_w + f.SSp + f.sum_e2 + f.mean_x.head(n).sum();
      s += f.U.leftCols(R).sum() + f.P.leftCols(R).sum() + f.beta.head(R).sum() + f.SSs2.head(R).sum() + f.n_data.head(R).sum() +
           f.sum_w.head(R).sum() + f.sum_e_cv2.head(R).sum();
    }
  }
  // What a prediction reads first, read again last, so that it is what the caches keep when the
  // whole model does not fit in them.
  for (const auto& o : m.outputs) s += o.geo.touch_screen();
  volatile double sink = s;  // read, not optimised away
  (void)sink;
}

void Model::copy_for_prediction(Model& into) const {
  if (&into == this) return;  // nothing to copy
  const State& m = *s_;
  if (!into.s_) into.s_ = std::make_unique<State>(m.params);
  State& t = *into.s_;
  t.params = m.params;
  t.init_M = m.init_M;
  t.name = m.name;
  t.n_data = m.n_data;
  t.mean_x = m.mean_x;
  t.var_x = m.var_x;
  t.mean_y = m.mean_y;
  t.var_y = m.var_y;
  t.lin = m.lin;
  t.rejected_updates = m.rejected_updates;
  t.kappa_up = m.kappa_up;
  t.kappa_down = m.kappa_down;
  t.q_rank = m.q_rank;
  t.predicts_only = true;
  t.outputs.resize(m.outputs.size());
  for (std::size_t d = 0; d < m.outputs.size(); ++d) {
    const Output& o = m.outputs[d];
    Output& to = t.outputs[d];
    to.n_pruned = o.n_pruned;
    to.kappa = o.kappa;
    to.geo = o.geo;
    to.fields.resize(o.fields.size());
    for (std::size_t k = 0; k < o.fields.size(); ++k) {
      const Field& f = o.fields[k];
      Field& g = to.fields[k];
      // what predictions, the bound, novelty and field() read (Field's scalars and the members
      // before D, then D, c and var_x); the rest stays as it was, unread
      g.n_reg = f.n_reg;
      g.trustworthy = f.trustworthy;
      g.w = f.w;
      g.w_at = f.w_at;
      g.sum_e2 = f.sum_e2;
      g.beta0 = f.beta0;
      g.SSp = f.SSp;
      g.err_s2 = f.err_s2;
      g.err_w = f.err_w;
      g.prior_w = f.prior_w;
      g.lin0 = f.lin0;
      g.lin_beta = f.lin_beta;
      g.mean_x = f.mean_x;
      g.U = f.U;
      g.P = f.P;
      g.beta = f.beta;
      g.SSs2 = f.SSs2;
      g.n_data = f.n_data;
      g.sum_w = f.sum_w;
      g.sum_e_cv2 = f.sum_e_cv2;
      g.D = f.D;
      g.c = f.c;
      g.var_x = f.var_x;
    }
  }
}

bool Model::predicts_only() const { return s_->predicts_only; }

}  // namespace alm::lwpr
