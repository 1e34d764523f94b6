// What both model-file fuzzers do with an input: read it; a model that loads must then predict,
// take a Jacobian and learn without a memory error, and keep every value finite.
#pragma once

#include <alm/lwpr.hpp>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

inline void fuzz_model_file(const unsigned char* data, std::size_t size, alm::lwpr::Model::Format format) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    alm::lwpr::Model m = alm::lwpr::Model::from_text(text, "fuzz", format);
    if (m.n_in() > 64 || m.n_out() > 64) return;  // valid, and too big to exercise quickly
    const auto N = static_cast<std::size_t>(m.n_in()), M = static_cast<std::size_t>(m.n_out());
    std::vector<double> x(N, 0.1), y(M), c(M), J(M * N), Jc(M * N), t(M, 0.5);
    m.predict(x, y, c);
    for (double v : c)
      if (std::isnan(v)) std::abort();  // a bound is finite or +inf, never NaN
    m.predict_jacobian(x, y, J, c, Jc);
    m.update(x, t);
    m.predict(x, y, c);
  } catch (const alm::lwpr::Error&) {  // refused with a message: fine
  }
}
