// The calibrated bound (docs/confidence.md): against its definition computed independently from
// the statistics in the model's ALM file; young fields are wide where the reference's bound is
// zero; the online scale keeps 68 % of the learner's own residuals within one sigma; and noisy
// held-out targets of streams it was not tuned on are covered at 1 and 2 sigma.
#include <alm/io/atomic_file.hpp>
#include <alm/lwpr.hpp>
#include <alm/lwpr_streams.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using alm::lwpr::ConfidenceModel;
using alm::lwpr::Model;
using alm::lwpr::Params;
namespace streams = alm::lwpr::streams;

// The ALM file as key -> numbers, per model, output and field (matrices row by row).
using Entries = std::map<std::string, std::vector<double>>;
struct FileField {
  int R = 0;
  Entries e;
};
struct FileModel {
  Entries top;
  std::vector<double> kappa;
  std::vector<std::vector<FileField>> outputs;
};

FileModel parse_alm(const std::string& text) {
  FileModel m;
  std::istringstream in(text);
  Entries* into = &m.top;
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    std::vector<double> v;
    for (std::string tok; ls >> tok;) {
      try {
        v.push_back(std::stod(tok));
      } catch (...) {
      }
    }
    if (key == "output") {
      m.outputs.emplace_back();
      into = &m.top;
    } else if (key == "field") {
      m.outputs.back().push_back({static_cast<int>(v.at(0)), {}});
      into = &m.outputs.back().back().e;
    } else if (key == "kappa") {
      m.kappa.push_back(v.at(0));
    } else if (!m.outputs.empty() && m.outputs.back().empty() && key != "n_pruned") {
      m.top[key] = v;
    } else {
      (*into)[key] = v;
    }
  }
  return m;
}

// docs/confidence.md, eq. (C1)-(C4), from the file's numbers only.
void calibrated_predict(const FileModel& m, const std::vector<double>& x, std::vector<double>& y, std::vector<double>& conf) {
  const int N = static_cast<int>(m.top.at("norm_in").size());
  const int M = static_cast<int>(m.outputs.size());
  y.assign(static_cast<std::size_t>(M), 0.0);
  conf.assign(static_cast<std::size_t>(M), INFINITY);
  std::vector<double> xn(static_cast<std::size_t>(N));
  for (int i = 0; i < N; ++i) xn[static_cast<std::size_t>(i)] = x[static_cast<std::size_t>(i)] / m.top.at("norm_in")[static_cast<std::size_t>(i)];
  for (int d = 0; d < M; ++d) {
    const double no = m.top.at("norm_out")[static_cast<std::size_t>(d)];
    const double s0 = m.top.at("var_y")[static_cast<std::size_t>(d)] / (no * no);
    std::vector<double> ws, ys, vs;
    for (const auto& f : m.outputs[static_cast<std::size_t>(d)]) {
      const auto& D = f.e.at("D");
      const auto& c = f.e.at("c");
      double q = 0;
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j)
          q += (xn[static_cast<std::size_t>(i)] - c[static_cast<std::size_t>(i)]) * D[static_cast<std::size_t>(i * N + j)] *
               (xn[static_cast<std::size_t>(j)] - c[static_cast<std::size_t>(j)]);
      const double w = std::exp(-0.5 * q);
      if (!(w > 0.001) || f.e.at("trustworthy")[0] == 0) continue;
      int R = f.R;
      if (R > 1 && f.e.at("n_data")[static_cast<std::size_t>(R - 1)] <= 2.0 * N) --R;
      std::vector<double> xu(static_cast<std::size_t>(N));
      for (int i = 0; i < N; ++i) xu[static_cast<std::size_t>(i)] = xn[static_cast<std::size_t>(i)] - f.e.at("mean_x")[static_cast<std::size_t>(i)];
      double yk = f.e.at("beta0")[0], sS2 = 0;
      const auto& U = f.e.at("U");
      const auto& P = f.e.at("P");
      for (int r = 0; r < R; ++r) {
        double s = 0;
        for (int i = 0; i < N; ++i) s += U[static_cast<std::size_t>(i * f.R + r)] * xu[static_cast<std::size_t>(i)];
        for (int i = 0; i < N; ++i) xu[static_cast<std::size_t>(i)] -= P[static_cast<std::size_t>(i * f.R + r)] * s;
        yk += f.e.at("beta")[static_cast<std::size_t>(r)] * s;
        sS2 += s * s / f.e.at("SSs2")[static_cast<std::size_t>(r)];
      }
      // (C2) s_k^2 = (p s0^2 + E) / (p + W); (C3) t for nu = p + W degrees of freedom
      const double p = f.e.at("prior_w")[0], W = f.e.at("err_w")[0], E = f.e.at("err_s2")[0];
      const double nu = p + W;
      const double t = 1 + 1 / (2 * nu) + 1 / (4 * nu * nu) + 1 / (16 * nu * nu * nu);
      ws.push_back(w);
      ys.push_back(yk);
      vs.push_back(t * t * (p * s0 + E) / nu * (1 + w * sS2));
    }
    if (ws.empty()) continue;
    double S = 0, swy = 0;
    for (std::size_t k = 0; k < ws.size(); ++k) S += ws[k], swy += ws[k] * ys[k];
    const double mean = swy / S;
    double num = 0;
    for (std::size_t k = 0; k < ws.size(); ++k) num += ws[k] * ((ys[k] - mean) * (ys[k] - mean) + vs[k]);
    // (C4) sigma^2 = kappa^2 num / (S min(S, 1))
    y[static_cast<std::size_t>(d)] = mean * no;
    conf[static_cast<std::size_t>(d)] = no * m.kappa[static_cast<std::size_t>(d)] * std::sqrt(num / (S * std::min(S, 1.0)));
  }
}

