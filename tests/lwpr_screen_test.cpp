// The screening pass: skipping fields whose partial distance already rules
// them out must change nothing but the speed. Models trained with screening on and off are
// compared bit for bit: every update's prediction, then predictions, bounds and activations
// near the data, between data and far from it, and the saved files. Each case checks that
// screens were in fact chosen, so that it cannot pass by never screening.
#include "geometry.hpp"  // the test hooks (lwpr/src)

#include <alm/lwpr.hpp>
#include <alm/lwpr_streams.hpp>

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

using alm::lwpr::Model;
using alm::lwpr::Params;
using alm::lwpr::detail::Screening;
namespace streams = alm::lwpr::streams;

// 21 -> 7 (or 6 -> 2), inputs scaled as in lwpr_bench, fields narrow enough for over a hundred
// per output, of which many are trustworthy after two passes over the 20 s movement.
Params dense_params(const std::string& key = "", const std::string& value = "", int J = 7) {
  Params p(3 * J, J);
  p.set("init_D", J == 7 ? "5" : "20");
  for (int j = 0; j < J; ++j) {
    p.norm_in[J + j] = 3;
    p.norm_in[2 * J + j] = 10;
  }
  if (!key.empty()) p.set(key, value);
  return p;
}

std::vector<double> train(Model& m, const streams::Stream& s) {
  std::vector<double> out;
  std::vector<double> yp(static_cast<std::size_t>(s.n_out));
  for (const auto& r : s.rows) {
    m.update(std::span<const double>(r.data(), static_cast<std::size_t>(s.n_in)), std::span<const double>(r.data() + s.n_in, static_cast<std::size_t>(s.n_out)),
             yp);
    out.insert(out.end(), yp.begin(), yp.end());
  }
  return out;
}

// y, conf and max_w at each query, for each cutoff.
std::vector<double> predictions(const Model& m, const std::vector<std::vector<double>>& xs) {
  std::vector<double> out;
  const auto M = static_cast<std::size_t>(m.n_out());
  std::vector<double> y(M), conf(M), max_w(M);
  for (double cutoff : {0.0, 0.001, 0.2})
    for (const auto& x : xs) {
      m.predict(std::span<const double>(x.data(), static_cast<std::size_t>(m.n_in())), y, conf, max_w, cutoff);
      out.insert(out.end(), y.begin(), y.end());
      out.insert(out.end(), conf.begin(), conf.end());
      out.insert(out.end(), max_w.begin(), max_w.end());
    }
  return out;
}

