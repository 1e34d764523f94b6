#include <alm/lwpr.hpp>

#include <cmath>
#include <cstdio>

int main() {
  alm::lwpr::Params p(1, 1);
  p.set("init_D", "50");
  alm::lwpr::Model m(p);
  for (int i = 0; i < 20000; ++i) {
    const double x = -1.0 + 2.0 * ((i * 7919) % 1000) / 1000.0;
    m.update(Eigen::VectorXd::Constant(1, x), Eigen::VectorXd::Constant(1, std::sin(3 * x)));
  }
  const auto pr = m.predict(Eigen::VectorXd::Constant(1, 0.3));
  std::printf("y(0.3) = %.4f (true %.4f), conf %.4f, %d fields\n", pr.y[0], std::sin(0.9), pr.conf[0], m.num_fields(0));
  return std::abs(pr.y[0] - std::sin(0.9)) < 0.1 ? 0 : 1;
}
