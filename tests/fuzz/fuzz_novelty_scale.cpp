// libFuzzer target: the novelty scale's file (alm::learn::NoveltyScaled::from_text), read beside
// a small LWPR model (2 -> 2) whose file is empty bytes (size 0, FNV-1a cbf29ce484222325). A scale
// that loads must then predict and learn without a memory error, its bounds never NaN.
#include <alm/learn/lwpr_learner.hpp>
#include <alm/learn/novelty_scale.hpp>

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    auto m = alm::learn::NoveltyScaled::from_text(std::make_unique<alm::learn::LwprLearner>(alm::lwpr::Params(2, 2)), text, "fuzz", "");
    std::vector<double> x{0.1, 0.2}, y(2), c(2);
    for (int k = 0; k < 3; ++k) {
      m->update(Eigen::Vector2d(0.1 * k, 0.2), Eigen::Vector2d(0.5, -0.5));
      m->predict(x, y, c);
      for (double v : c)
        if (std::isnan(v)) std::abort();
    }
    const auto copy = m->clone();
    for (int d = 0; d < 2; ++d)
      for (double u : {0.0, 1e-5, 0.5, 1.0})
        if (!(m->nu(d, u) >= 1.0)) std::abort();
  } catch (const std::runtime_error&) {  // refused with a message naming the line: fine
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
