// The learned model's confidence band as the live view paints it: the part of the band where
// the run trusts the model (its trust rule, alm/explore/trust.hpp) and the rest. Header-only and
// free of any window, so that it is tested as it is drawn.
#pragma once

#include <alm/explore/trust.hpp>

#include <cmath>
#include <vector>

namespace alm::viewer {

/// The trusted part of the band [lo, hi] with bound conf at each point: lo and hi where
/// `rule` passes conf, NaN (not drawn) elsewhere.
struct TrustedBand {
  std::vector<double> lo, hi;
};

inline TrustedBand trusted_band(const std::vector<double>& lo, const std::vector<double>& hi, const std::vector<double>& conf,
                                const explore::TrustRule& rule) {
  TrustedBand b{std::vector<double>(lo.size(), NAN), std::vector<double>(hi.size(), NAN)};
  for (std::size_t i = 0; i < lo.size() && i < conf.size(); ++i)
    if (rule.passes(conf[i])) b.lo[i] = lo[i], b.hi[i] = hi[i];
  return b;
}

}  // namespace alm::viewer
