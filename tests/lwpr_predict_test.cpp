// predict: allocation-free, safe from several threads at once, cutoff and max_w semantics.
// GCC 12 reports a false -Wuse-after-free inside Eigen's aligned_free once malloc is interposed.
#pragma GCC diagnostic ignored "-Wuse-after-free"

#include <alm/lwpr.hpp>
#include <alm/lwpr_streams.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <thread>

namespace {
std::atomic<long> g_allocations{0};
}

// Count every heap allocation of this program (operator new and Eigen both end in malloc).
// Sanitizers interpose malloc themselves, so there the count is not available.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kCountsAllocations = false;
#else
constexpr bool kCountsAllocations = true;
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t n) {
  ++g_allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t m) {
  ++g_allocations;
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, std::size_t n) {
  ++g_allocations;
  return __libc_realloc(p, n);
}
#endif

namespace {

using alm::lwpr::Model;
using alm::lwpr::Params;
namespace streams = alm::lwpr::streams;

Model trained(const std::string& name, int rows) {
  const auto s = streams::make(name, rows, 4);
  Params p(s.n_in, s.n_out);
  p.set("init_D", name == "cross" ? "50" : "1");
  Model m(p);
  for (const auto& r : s.rows) {
    m.update(std::span<const double>(r.data(), static_cast<std::size_t>(s.n_in)),
             std::span<const double>(r.data() + s.n_in, static_cast<std::size_t>(s.n_out)));
  }
  return m;
}

TEST(LwprPredict, DoesNotAllocate) {
  if (!kCountsAllocations) GTEST_SKIP() << "allocation counting is unavailable under sanitizers";
  {  // the counter itself must see allocations, or this test proves nothing
    const long before = g_allocations.load();
    auto* p = new std::vector<double>(100);
    delete p;
    ASSERT_GT(g_allocations.load(), before);
  }
  for (const char* name : {"cross", "joints-7"}) {
    const Model m = trained(name, 3000);
    const int N = m.n_in(), M = m.n_out();
    std::vector<double> x(static_cast<std::size_t>(N), 0.1), y(static_cast<std::size_t>(M)), conf(y.size()), w(y.size()),
        J(static_cast<std::size_t>(N * M)), Jc(J.size());
    const long before = g_allocations.load();
    for (int t = 0; t < 100; ++t) {
      x[0] = -1 + 0.02 * t;
      m.predict(x, y, conf, w);
      m.predict(x, y);
      m.predict_jacobian(x, y, J, conf, Jc);
    }
    EXPECT_EQ(g_allocations.load(), before) << name;
  }
}

TEST(LwprPredict, ConcurrentCallsAgreeWithSequentialOnes) {
  const Model m = trained("joints-2", 4000);
  const auto queries = streams::make("joints-2", 4000, 4, true).rows;
  std::vector<double> expected;
  for (const auto& q : queries) {
    std::vector<double> y(2), c(2);
    m.predict(std::span<const double>(q.data(), 6), y, c);
    expected.insert(expected.end(), {y[0], y[1], c[0], c[1]});
  }
  std::atomic<int> mismatches{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 5; ++rep)
        for (std::size_t i = static_cast<std::size_t>(t); i < queries.size(); i += 1) {
          std::vector<double> y(2), c(2);
          m.predict(std::span<const double>(queries[i].data(), 6), y, c);
          if (y[0] != expected[4 * i] || y[1] != expected[4 * i + 1] || c[0] != expected[4 * i + 2] || c[1] != expected[4 * i + 3]) ++mismatches;
        }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(mismatches.load(), 0);
}

TEST(LwprPredict, CutoffDropsWeakFieldsAndMaxWReportsTheStrongest) {
  const Model m = trained("cross", 5000);
  const std::vector<double> x = {0.3, -0.2};
  std::vector<double> y0(1), c0(1), w0(1), y1(1), c1(1), w1(1);
  m.predict(x, y0, c0, w0, 0.0);
  m.predict(x, y1, c1, w1, 0.999999);  // no field is that active: no prediction
  EXPECT_EQ(w0[0], w1[0]);
  EXPECT_GT(w0[0], 0.1);
  EXPECT_LE(w0[0], 1.0);
  EXPECT_TRUE(std::isfinite(c0[0]));
  EXPECT_TRUE(std::isinf(c1[0]));
  EXPECT_EQ(y1[0], 0.0);
  // the activation is the kernel of the nearest field
  double best = 0;
  for (int k = 0; k < m.num_fields(0); ++k) {
    const auto f = m.field(0, k);
    const Eigen::Vector2d d(x[0] - f.centre[0], x[1] - f.centre[1]);
    best = std::max(best, std::exp(-0.5 * d.dot(f.metric * d)));
  }
  EXPECT_NEAR(w0[0], best, 1e-12);
}

// A copy for prediction predicts as the model does, bit for bit (values, bound, max_w, Jacobians,
// novelty, activations, the fields), with or without the extrapolation term, refreshed into the
// same object as the model grows; it refuses to learn or be written, by name.
TEST(LwprPredict, ACopyForPredictionPredictsAsTheModelAndRefusesToLearn) {
  const auto s = streams::make("joints-2", 6000, 4);
  Params p(s.n_in, s.n_out);
  p.set("init_D", "1");
  Model m(p), copy(p);
  const auto test = streams::make("joints-2", 400, 9, true);
  std::size_t row = 0;
  for (int round = 0; round < 3; ++round) {
    for (int k = 0; k < 2000; ++k, ++row) {
      const auto& r = s.rows[row];
      m.update(std::span<const double>(r.data(), 6), std::span<const double>(r.data() + 6, 2));
    }
    Params q = m.params();
    q.conf_extrapolation = round == 2 ? 4.0 : 0.0;
    m.set_params(q);
    m.copy_for_prediction(copy);
    EXPECT_TRUE(copy.predicts_only());
    EXPECT_FALSE(m.predicts_only());
    ASSERT_EQ(copy.num_fields(), m.num_fields());
    EXPECT_EQ(copy.n_data(), m.n_data());
    EXPECT_EQ(copy.diagnostics().conf_scale, m.diagnostics().conf_scale);
    for (int k = 0; k < m.num_fields(0); ++k) {
      EXPECT_EQ(copy.field(0, k).metric, m.field(0, k).metric);
      EXPECT_EQ(copy.field(0, k).centre, m.field(0, k).centre);
    }
    for (std::size_t t = 0; t < test.rows.size(); t += 7) {
      const std::span<const double> x(test.rows[t].data(), 6);
      std::vector<double> y(2), c(2), w(2), y2(2), c2(2), w2(2), J(12), Jc(12), J2(12), Jc2(12), u(2), u2(2);
      m.predict(x, y, c, w);
      copy.predict(x, y2, c2, w2);
      EXPECT_EQ(y, y2);
      EXPECT_EQ(c, c2);
      EXPECT_EQ(w, w2);
      m.predict_jacobian(x, y, J, c, Jc);
      copy.predict_jacobian(x, y2, J2, c2, Jc2);
      EXPECT_EQ(J, J2);
      EXPECT_EQ(Jc, Jc2);
      m.novelty(x, u);
      copy.novelty(x, u2);
      EXPECT_EQ(u, u2);
      std::vector<Model::Activation> a, a2;
      m.activations(x, 1, a);
      copy.activations(x, 1, a2);
      ASSERT_EQ(a.size(), a2.size());
      for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].w, a2[i].w);
    }
  }
  const std::vector<double> x(6, 0.1), y(2, 0.0);
  auto says = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const alm::lwpr::Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(says([&] { copy.update(x, y); }).find("prediction only"), std::string::npos);
  EXPECT_NE(says([&] { (void)copy.to_text(); }).find("prediction only"), std::string::npos);
  EXPECT_NE(says([&] { copy.save_xml("/nonexistent/never-written.xml"); }).find("prediction only"), std::string::npos);
  copy = m;  // a whole copy assigned over it learns again
  EXPECT_FALSE(copy.predicts_only());
  copy.update(x, y);
  EXPECT_EQ(copy.n_data(), m.n_data() + 1);
}

}  // namespace
