// The confidence bound (thesis eq. 4.4) against an independent computation from the fields'
// own statistics, read back from the model's XML file with a separate parser; and its
// behaviour: it shrinks where data accumulate and is infinite where no trusted field is active.
#include <alm/lwpr.hpp>
#include <alm/lwpr_streams.hpp>

#include <gtest/gtest.h>
#include <pugixml.hpp>

#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

namespace {

using alm::lwpr::Model;
using alm::lwpr::Params;
namespace streams = alm::lwpr::streams;

std::vector<double> numbers(const pugi::xml_node& n) {
  std::istringstream in(n.child_value());
  std::vector<double> v;
  double d;
  while (in >> d) v.push_back(d);
  return v;
}

// A receptive field as the XML file describes it; matrices column-major (file is row by row).
struct RefField {
  int R = 0;
  bool trusted = false;
  std::vector<double> D, c, mean_x, beta, U, P, SSs2, sum_e_cv2, sum_w, n_data;
  double beta0 = 0, SSp = 0;
};

struct RefModel {
  int N = 0, M = 0;
  std::vector<double> norm_in, norm_out;
  std::vector<std::vector<RefField>> outputs;
};

pugi::xml_node named(const pugi::xml_node& parent, const char* name) {
  for (auto c : parent.children())
    if (std::string(c.attribute("name").value()) == name) return c;
  ADD_FAILURE() << "missing " << name;
  return {};
}

std::vector<double> column_major(const pugi::xml_node& n) {
  const int rows = n.attribute("rows").as_int(), cols = n.attribute("columns").as_int();
  const auto v = numbers(n);
  std::vector<double> out(v.size());
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) out[static_cast<std::size_t>(i + j * rows)] = v[static_cast<std::size_t>(i * cols + j)];
  return out;
}

RefModel read_reference(const std::string& path) {
  pugi::xml_document doc;
  EXPECT_TRUE(doc.load_file(path.c_str()));
  auto root = doc.child("LWPR");
  RefModel m;
  m.N = root.attribute("nIn").as_int();
  m.M = root.attribute("nOut").as_int();
  m.norm_in = numbers(named(root, "norm_in"));
  m.norm_out = numbers(named(root, "norm_out"));
  m.outputs.resize(static_cast<std::size_t>(m.M));
  for (auto sub : root.children("SubModel")) {
    auto& fields = m.outputs[static_cast<std::size_t>(sub.attribute("out_dim").as_int())];
    for (auto rf : sub.children("ReceptiveField")) {
      RefField f;
      f.R = rf.attribute("nReg").as_int();
      f.trusted = numbers(named(rf, "trustworthy"))[0] != 0;
      f.D = column_major(named(rf, "D"));
      f.U = column_major(named(rf, "U"));
      f.P = column_major(named(rf, "P"));
      f.c = numbers(named(rf, "c"));
      f.mean_x = numbers(named(rf, "mean_x"));
      f.beta = numbers(named(rf, "beta"));
      f.SSs2 = numbers(named(rf, "SSs2"));
      f.sum_e_cv2 = numbers(named(rf, "sum_e_cv2"));
      f.sum_w = numbers(named(rf, "sum_w"));
      f.n_data = numbers(named(rf, "n_data"));
      f.beta0 = numbers(named(rf, "beta0"))[0];
      f.SSp = numbers(named(rf, "SSp"))[0];
      fields.push_back(f);
    }
  }
  return m;
}

