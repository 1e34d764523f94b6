// libFuzzer target: the SSGP model format (alm::ssgp::Model::from_text). A model that loads must
// then predict and learn without a memory error, its standard deviations never NaN.
#include <alm/ssgp.hpp>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    alm::ssgp::Model m = alm::ssgp::Model::from_text(text, "fuzz");
    if (m.n_in() > 64 || m.n_out() > 64 || m.params().features > 512) return 0;  // valid, and too big to exercise quickly
    const auto N = static_cast<std::size_t>(m.n_in()), M = static_cast<std::size_t>(m.n_out());
    std::vector<double> x(N, 0.1), y(M), s(M);
    m.predict(x, y, s);
    for (double v : s)
      if (std::isnan(v)) std::abort();
    m.update(Eigen::VectorXd::Constant(static_cast<Eigen::Index>(N), 0.2), Eigen::VectorXd::Constant(static_cast<Eigen::Index>(M), 0.5));
    m.predict(x, y, s);
    for (double v : s)
      if (std::isnan(v)) std::abort();
  } catch (const alm::ssgp::Error&) {  // refused with a message: fine
  }
  return 0;
}