void check_against_definition(const Model& model, std::uint64_t seed) {
  const std::string path = (std::filesystem::temp_directory_path() / ("cal_check.alm." + std::to_string(::getpid()))).string();
  model.save(path);
  const FileModel f = parse_alm(alm::io::read_file(path));
  std::filesystem::remove(path);
  ASSERT_EQ(static_cast<int>(f.outputs.size()), model.n_out());
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  int finite = 0, wide = 0;
  for (int t = 0; t < 300; ++t) {
    std::vector<double> x(static_cast<std::size_t>(model.n_in()));
    for (auto& v : x) v = u(g);
    std::vector<double> y, c;
    calibrated_predict(f, x, y, c);
    const auto p = model.predict(Eigen::Map<Eigen::VectorXd>(x.data(), model.n_in()));
    for (int d = 0; d < model.n_out(); ++d) {
      const auto k = static_cast<std::size_t>(d);
      EXPECT_NEAR(p.y[d], y[k], 1e-9 * (1 + std::abs(y[k])));
      if (std::isinf(c[k])) {
        EXPECT_TRUE(std::isinf(p.conf[d]));
        continue;
      }
      ++finite;
      EXPECT_NEAR(p.conf[d], c[k], 1e-8 * c[k]) << "query " << t << " output " << d;
    }
  }
  EXPECT_GT(finite, 100);
  (void)wide;
}

TEST(LwprCalibration, MatchesItsDefinitionFromTheFileStatistics) {
  Params p(2, 1);
  p.set("init_D", "50");
  p.set("init_alpha", "250");
  p.set("w_gen", "0.2");
  Model m(p);
  for (const auto& r : streams::make("cross", 8000, 21).rows)
    m.update(std::span<const double>(r.data(), 2), std::span<const double>(r.data() + 2, 1));
  check_against_definition(m, 1);

  Params q(6, 2);
  q.set("init_D", "1");
  q.set("norm_in", "1,1,2,2,8,8");
  q.set("norm_out", "3,2");
  q.diag_only = false;
  Model m2(q);
  for (const auto& r : streams::make("joints-2", 6000, 5).rows)
    m2.update(std::span<const double>(r.data(), 6), std::span<const double>(r.data() + 6, 2));
  check_against_definition(m2, 2);
}

// A field that has just become trustworthy has no leave-one-out statistics yet (they start
// after about 1/(1 - lambda) / 10 samples): the reference's bound there is exactly 0. The
// calibrated bound is as wide as the prior says, the spread of the outputs seen so far.
TEST(LwprCalibration, YoungFieldsAreWideWhereTheReferenceSaysZero) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Params p(1, 1);
    p.set("init_D", "10");
    Model m(p);
    std::mt19937_64 g(seed);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    double sum = 0, sum2 = 0;
    int count = 0;
    for (; count < 30; ++count) {  // a few samples around 0: one field, trustworthy after 2
      const double x = u(g), y = 5 * std::sin(40 * x) + u(g);
      m.update(Eigen::VectorXd::Constant(1, x), Eigen::VectorXd::Constant(1, y));
      sum += y, sum2 += y * y;
    }
    ASSERT_EQ(m.num_fields(0), 1);
    ASSERT_TRUE(m.field(0, 0).trustworthy);
    const double sd = std::sqrt(sum2 / count - (sum / count) * (sum / count));
    Params ref = m.params();
    ref.confidence_model = ConfidenceModel::reference;
    Model r = m;
    r.set_params(ref);
    EXPECT_EQ(r.predict(Eigen::VectorXd::Constant(1, 0.0)).conf[0], 0.0) << "seed " << seed;
    const double c = m.predict(Eigen::VectorXd::Constant(1, 0.0)).conf[0];
    EXPECT_GT(c, 0.1 * sd) << "seed " << seed;
    // Where the model errs (it has seen 30 samples of a fast sine), the error lies within 2 sigma.
    int within = 0;
    for (int i = 0; i < 100; ++i) {
      const double x = -0.05 + 0.001 * i, truth = 5 * std::sin(40 * x);
      const auto pr = m.predict(Eigen::VectorXd::Constant(1, x));
      within += std::abs(pr.y[0] - truth) <= 2 * pr.conf[0];
    }
    EXPECT_GE(within, 85) << "seed " << seed;
  }
}