// Eq. 2.2 and 4.4 computed directly: the PLS recursion x_{r+1} = x_r - p_r s_r for every
// trusted, active field, then a two-pass weighted mean and spread.
void reference_predict(const RefModel& m, const std::vector<double>& x, double cutoff, std::vector<double>& y, std::vector<double>& conf) {
  const int N = m.N;
  std::vector<double> xn(static_cast<std::size_t>(N));
  for (int i = 0; i < N; ++i) xn[static_cast<std::size_t>(i)] = x[static_cast<std::size_t>(i)] / m.norm_in[static_cast<std::size_t>(i)];
  y.assign(static_cast<std::size_t>(m.M), 0.0);
  conf.assign(static_cast<std::size_t>(m.M), INFINITY);
  for (int d = 0; d < m.M; ++d) {
    std::vector<double> ws, ys, vars;
    for (const auto& f : m.outputs[static_cast<std::size_t>(d)]) {
      double q = 0;
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j)
          q += (xn[static_cast<std::size_t>(i)] - f.c[static_cast<std::size_t>(i)]) * f.D[static_cast<std::size_t>(i + j * N)] *
               (xn[static_cast<std::size_t>(j)] - f.c[static_cast<std::size_t>(j)]);
      const double w = std::exp(-0.5 * q);
      if (!(w > cutoff) || !f.trusted) continue;
      int R = f.R;
      if (f.n_data[static_cast<std::size_t>(R - 1)] <= 2.0 * N) --R;
      std::vector<double> xu(static_cast<std::size_t>(N));
      for (int i = 0; i < N; ++i) xu[static_cast<std::size_t>(i)] = xn[static_cast<std::size_t>(i)] - f.mean_x[static_cast<std::size_t>(i)];
      double yk = f.beta0, sS2 = 0;
      for (int r = 0; r < R; ++r) {
        double s = 0;
        for (int i = 0; i < N; ++i) s += f.U[static_cast<std::size_t>(i + r * N)] * xu[static_cast<std::size_t>(i)];
        for (int i = 0; i < N; ++i) xu[static_cast<std::size_t>(i)] -= f.P[static_cast<std::size_t>(i + r * N)] * s;
        yk += f.beta[static_cast<std::size_t>(r)] * s;
        sS2 += s * s / f.SSs2[static_cast<std::size_t>(r)];
      }
      const auto last = static_cast<std::size_t>(R - 1);
      ws.push_back(w);
      ys.push_back(yk);
      vars.push_back(f.sum_e_cv2[last] / (f.sum_w[last] - f.SSp) * (1 + w * sS2));
    }
    if (ws.empty()) continue;
    double sw = 0, swy = 0;
    for (std::size_t k = 0; k < ws.size(); ++k) sw += ws[k], swy += ws[k] * ys[k];
    const double mean = swy / sw;
    double spread = 0, swv = 0;
    for (std::size_t k = 0; k < ws.size(); ++k) {
      spread += ws[k] * (mean - ys[k]) * (mean - ys[k]);
      swv += ws[k] * vars[k];
    }
    const double no = m.norm_out[static_cast<std::size_t>(d)];
    y[static_cast<std::size_t>(d)] = mean * no;
    conf[static_cast<std::size_t>(d)] = no * std::sqrt(spread / (sw * sw) + swv / (sw * sw));
  }
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "." + std::to_string(::getpid()))).string();
}

void check_against_reference(const Model& model, int n_in, std::uint64_t seed) {
  const std::string path = temp_path("conf_check.xml");
  model.save_xml(path);
  const RefModel ref = read_reference(path);
  std::filesystem::remove(path);
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  int finite = 0;
  for (int t = 0; t < 300; ++t) {
    std::vector<double> x(static_cast<std::size_t>(n_in));
    for (auto& v : x) v = u(g);
    std::vector<double> y_ref, c_ref;
    reference_predict(ref, x, 0.001, y_ref, c_ref);
    const auto p = model.predict(Eigen::Map<Eigen::VectorXd>(x.data(), n_in), 0.001);
    for (int d = 0; d < model.n_out(); ++d) {
      const auto k = static_cast<std::size_t>(d);
      EXPECT_NEAR(p.y[d], y_ref[k], 1e-9 * (1 + std::abs(y_ref[k])));
      if (std::isinf(c_ref[k])) {
        EXPECT_TRUE(std::isinf(p.conf[d]));
      } else {
        ++finite;
        EXPECT_NEAR(p.conf[d], c_ref[k], 1e-8 * c_ref[k]) << "query " << t << " output " << d;
      }
    }
  }
  EXPECT_GT(finite, 100);
}