std::string saved(const Model& m, const std::string& tag) {
  const auto path = std::filesystem::temp_directory_path() / ("alm_screen_" + std::to_string(::getpid()) + "_" + tag + ".alm");
  m.save(path.string());
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  std::filesystem::remove(path);
  return ss.str();
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// files: also compare the saved models and a loaded one (slow: a file holds N x N matrices).
void expect_screening_changes_nothing(const Params& p, long rows, bool files = false) {
  const int n = p.n_in;
  const std::string stream = "joints-" + std::to_string(p.n_out);
  auto train_stream = streams::make(stream, rows, 3);
  const auto test = streams::make(stream, rows, 3, true);
  // Then the movement again, shifted off itself by growing offsets: new fields are made at
  // the edge of trustworthy ones, so that weakly active far fields (templates, pruning) matter.
  for (int step = 1; step <= 16; ++step)
    for (long i = 0; i < 125; ++i) {
      auto r = train_stream.rows[static_cast<std::size_t>(i * 7 % rows)];
      for (int j = 0; j < n; ++j) r[static_cast<std::size_t>(j)] += p.norm_in[j] * 0.03 * step * (j % 2 == 0 ? 1.0 : -1.0);
      train_stream.rows.push_back(r);
    }
  std::vector<std::vector<double>> xs;
  for (std::size_t i = 0; i < 150; ++i) {
    const auto& r = test.rows[i];
    std::vector<double> x(r.begin(), r.begin() + n);
    xs.push_back(x);
    const auto& next = test.rows[i + 150];
    std::vector<double> between(x.size()), far(x.size());
    for (int j = 0; j < n; ++j) {
      between[static_cast<std::size_t>(j)] = 0.5 * (x[static_cast<std::size_t>(j)] + next[static_cast<std::size_t>(j)]);
      far[static_cast<std::size_t>(j)] = x[static_cast<std::size_t>(j)] + (j % 3 == 0 ? 4.0 : -2.5);
    }
    xs.push_back(between);
    xs.push_back(far);
  }
  // Near the data but off it, where a few fields are weakly active (activations around the
  // cutoffs): the queries a missed field would change.
  std::mt19937_64 g(11);
  for (std::size_t i = 0; i < 400; ++i) {
    std::vector<double> x(test.rows[i].begin(), test.rows[i].begin() + n);
    const double scale = 0.1 * static_cast<double>(1 + i % 5);
    for (int j = 0; j < n; ++j) x[static_cast<std::size_t>(j)] += p.norm_in[j] * scale * (static_cast<double>(g() >> 11) * 0x1.0p-53 - 0.5);
    xs.push_back(x);
  }

  Screening::enabled = true;
  const long before = Screening::chosen.load();
  Model a(p);
  const auto ua = train(a, train_stream);
  const long chosen = Screening::chosen.load() - before;
  EXPECT_GT(chosen, 0) << "no screen was chosen: the case does not test screening";

  Screening::enabled = false;
  Model b(p);
  const auto ub = train(b, train_stream);
  EXPECT_EQ(Screening::chosen.load() - before, chosen) << "a screen was chosen with screening off";

  EXPECT_TRUE(same_bits(ua, ub)) << "the predictions made by the updates differ";
  EXPECT_EQ(a.num_fields(), b.num_fields());
  const auto pa = predictions(a, xs);
  const auto pb = predictions(b, xs);
  EXPECT_TRUE(same_bits(pa, pb)) << "predictions, bounds or activations differ";
  if (!files) return;
  const std::string fa = saved(a, "on"), fb = saved(b, "off");
  EXPECT_TRUE(fa == fb) << "the saved models differ (" << fa.size() << " and " << fb.size() << " bytes)";  // not EXPECT_EQ: it would print both

  // A model loaded from a file chooses its screen on load and predicts the same.
  Screening::enabled = true;
  const auto path = std::filesystem::temp_directory_path() / ("alm_screen_" + std::to_string(::getpid()) + "_load.alm");
  b.save(path.string());
  const Model c = Model::load(path.string());
  std::filesystem::remove(path);
  EXPECT_TRUE(same_bits(predictions(c, xs), pb)) << "a loaded model predicts differently";
}

TEST(LwprScreen, ChangesNothingButSpeedWithTheDefaults) { expect_screening_changes_nothing(dense_params(), 4500, true); }

// w_gen below 0.01: a field the screen leaves out could be a template; every distance is computed.
TEST(LwprScreen, ChangesNothingWithASmallWGen) { expect_screening_changes_nothing(dense_params("w_gen", "0.001"), 4500); }

// w_prune below 0.001: fields the screen leaves out could be pruned; every distance is computed.
// (Narrower fields, so that enough of them survive such pruning for a screen to be chosen.)
TEST(LwprScreen, ChangesNothingWithASmallWPrune) {
  Params p = dense_params("w_prune", "0.0009");
  p.set("init_D", "500");
  expect_screening_changes_nothing(p, 4500);
}

TEST(LwprScreen, ChangesNothingWithSixInputs) { expect_screening_changes_nothing(dense_params("", "", 2), 4500); }

TEST(LwprScreen, ChangesNothingWithTheBisquareKernel) { expect_screening_changes_nothing(dense_params("kernel", "bisquare"), 4500); }

TEST(LwprScreen, ChangesNothingWithMetaLearning) { expect_screening_changes_nothing(dense_params("meta", "1"), 4500); }

}  // namespace

