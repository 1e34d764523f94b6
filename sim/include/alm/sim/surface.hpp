// alm/sim/surface.hpp — the landscape f(x) a particle slides on, as a formula in x.
//
// Formulas are muParser expressions in the one variable x (sin, cos, exp, ^, ...), so a user can
// try another landscape without recompiling. The slope f'(x) comes from a second formula when one
// is given, else from muParser's fourth-order central difference.
#pragma once

#include <memory>
#include <string>

namespace alm::sim {

class Surface {
 public:
  /// The thesis's surface, eq. 4.7: f(x) = 4 exp(-(1 - x)^2) + sin x.
  static constexpr const char* kDefault = "4*exp(-(1-x)^2)+sin(x)";
  /// Its derivative (thesis Fig. 5.4): f'(x) = (8 - 8x) exp(-(1 - x)^2) + cos x.
  static constexpr const char* kDefaultSlope = "(8-8*x)*exp(-(1-x)^2)+cos(x)";

  /// Throws Error naming the formula if it does not parse, uses a variable other than x, or is
  /// not finite at x = 0. An empty slope means: differentiate f numerically.
  explicit Surface(const std::string& f = kDefault, const std::string& slope = kDefaultSlope);
  ~Surface();
  Surface(const Surface&);
  Surface& operator=(const Surface&);

  double height(double x) const;  ///< f(x), metres
  double slope(double x) const;   ///< f'(x)
  const std::string& formula() const { return f_; }
  const std::string& slope_formula() const { return df_; }  ///< empty: numeric

 private:
  struct Parsers;
  std::string f_, df_;
  std::unique_ptr<Parsers> p_;  // muParser evaluates through mutable state: one copy per Surface
};

}  // namespace alm::sim
