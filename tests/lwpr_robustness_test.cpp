// Numerical safety: no sequence of finite samples leaves a value that is not
// finite in a model; every model ALM writes loads again; what the guard refused is counted.
#include <alm/io/atomic_file.hpp>
#include <alm/lwpr.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using alm::lwpr::Model;
using alm::lwpr::Params;
namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("alm_robust_" + std::to_string(::getpid()))) { fs::create_directories(path_); }
  ~TempDir() { fs::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

// Every number token of a model file, and whether one of them is not finite.
bool holds_non_finite(const std::string& text) {
  std::istringstream in(text);
  for (std::string tok; in >> tok;) {
    for (auto& c : tok) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (tok.find("nan") != std::string::npos || tok.find("inf") != std::string::npos) return true;
  }
  return false;
}

// A model that was saved must load again (both formats), hold only finite values, and predict
// finite values with bounds that are finite or +inf, never NaN.
void expect_sound(const Model& m, const std::string& what) {
  TempDir dir;
  m.save(dir.file("m.alm"));
  m.save_xml(dir.file("m.xml"));
  EXPECT_FALSE(holds_non_finite(alm::io::read_file(dir.file("m.alm")))) << what;
  EXPECT_FALSE(holds_non_finite(alm::io::read_file(dir.file("m.xml")))) << what;
  EXPECT_NO_THROW(Model::load(dir.file("m.alm"))) << what;
  EXPECT_NO_THROW(Model::load_xml(dir.file("m.xml"))) << what;
  std::mt19937_64 g(1);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int t = 0; t < 50; ++t) {
    Eigen::VectorXd x(m.n_in());
    for (int i = 0; i < m.n_in(); ++i) x[i] = u(g);
    const auto p = m.predict(x);
    EXPECT_TRUE(p.y.allFinite()) << what;
    EXPECT_FALSE(p.conf.hasNaN()) << what;
  }
}

// The first 10,500 samples that configs/particle.toml learned with seed 3 before the update
// guard and the IDBD fix (6 significant digits): LWPR with init_D = 1, update_D and meta left a
// field whose D, M, alpha, h and b were NaN, and the saved model could not be loaded again.
// The reference library does the same on this stream. Here it trains to a sound model.
TEST(LwprRobustness, ReplaysTheStreamThatUsedToLeaveNaN) {
  std::ifstream in(std::string(ALM_TEST_EXTRACTED) + "/particle_seed3_stream.csv");
  ASSERT_TRUE(in) << "missing extracted test stream";
  std::vector<std::array<double, 4>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::array<double, 4> r{};
    std::stringstream ss(line);
    char comma;
    ss >> r[0] >> comma >> r[1] >> comma >> r[2] >> comma >> r[3];
    ASSERT_TRUE(ss) << line;
    rows.push_back(r);
  }
  ASSERT_EQ(rows.size(), 10500u);
  Params p(3, 1);
  p.set("init_D", "1");
  p.update_D = true;
  p.meta = true;
  Model m(p);
  for (const auto& r : rows) m.update(std::span<const double>(r.data(), 3), std::span<const double>(r.data() + 3, 1));
  expect_sound(m, "particle seed 3");
  // The cause (the IDBD trace's decay factor above 1) is fixed, so the guard has nothing to do.
  EXPECT_EQ(m.diagnostics().rejected_updates, 0);
  // and the model still learned the particle: thrust = xddot + f'(x) + 0.5 xdot
  double sq = 0, var = 0, mean = 0;
  for (const auto& r : rows) mean += r[3] / static_cast<double>(rows.size());
  for (const auto& r : rows) {
    const auto pr = m.predict(Eigen::Vector3d(r[0], r[1], r[2]));
    sq += (pr.y[0] - r[3]) * (pr.y[0] - r[3]);
    var += (r[3] - mean) * (r[3] - mean);
  }
  EXPECT_LT(sq / var, 0.2);
}