namespace {

// The case the candidates' wider threshold exists for, built on purpose: a new sample whose
// nearest field lies beyond the screen's cutoff along the screened coordinate alone, yet is
// activated above 0.1 w_gen, so that it must be the new field's template.
TEST(LwprScreen, AFarTemplateIsFoundThoughTheScreenAloneWouldRuleItOut) {
  Params p(6, 1);
  p.set("init_D", "1000");
  p.set("w_gen", "0.001");
  auto sample = [](double t) {
    return std::vector<double>{t, 0.02 * std::sin(3 * t), 0.02 * std::cos(2 * t), 0.01 * t, 0.0, 0.0};
  };
  auto trained = [&](bool screening) {
    Screening::enabled = screening;
    Model m(p);
    for (int pass = 0; pass < 30; ++pass)
      for (int i = 0; i < 200; ++i) {
        const double t = -5.0 + 10.0 * i / 199.0;
        const auto x = sample(t);
        const double y = std::sin(t);
        m.update(std::span<const double>(x.data(), 6), std::span<const double>(&y, 1));
      }
    return m;
  };
  const long before = Screening::chosen.load();
  Model a = trained(true);
  ASSERT_GT(Screening::chosen.load(), before) << "no screen was chosen";
  Model b = trained(false);
  ASSERT_EQ(a.num_fields(), b.num_fields());
  ASSERT_GE(a.num_fields(0), 64);

  // The field furthest along x_0, and a sample beyond it with q = 16 along x_0 alone: w = e^-8.
  int last = 0;
  for (int k = 1; k < a.num_fields(0); ++k)
    if (a.field(0, k).centre[0] > a.field(0, last).centre[0]) last = k;
  const auto far = a.field(0, last);
  ASSERT_TRUE(far.trustworthy);
  std::vector<double> x(far.centre.data(), far.centre.data() + 6);
  x[0] += 4.0 / std::sqrt(far.metric(0, 0));
  const double y = 1.0;
  for (Model* m : {&a, &b}) {
    Screening::enabled = m == &a;
    m->update(std::span<const double>(x.data(), 6), std::span<const double>(&y, 1));
  }
  const int K = b.num_fields(0);
  ASSERT_EQ(a.num_fields(0), K);
  // The new field copied the far one's metric (it is the template), with screening as without.
  const Eigen::MatrixXd made = b.field(0, K - 1).metric;
  EXPECT_TRUE(made == far.metric) << "the case does not make a template of the far field";
  EXPECT_TRUE(a.field(0, K - 1).metric == made) << "with screening, the new field was not made from the far field";
}

}  // namespace

namespace {

// A file may hold a metric with a negative diagonal entry (training never makes one): the
// screen's lower bound would not hold, so such an output is not screened.
TEST(LwprScreen, AModelWithANegativeMetricEntryIsNotScreened) {
  Screening::enabled = true;
  const Params p = dense_params();
  const auto stream = streams::make("joints-7", 4500, 3);
  Model a(p);
  train(a, stream);
  const auto path = std::filesystem::temp_directory_path() / ("alm_screen_" + std::to_string(::getpid()) + "_neg.xml");
  a.save_xml(path.string());
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  std::filesystem::remove(path);
  // Every field's D_00 (the first number after each D header) made negative.
  const std::string header = "<matrix name='D' rows='21' columns='21'>\n";
  int negated = 0;
  for (std::size_t at = text.find(header); at != std::string::npos; at = text.find(header, at + 1)) {
    std::size_t num = text.find_first_not_of(" \t", at + header.size());
    ASSERT_NE(num, std::string::npos);
    if (text[num] != '-') {
      text.insert(num, "-");
      ++negated;
    }
  }
  ASSERT_GT(negated, 7 * 64);
  {
    std::ofstream out(path, std::ios::binary);
    out << text;
  }
  const Model on = Model::load_xml(path.string());
  Screening::enabled = false;
  const Model off = Model::load_xml(path.string());
  Screening::enabled = true;
  std::filesystem::remove(path);
  const auto test = streams::make("joints-7", 4500, 3, true);
  std::vector<std::vector<double>> xs;
  std::mt19937_64 g(5);
  for (std::size_t i = 0; i < 300; ++i) {
    std::vector<double> x(test.rows[i].begin(), test.rows[i].begin() + 21);
    for (int j = 0; j < 21; ++j) x[static_cast<std::size_t>(j)] += p.norm_in[j] * 0.3 * (static_cast<double>(g() >> 11) * 0x1.0p-53 - 0.5);
    x[0] += 0.5 * static_cast<double>(i % 7);  // along the negative entry: terms that lower q
    xs.push_back(x);
  }
  EXPECT_TRUE(same_bits(predictions(on, xs), predictions(off, xs)));
}

}  // namespace
