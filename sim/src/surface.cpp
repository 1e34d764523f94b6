#include "alm/sim/surface.hpp"

#include "alm/sim/plant.hpp"

#include <muParser.h>

#include <mutex>

#include <cmath>

namespace alm::sim {

// muParser evaluates through the variable x it was compiled against: one evaluation at a time,
// so that the const calls are thread-safe.
struct Surface::Parsers {
  std::mutex m;
  double x = 0.0;
  mu::Parser f, df;
};

namespace {

void compile(mu::Parser& p, double* x, const std::string& expr, const char* what) {
  try {
    p.DefineVar("x", x);
    p.SetExpr(expr);
    *x = 0.0;
    const double v = p.Eval();  // muParser reports unknown variables and syntax on first use
    if (!std::isfinite(v)) throw Error(std::string(what) + " '" + expr + "' is not finite at x = 0");
  } catch (const mu::Parser::exception_type& e) {
    throw Error(std::string(what) + " '" + expr + "' does not parse: " + e.GetMsg() + " (the only variable is x)");
  }
}

}  // namespace

Surface::Surface(const std::string& f, const std::string& slope) : f_(f), df_(slope), p_(std::make_unique<Parsers>()) {
  if (f.empty()) throw Error("surface formula is empty");
  compile(p_->f, &p_->x, f_, "surface formula");
  if (!df_.empty()) compile(p_->df, &p_->x, df_, "surface slope formula");
}

Surface::~Surface() = default;
Surface::Surface(const Surface& o) : Surface(o.f_, o.df_) {}
Surface& Surface::operator=(const Surface& o) {
  if (this != &o) *this = Surface(o);
  return *this;
}

double Surface::height(double x) const {
  const std::lock_guard lock(p_->m);
  p_->x = x;
  return p_->f.Eval();
}

double Surface::slope(double x) const {
  const std::lock_guard lock(p_->m);
  if (df_.empty()) return p_->f.Diff(&p_->x, x);
  p_->x = x;
  return p_->df.Eval();
}

}  // namespace alm::sim
