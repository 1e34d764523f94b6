// Fits beside the updates (ssgp::Params::refit_lag): the fit that falls due at n is swapped in just
// before sample n + L is learned, with the L samples between learned into it. The model is then,
// outside the windows, the very model that fits inside the update (refit_lag 0), bit for bit;
// inside them it predicts from what it had. And what it is depends on the samples only: a copy
// or a saved and loaded model in the middle of a window goes on to the same model.
#include <alm/ssgp.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "ssgp_support.hpp"

namespace {

alm::ssgp::Params fitted(std::int64_t lag) {
  auto p = small();
  p.fit_hyper = true;
  p.init_samples = 40;
  p.refit_until = 320;
  p.refit_lag = lag;
  return p;
}

struct Samples {
  std::vector<Eigen::VectorXd> x, y;
};

Samples stream(int n) {
  Stream s;
  Samples out;
  for (int t = 0; t < n; ++t) {
    out.x.push_back(s.x());
    if (t < 100) out.x.back() *= 0.3;  // the first samples see a corner, the refits the rest
    out.y.push_back(s.y(out.x.back()));
  }
  return out;
}

// Predictions at fixed probes, bit for bit: the mean and the standard deviation of each output.
std::vector<double> probe(const alm::ssgp::Model& m) {
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> out;
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd x(3);
    for (int i = 0; i < 3; ++i) x[i] = u(g);
    const auto p = m.predict(x);
    for (int d = 0; d < 2; ++d) {
      out.push_back(p.y[d]);
      out.push_back(p.std[d]);
    }
  }
  return out;
}

// After `kept` updates the model still predicts from the old fit when due <= kept <= due + lag:
// the new one comes in just before sample due + lag is learned. Fits fall due at 40, 80, 160, 320.
bool in_window(int kept, std::int64_t lag) {
  for (int due : {40, 80, 160, 320})
    if (kept >= due && kept <= due + lag) return true;
  return false;
}

TEST(SsgpRefitLag, OutsideItsWindowsTheModelIsTheOneThatFitsInsideTheUpdate) {
  const std::int64_t lag = 25;  // below every due count: the same schedule as without a lag
  alm::ssgp::Model inside(fitted(0)), beside(fitted(lag));
  const Samples s = stream(600);
  int same = 0, differ = 0;
  for (int t = 0; t < 600; ++t) {
    const Eigen::VectorXd a = inside.update(s.x[t], s.y[t]), b = beside.update(s.x[t], s.y[t]);
    const int kept = t + 1;
    if (!in_window(kept, lag)) {
      ASSERT_EQ(probe(inside), probe(beside)) << "after " << kept << " samples";
      ASSERT_EQ(inside.length_scales(), beside.length_scales());
      ++same;
    } else if (probe(inside) != probe(beside)) {
      ++differ;  // the new fit is not used yet
    }
    if (!in_window(t, lag) && !in_window(kept, lag)) {
      EXPECT_EQ(a, b) << "the prediction before sample " << t;
    }
  }
  EXPECT_EQ(same, 600 - 4 * static_cast<int>(lag + 1));
  EXPECT_GT(differ, 3 * static_cast<int>(lag));  // inside the windows it predicts from the old fit
  EXPECT_EQ(inside.n_data(), beside.n_data());
}

TEST(SsgpRefitLag, ACopyOrAFileInTheMiddleOfAWindowGoesOnToTheSameModel) {
  // the schedule with refit_until 160 and a lag of 60: the start due at 40 (swapped in before
  // sample 100), a refit due at 160 (before 220), none after
  auto p = fitted(60);
  p.refit_until = 160;
  const Samples s = stream(400);
  alm::ssgp::Model whole(p);
  for (int t = 0; t < 400; ++t) whole.update(s.x[t], s.y[t]);
  for (int cut : {70, 190, 220}) {  // in the start's window, in the refit's, at its swap
    alm::ssgp::Model first(p);
    for (int t = 0; t < cut; ++t) first.update(s.x[t], s.y[t]);
    alm::ssgp::Model copy = first;  // no thread of its own until it learns
    alm::ssgp::Model loaded = alm::ssgp::Model::from_text(first.to_text(), "mid-window");
    EXPECT_EQ(loaded.to_text(), first.to_text()) << cut;
    for (int t = cut; t < 400; ++t) {
      first.update(s.x[t], s.y[t]);
      copy.update(s.x[t], s.y[t]);
      loaded.update(s.x[t], s.y[t]);
    }
    EXPECT_EQ(first.to_text(), whole.to_text()) << "cut at " << cut;
    EXPECT_EQ(copy.to_text(), whole.to_text()) << "cut at " << cut;
    EXPECT_EQ(loaded.to_text(), whole.to_text()) << "cut at " << cut;
  }
  EXPECT_TRUE(whole.started());
  EXPECT_NE(whole.to_text().find("buffer 0\n"), std::string::npos);  // no refit left: the samples freed
}

// A model destroyed while its fit's thread waits for samples that never come: the thread is
// stopped and joined (a hang here would be a ctest timeout). Meanwhile it predicts the prior.
TEST(SsgpRefitLag, AModelGoingAwayInTheMiddleOfAFitStopsItsThread) {
  for (int cut : {40, 45, 170}) {
    alm::ssgp::Model m(fitted(500));
    const Samples s = stream(cut);
    for (int t = 0; t < cut; ++t) m.update(s.x[t], s.y[t]);
    EXPECT_FALSE(m.started()) << cut;  // the start's fit comes in before sample 540
    EXPECT_TRUE(std::isinf(m.predict(s.x[0]).std[0])) << cut;
  }
}

TEST(SsgpRefitLag, BadValuesAndFilesAreRefusedWithTheirNames) {
  auto p = fitted(0);
  try {
    p.set("refit_lag", "-1");
    ADD_FAILURE() << "refit_lag -1 accepted";
  } catch (const alm::ssgp::Error& e) {
    EXPECT_NE(std::string(e.what()).find("refit_lag"), std::string::npos) << e.what();
  }
  p.set("refit_lag", "300");
  EXPECT_EQ(p.refit_lag, 300);
  // 45 samples kept, the start's fit pending (due at 40, swapped in before sample 50); the same
  // file saying a lag of 2 would have swapped it in already: refused, naming the buffer
  alm::ssgp::Model m(fitted(10));
  const Samples s = stream(45);
  for (int t = 0; t < 45; ++t) m.update(s.x[t], s.y[t]);
  std::string text = m.to_text();
  ASSERT_NE(text.find("alm-ssgp 6\n"), std::string::npos);
  const auto at = text.find("refit_lag 10\n");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 13, "refit_lag 2\n");
  try {
    (void)alm::ssgp::Model::from_text(text, "edited.ssgp");
    ADD_FAILURE() << "a buffer beyond the window accepted";
  } catch (const alm::ssgp::Error& e) {
    EXPECT_NE(std::string(e.what()).find("edited.ssgp"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("buffer of 45 samples"), std::string::npos) << e.what();
  }
  // a model without a lag is written as before (version 3 here), with no refit_lag line
  alm::ssgp::Model plain(fitted(0));
  for (int t = 0; t < 45; ++t) plain.update(s.x[t], s.y[t]);
  EXPECT_EQ(plain.to_text().rfind("alm-ssgp 3\n", 0), 0u);
  EXPECT_EQ(plain.to_text().find("refit_lag"), std::string::npos);
}

}  // namespace