// Adaptive conformal inference on ln kappa: in the long run 68.27 % of the residuals the learner
// sees (its prediction before each sample) lie within the bound it gave before that sample.
TEST(LwprCalibration, OnlineScaleCoversTheLearnersOwnResiduals) {
  for (const char* name : {"cross", "joints-2"}) {
    const auto s = streams::make(name, 20000, 6);
    Params p(s.n_in, s.n_out);
    if (std::string(name) == "cross") {
      p.set("init_D", "50");
      p.set("init_alpha", "250");
      p.set("w_gen", "0.2");
    } else {
      p.set("init_D", "0.5");
      p.set("norm_in", "1,1,3,3,10,10");
    }
    Model m(p);
    long finite = 0, within = 0;
    for (const auto& r : s.rows) {
      const Eigen::Map<const Eigen::VectorXd> x(r.data(), s.n_in), y(r.data() + s.n_in, s.n_out);
      const auto before = m.predict(x);
      m.update(x, y);
      for (int d = 0; d < s.n_out; ++d) {
        if (!std::isfinite(before.conf[d])) continue;
        ++finite;
        within += std::abs(y[d] - before.y[d]) <= before.conf[d];
      }
    }
    ASSERT_GT(finite, 10000) << name;
    EXPECT_NEAR(static_cast<double>(within) / static_cast<double>(finite), 0.6827, 0.02) << name;
  }
}

// Held-out noisy targets of streams and seeds the defaults were not tuned on (they were chosen on
// cross and joints-2 with stream seed 1): 1 sigma covers 55-85 %, 2 sigma at least 88 %.
TEST(LwprCalibration, CoversNoisyHeldOutTargets) {
  struct Case {
    const char* name;
    std::uint64_t seed;
  };
  for (const Case c : {Case{"cross", 2}, Case{"cross", 3}, Case{"joints-2", 2}, Case{"joints-3", 4}}) {
    const auto train = streams::make(c.name, 20000, c.seed);
    const auto held = streams::make(c.name, 20000, c.seed, streams::Part::held_out);
    Params p(train.n_in, train.n_out);
    if (std::string(c.name) == "cross") {
      p.set("init_D", "50");
      p.set("init_alpha", "250");
      p.set("w_gen", "0.2");
    } else {
      const int J = train.n_out;
      std::string norm;
      for (double v : {1.0, 3.0, 10.0})
        for (int j = 0; j < J; ++j) norm += (norm.empty() ? "" : ",") + std::to_string(v);
      p.set("init_D", "0.5");
      p.set("norm_in", norm);
    }
    Model m(p);
    for (const auto& r : train.rows)
      m.update(std::span<const double>(r.data(), static_cast<std::size_t>(train.n_in)),
               std::span<const double>(r.data() + train.n_in, static_cast<std::size_t>(train.n_out)));
    for (int d = 0; d < train.n_out; ++d) {
      long finite = 0, w1 = 0, w2 = 0;
      for (const auto& r : held.rows) {
        const auto pr = m.predict(Eigen::Map<const Eigen::VectorXd>(r.data(), train.n_in));
        if (!std::isfinite(pr.conf[d])) continue;
        const double e = std::abs(pr.y[d] - r[static_cast<std::size_t>(train.n_in + d)]);
        ++finite;
        w1 += e <= pr.conf[d];
        w2 += e <= 2 * pr.conf[d];
      }
      ASSERT_GT(finite, 1500) << c.name << " seed " << c.seed << " output " << d;
      const double c1 = static_cast<double>(w1) / static_cast<double>(finite), c2 = static_cast<double>(w2) / static_cast<double>(finite);
      EXPECT_GE(c1, 0.55) << c.name << " seed " << c.seed << " output " << d;
      EXPECT_LE(c1, 0.85) << c.name << " seed " << c.seed << " output " << d;
      EXPECT_GE(c2, 0.88) << c.name << " seed " << c.seed << " output " << d;
    }
  }
}

}  // namespace