// Samples of every magnitude a double can hold: the guard refuses the updates whose arithmetic
// would overflow, counts them, and the model stays sound in every configuration.
TEST(LwprRobustness, ExtremeButFiniteSamplesNeverLeaveNonFiniteValues) {
  struct Case {
    bool diag, meta;
    alm::lwpr::Kernel kernel;
  };
  for (const Case c : {Case{true, false, alm::lwpr::Kernel::gaussian}, Case{false, true, alm::lwpr::Kernel::gaussian},
                       Case{true, true, alm::lwpr::Kernel::bisquare}}) {
    Params p(2, 2);
    p.set("init_D", "4");
    p.diag_only = c.diag;
    p.meta = c.meta;
    p.kernel = c.kernel;
    Model m(p);
    std::mt19937_64 g(7);
    std::uniform_real_distribution<double> u(-1, 1), exponent(100, 300);
    for (int i = 0; i < 4000; ++i) {
      Eigen::Vector2d x(u(g), u(g));
      Eigen::Vector2d y(std::sin(3 * x[0]) + x[1], x[0] * x[1]);
      if (i % 40 == 39) {  // now and then an input or a target near the limits of a double
        const double big = std::pow(10.0, exponent(g)) * (u(g) < 0 ? -1 : 1);
        if (i % 80 == 39)
          x[static_cast<Eigen::Index>(i % 3 == 0)] = big;
        else
          y[static_cast<Eigen::Index>(i % 2)] = big;
      }
      EXPECT_NO_THROW(m.update(x, y));
    }
    const std::string what = std::string(c.diag ? "diag" : "full") + (c.meta ? " meta" : "");
    expect_sound(m, what);
    EXPECT_GT(m.diagnostics().rejected_updates, 0) << what;
    EXPECT_TRUE(m.diagnostics().var_y.allFinite()) << what;
  }
}

// A sample whose normalised value overflows is not learned at all (the model keeps its state)
// and is counted; the next ordinary sample is learned as usual.
TEST(LwprRobustness, ASampleThatOverflowsTheNormalisationIsNotLearned) {
  Params p(2, 1);
  p.norm_in << 1e-30, 1.0;  // the smallest scale allowed
  Model m(p);
  Eigen::VectorXd y_pred = m.update(Eigen::Vector2d(1e300, 0.0), Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_EQ(y_pred[0], 0.0);
  EXPECT_EQ(m.n_data(), 0);
  EXPECT_EQ(m.num_fields(0), 0);
  EXPECT_EQ(m.diagnostics().rejected_updates, 1);
  m.update(Eigen::Vector2d(1e-31, 0.0), Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_EQ(m.n_data(), 1);
  EXPECT_EQ(m.num_fields(0), 1);
  expect_sound(m, "normalisation");
}

// Many short random streams at random scales and settings: every model is sound.
TEST(LwprRobustness, RandomStreamsOfEveryScaleGiveSoundModels) {
  std::mt19937_64 g(2024);
  std::uniform_real_distribution<double> u(-1, 1), scale(-200, 200);
  for (int run = 0; run < 60; ++run) {
    const int n = 1 + run % 3;
    Params p(n, 1);
    p.set("init_D", std::to_string(std::pow(10.0, u(g) * 2)));
    p.diag_only = run % 2 == 0;
    p.meta = run % 4 < 2;
    p.set("init_alpha", std::to_string(std::pow(10.0, 1 + 2 * u(g))));
    Model m(p);
    const double sx = std::pow(10.0, scale(g) / 4), sy = std::pow(10.0, scale(g));
    for (int i = 0; i < 400; ++i) {
      Eigen::VectorXd x(n);
      for (int k = 0; k < n; ++k) x[k] = sx * u(g);
      const double y = sy * (std::sin(5 * x[0] / sx) + 0.1 * u(g));
      m.update(x, Eigen::VectorXd::Constant(1, y));
    }
    expect_sound(m, "run " + std::to_string(run));
  }
}

}  // namespace