TEST(LwprConfidence, MatchesEq44FromTheFieldsStatistics) {
  Params p(2, 1);
  p.confidence_model = alm::lwpr::ConfidenceModel::reference;
  p.set("init_D", "50");
  p.set("init_alpha", "250");
  p.set("w_gen", "0.2");
  Model m(p);
  for (const auto& r : streams::make("cross", 8000, 21).rows) {
    m.update(std::span<const double>(r.data(), 2), std::span<const double>(r.data() + 2, 1));
  }
  check_against_reference(m, 2, 1);
}

TEST(LwprConfidence, MatchesEq44WithSeveralOutputsAndNormalisation) {
  Params p(6, 2);
  p.set("init_D", "1");
  p.set("norm_in", "1,1,2,2,8,8");
  p.set("norm_out", "3,2");
  p.diag_only = false;
  p.confidence_model = alm::lwpr::ConfidenceModel::reference;
  Model m(p);
  for (const auto& r : streams::make("joints-2", 6000, 5).rows) {
    m.update(std::span<const double>(r.data(), 6), std::span<const double>(r.data() + 6, 2));
  }
  check_against_reference(m, 6, 2);
}

// 1-D: data first only on A = [-1, 0], then also on B = [0, 1]. The bound at a point of B is
// wide while B is only reached by extrapolation from A's fields, and narrows once data arrive in
// B; far from all data no trusted field is active and the bound is infinite.
TEST(LwprConfidence, ShrinksWhereDataAccumulateAndIsInfiniteFarAway) {
  for (std::uint64_t seed : {3u, 4u, 5u}) {
    Params p(1, 1);
    p.set("init_D", "10");
    Model m(p);
    EXPECT_TRUE(std::isinf(m.predict(Eigen::VectorXd::Constant(1, 0.0)).conf[0]));  // nothing learned

    std::mt19937_64 g(seed);
    std::uniform_real_distribution<double> A(-1, 0), B(0, 1), noise(-0.1, 0.1);
    auto feed = [&](std::uniform_real_distribution<double>& region, int count) {
      for (int i = 0; i < count; ++i) {
        const double x = region(g);
        m.update(Eigen::VectorXd::Constant(1, x), Eigen::VectorXd::Constant(1, std::sin(2 * x) + noise(g)));
      }
    };
    auto conf = [&](double x) { return m.predict(Eigen::VectorXd::Constant(1, x)).conf[0]; };
    feed(A, 3000);
    const double in_A = conf(-0.5), B_before = conf(0.5);
    ASSERT_TRUE(std::isfinite(in_A)) << "seed " << seed;
    EXPECT_GT(B_before, 3 * in_A) << "seed " << seed;
    feed(B, 300);
    const double B_after = conf(0.5);
    EXPECT_LT(B_after, B_before / 3) << "seed " << seed;
    EXPECT_LT(B_after, 0.3) << "seed " << seed;  // a few times the noise level (std 0.058)

    const auto far = m.predict(Eigen::VectorXd::Constant(1, 50.0));
    EXPECT_TRUE(std::isinf(far.conf[0]));
    EXPECT_EQ(far.y[0], 0.0);
    EXPECT_LT(far.max_w[0], 1e-100);
  }
}

}  // namespace

// So many fields near every query (six outputs, each with over a hundred fields within the
// cutoff, more than the 512 a prediction lists for several outputs at once) that predict must
// also take an output on its own: still eq. 4.4 exactly.
TEST(LwprConfidence, MatchesEq44WhenManyFieldsOfSeveralOutputsAreNear) {
  Params p(1, 6);
  p.confidence_model = alm::lwpr::ConfidenceModel::reference;
  p.set("init_D", "50");
  p.set("w_gen", "0.999");
  Model m(p);
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(-1.3, 1.3);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int t = 0; t < 12000; ++t) {
    const double x = u(g);
    double y[6];
    for (int d = 0; d < 6; ++d) y[d] = std::sin((d + 1) * x) + noise(g);
    m.update(std::span<const double>(&x, 1), std::span<const double>(y, 6));
  }
  std::vector<Model::Activation> active;
  std::size_t near = 0;
  for (int d = 0; d < 6; ++d) {
    const double x = 0.1;
    m.activations(std::span<const double>(&x, 1), d, active);
    near += active.size();
  }
  ASSERT_GT(near, 600u);
  check_against_reference(m, 1, 4);
}
