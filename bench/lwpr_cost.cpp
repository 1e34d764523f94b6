// A fixed amount of work for counting instructions (bench/lwpr_instructions runs it under
// valgrind's callgrind, which counts the same on every run, unlike a clock on a shared machine):
//
//   lwpr_cost STREAM BOUND PREDICTIONS
//
// trains on the 20,000-sample stream (cross, joints-2, joints-7; the parameters of lwpr_bench),
// then makes PREDICTIONS predictions with the bound BOUND (calibrated, reference) on its test set.
#include <alm/lwpr.hpp>
#include <alm/lwpr_streams.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: lwpr_cost cross|joints-2|joints-7 calibrated|reference PREDICTIONS\n");
    return 2;
  }
  namespace st = alm::lwpr::streams;
  const std::string name = argv[1];
  try {
    const auto train = st::make(name, 20000, 1), test = st::make(name, 20000, 1, true);
    alm::lwpr::Params p(train.n_in, train.n_out);
    if (name == "cross") {
      p.set("init_D", "50");
      p.set("init_alpha", "250");
      p.set("w_gen", "0.2");
    } else {
      const int J = train.n_out;
      p.set("init_D", "0.5");
      for (int j = 0; j < J; ++j) p.norm_in[j] = 1, p.norm_in[J + j] = 3, p.norm_in[2 * J + j] = 10;
    }
    p.set("confidence_model", argv[2]);
    alm::lwpr::Model m(p);
    const auto n = static_cast<std::size_t>(train.n_in), M = static_cast<std::size_t>(train.n_out);
    for (const auto& r : train.rows) m.update(std::span<const double>(r.data(), n), std::span<const double>(r.data() + n, M));
    const long count = std::atol(argv[3]);
    std::vector<double> y(M), c(M);
    double sum = 0;
    for (long i = 0; i < count; ++i) {
      const auto& r = test.rows[static_cast<std::size_t>(i) % test.rows.size()];
      m.predict(std::span<const double>(r.data(), n), y, c);
      sum += c[0];
    }
    std::printf("%g\n", sum);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
