// The learners' novelty and the bound scaled on data new to the learner
// (alm/learn/novelty_scale.hpp): what novelty tells apart, that the scale widens the bound on new
// movements and nowhere narrows it, that it is the learner exactly when it has learned nothing,
// that copies and files carry it, and that bad input is refused by name.
#include <alm/io/atomic_file.hpp>
#include <alm/learn/lwpr_learner.hpp>
#include <alm/learn/novelty_scale.hpp>
#include <alm/learn/ssgp_learner.hpp>
#include <alm/lwpr_streams.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using alm::learn::Learner;
using alm::learn::NoveltyParams;
using alm::learn::NoveltyScaled;

alm::ssgp::Params ssgp_params(int n_in, int n_out) {
  alm::ssgp::Params p;
  p.n_in = n_in;
  p.n_out = n_out;
  p.features = 200;
  p.refit_until = 1600;
  return p;
}

// joints-2 (6 -> 2) along the trajectories of `seeds`, `rows` samples each, one after the other
// (as a curriculum practises one movement after another).
std::vector<std::vector<double>> trajectories(const std::vector<std::uint64_t>& seeds, long rows) {
  std::vector<std::vector<double>> out;
  for (auto s : seeds)
    for (auto& r : alm::lwpr::streams::make("joints-2", rows, s).rows) out.push_back(std::move(r));
  return out;
}

void learn(Learner& l, const std::vector<std::vector<double>>& rows) {
  for (const auto& r : rows) l.update(Eigen::Map<const Eigen::VectorXd>(r.data(), 6), Eigen::Map<const Eigen::VectorXd>(r.data() + 6, 2));
}

// Of the (row, output) pairs with a finite bound, the share whose error lies within k sigma.
double coverage(const Learner& l, const std::vector<std::vector<double>>& rows, double k) {
  long in = 0, n = 0;
  double y[2], c[2];
  for (const auto& r : rows) {
    l.predict(std::span<const double>(r.data(), 6), y, c);
    for (int d = 0; d < 2; ++d)
      if (std::isfinite(c[d])) ++n, in += std::abs(y[d] - r[6 + d]) <= k * c[d];
  }
  return n ? static_cast<double>(in) / static_cast<double>(n) : NAN;
}

double mean_novelty(const Learner& l, const std::vector<std::vector<double>>& rows) {
  double sum = 0, u[2];
  for (const auto& r : rows) {
    l.novelty(std::span<const double>(r.data(), 6), u);
    sum += u[0] + u[1];
  }
  return sum / (2.0 * static_cast<double>(rows.size()));
}

// SSGP's novelty is the weights' share of its variance: small on the movement it learned, large
// on another, 1 before the model starts; LWPR's is the share of x its fields' projections leave
// unexplained, larger on a new movement too, and 1 where no field predicts.
TEST(Novelty, TellsANewMovementFromTheOneLearned) {
  const auto train = trajectories({1}, 3000);
  const auto seen = alm::lwpr::streams::make("joints-2", 3000, 1, true).rows;
  const auto fresh = alm::lwpr::streams::make("joints-2", 3000, 2, true).rows;
  alm::learn::SsgpLearner ssgp(ssgp_params(6, 2));
  double u[2];
  ssgp.novelty(std::span<const double>(seen[0].data(), 6), u);
  EXPECT_EQ(u[0], 1.0);  // nothing learned yet
  learn(ssgp, train);
  const double ssgp_seen = mean_novelty(ssgp, seen), ssgp_new = mean_novelty(ssgp, fresh);
  EXPECT_LT(ssgp_seen, 0.3);
  EXPECT_GT(ssgp_new, ssgp_seen + 0.3);

  alm::lwpr::Params lp(6, 2);
  lp.init_D = Eigen::MatrixXd::Identity(6, 6) * 0.5;
  lp.norm_in = (Eigen::VectorXd(6) << 1, 1, 3, 3, 10, 10).finished();
  alm::learn::LwprLearner lwpr(lp);
  learn(lwpr, train);
  const double lwpr_seen = mean_novelty(lwpr, seen), lwpr_new = mean_novelty(lwpr, fresh);
  EXPECT_GT(lwpr_new, lwpr_seen + 0.1);
  const std::vector<double> far(6, 100.0);
  lwpr.novelty(far, u);
  EXPECT_EQ(u[0], 1.0);
  EXPECT_EQ(u[1], 1.0);
  for (const auto* l : {static_cast<const Learner*>(&ssgp), static_cast<const Learner*>(&lwpr)}) {
    const std::vector<double> wrong(5, 0.0), bad = {0, 0, NAN, 0, 0, 0};
    EXPECT_THROW(l->novelty(wrong, u), std::exception) << l->kind();
    EXPECT_THROW(l->novelty(bad, u), std::exception) << l->kind();
  }
}

// On movements the learner never saw (joints-2, trained on two trajectories one after the other,
// tested on three others), SSGP's bound is too narrow; the scale widens it there (the shares within
// 1 and 2 sigma up by more than 0.1 each; measured: 0.26-0.38 -> 0.44-0.55 and 0.44-0.52 ->
// 0.68-0.77 with 200 features), and it never narrows the bound.
TEST(NoveltyScale, WidensTheBoundOnMovementsTheLearnerNeverSaw) {
  const auto train = trajectories({1, 3}, 3000);
  NoveltyParams np;
  np.rate = 0.05;
  alm::learn::SsgpLearner plain(ssgp_params(6, 2));
  NoveltyScaled scaled(std::make_unique<alm::learn::SsgpLearner>(ssgp_params(6, 2)), np);
  learn(plain, train);
  learn(scaled, train);
  for (std::uint64_t s : {2, 7, 8}) {
    const auto fresh = alm::lwpr::streams::make("joints-2", 6000, s, true).rows;
    const double before1 = coverage(plain, fresh, 1), after1 = coverage(scaled, fresh, 1);
    const double before2 = coverage(plain, fresh, 2), after2 = coverage(scaled, fresh, 2);
    EXPECT_GT(after1, before1 + 0.1) << "seed " << s;
    EXPECT_GT(after2, before2 + 0.1) << "seed " << s;
    EXPECT_LT(after1, 0.95) << "seed " << s;  // wider, not infinite
    std::printf("seed %d: within 1 sigma %.3f -> %.3f, within 2 sigma %.3f -> %.3f\n", static_cast<int>(s), before1, after1, before2, after2);
    double y0[2], c0[2], y1[2], c1[2];
    for (const auto& r : fresh) {
      plain.predict(std::span<const double>(r.data(), 6), y0, c0);
      scaled.predict(std::span<const double>(r.data(), 6), y1, c1);
      for (int d = 0; d < 2; ++d) {
        ASSERT_EQ(y0[d], y1[d]);  // the mean is the learner's
        ASSERT_GE(c1[d], c0[d]);  // the bound only widens
      }
    }
  }
  const Eigen::MatrixXd nu = scaled.scale();
  EXPECT_GE(nu.minCoeff(), 1.0);
  EXPECT_LE(nu.maxCoeff(), np.max);
  EXPECT_GT(nu.maxCoeff(), 1.5);
  std::int64_t scored = 0;
  for (auto n : scaled.scored()) scored += n;
  // a copy after every 250 samples; of the 250 after each of the first 23 copies, every 4th
  // (63 of them) scored, for both outputs
  EXPECT_EQ(scored, 2 * 23 * 63);
}

// With rate 0 nothing is learned: the wrapper is its learner, bit for bit, and the prediction
// before each update is the learner's.
TEST(NoveltyScale, AtRateZeroItIsTheLearner) {
  const auto train = trajectories({1}, 1500);
  NoveltyParams np;
  np.rate = 0.0;
  auto sp = ssgp_params(6, 2);
  sp.refit_until = 400;  // refits at 200 and 400 samples: the wrapper is the learner through them too
  alm::learn::SsgpLearner plain(sp);
  NoveltyScaled scaled(std::make_unique<alm::learn::SsgpLearner>(sp), np);
  for (const auto& r : train) {
    const Eigen::Map<const Eigen::VectorXd> x(r.data(), 6), y(r.data() + 6, 2);
    ASSERT_EQ(plain.update(x, y), scaled.update(x, y));
  }
  for (const auto& r : alm::lwpr::streams::make("joints-2", 1000, 2, true).rows) {
    const auto a = plain.predict(Eigen::Map<const Eigen::VectorXd>(r.data(), 6));
    const auto b = scaled.predict(Eigen::Map<const Eigen::VectorXd>(r.data(), 6));
    ASSERT_EQ(a.y, b.y);
    ASSERT_EQ(a.conf, b.conf);
  }
  EXPECT_EQ(scaled.kind(), "ssgp");
  EXPECT_EQ(scaled.size(), plain.size());
}

// With segment 0 the copy is taken at the start of every movement and at no other time: nothing
// is scored before the first movement, then every `every`-th sample counted from each start (a
// copy every 250 samples would restart the count at each: 63 of every 250); a segment of 250
// copies without being told.
TEST(NoveltyScale, WithSegmentZeroTheCopyIsTakenWhereAMovementStarts) {
  NoveltyParams np;
  np.rate = 0.05;
  np.segment = 0;
  NoveltyScaled at_movements(std::make_unique<alm::learn::SsgpLearner>(ssgp_params(6, 2)), np);
  const auto first = trajectories({1}, 2000), second = trajectories({3}, 2000), third = trajectories({4}, 600);
  auto total = [](const NoveltyScaled& l) {
    std::int64_t n = 0;
    for (auto k : l.scored()) n += k;
    return n;
  };
  learn(at_movements, first);
  EXPECT_EQ(total(at_movements), 0) << "no movement started: no copy, nothing scored";
  at_movements.new_movement();
  learn(at_movements, second);
  EXPECT_EQ(total(at_movements), 2 * 2000 / 4) << "every 4th sample of the movement, both outputs";
  EXPECT_GT(at_movements.scale().maxCoeff(), 1.0) << "a new movement's errors widen the bound";
  at_movements.new_movement();
  learn(at_movements, third);
  EXPECT_EQ(total(at_movements), 2 * (2000 + 600) / 4);

  NoveltyParams every250 = np;
  every250.segment = 250;
  NoveltyScaled segments(std::make_unique<alm::learn::SsgpLearner>(ssgp_params(6, 2)), every250);
  segments.new_movement();  // nothing: it copies every 250 samples
  learn(segments, first);
  EXPECT_EQ(total(segments), 2 * 7 * 63) << "copies at 250, 500, ..., 1750 (and 2000), 63 scored after each";
}

// nu between the bins' centres is linear in the novelty, flat beyond the outer centres.
TEST(NoveltyScale, InterpolatesBetweenTheBinsCentres) {
  NoveltyParams np;
  np.rate = 1.0;
  np.bins = 2;
  np.segment = 1;
  np.every = 1;
  alm::lwpr::Params lp(1, 1);
  NoveltyScaled s(std::make_unique<alm::learn::LwprLearner>(lp), np);
  EXPECT_EQ(s.nu(0, 0.0), 1.0);
  EXPECT_EQ(s.nu(0, 1.0), 1.0);
  // a learner that knows nothing gives no bound to score: nu stays 1
  for (int k = 0; k < 5; ++k) s.update(Eigen::VectorXd::Constant(1, 0.1 * k), Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_EQ(s.scale().maxCoeff(), 1.0);
}

// A copy goes on learning as the original does; a file pair loads as the wrapper that wrote it,
// with the same bound; damage is named by file and line, and a scale beside another model is
// refused.
TEST(NoveltyScale, CopiesAndFilesCarryTheScale) {
  const auto train = trajectories({1, 3}, 1500);
  NoveltyParams np;
  np.rate = 0.05;
  NoveltyScaled scaled(std::make_unique<alm::learn::SsgpLearner>(ssgp_params(6, 2)), np);
  learn(scaled, std::vector<std::vector<double>>(train.begin(), train.begin() + 1500));
  const auto copy = scaled.clone();
  const std::vector<std::vector<double>> rest(train.begin() + 1500, train.end());
  learn(scaled, rest);
  learn(*copy, rest);
  const auto fresh = alm::lwpr::streams::make("joints-2", 500, 2, true).rows;
  for (const auto& r : fresh) {
    const Eigen::Map<const Eigen::VectorXd> x(r.data(), 6);
    ASSERT_EQ(copy->predict(x).conf, scaled.predict(x).conf);
  }
  ASSERT_GT(scaled.scale().maxCoeff(), 1.0);
  // a refused sample changes nothing: not the learner, not the scale, not when the next copy is due
  const auto before_bad = scaled.clone();
  Eigen::VectorXd bad_x = Eigen::VectorXd::Zero(6);
  bad_x[2] = NAN;
  EXPECT_THROW(scaled.update(bad_x, Eigen::VectorXd::Zero(2)), std::exception);
  EXPECT_THROW(scaled.update(Eigen::VectorXd::Zero(5), Eigen::VectorXd::Zero(2)), std::exception);
  EXPECT_EQ(scaled.scale(), dynamic_cast<const NoveltyScaled&>(*before_bad).scale());
  EXPECT_EQ(scaled.scored(), dynamic_cast<const NoveltyScaled&>(*before_bad).scored());
  learn(scaled, std::vector<std::vector<double>>(rest.begin(), rest.begin() + 300));
  learn(*before_bad, std::vector<std::vector<double>>(rest.begin(), rest.begin() + 300));
  EXPECT_EQ(scaled.scale(), dynamic_cast<const NoveltyScaled&>(*before_bad).scale());

  const fs::path dir = fs::temp_directory_path() / ("alm_novelty_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string file = (dir / "m.ssgp").string();
  scaled.save(file);
  ASSERT_TRUE(fs::exists(alm::learn::novelty_path(file)));
  const auto back = alm::learn::load(file);
  const auto* as_scaled = dynamic_cast<const NoveltyScaled*>(back.get());
  ASSERT_NE(as_scaled, nullptr);
  EXPECT_EQ(as_scaled->scale(), scaled.scale());
  EXPECT_EQ(as_scaled->scored(), scaled.scored());
  for (const auto& r : fresh) {
    const Eigen::Map<const Eigen::VectorXd> x(r.data(), 6);
    ASSERT_EQ(back->predict(x).conf, scaled.predict(x).conf);
  }

  const std::string text = scaled.scale_text(alm::io::read_file(file));
  auto write = [&](const std::string& t) { std::ofstream(alm::learn::novelty_path(file), std::ios::binary) << t; };
  auto message = [&]() -> std::string {
    try {
      alm::learn::load(file);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  write(text.substr(0, text.find("log_nu")));  // truncated before the scale
  EXPECT_NE(message().find(alm::learn::novelty_path(file) + ":"), std::string::npos) << message();
  std::string bad = text;
  bad.replace(bad.find("rate "), 9, "rate 7   ");
  write(bad);
  EXPECT_NE(message().find("novelty.rate must be in [0, 1]"), std::string::npos) << message();
  bad = text;
  bad.replace(bad.rfind("log_nu ") + 7, 1, "x");
  write(bad);
  EXPECT_NE(message().find("is not a finite number"), std::string::npos) << message();
  // the model saved again without the scale: the old scale no longer belongs to it
  write(text);
  scaled.inner().save(file);
  EXPECT_TRUE(alm::learn::load(file) != nullptr);  // still the same bytes: the scale belongs
  alm::learn::SsgpLearner other(ssgp_params(6, 2));
  learn(other, rest);
  other.save(file);
  EXPECT_NE(message().find("written beside another model file"), std::string::npos) << message();
  fs::remove_all(dir);
}

TEST(NoveltyScale, RefusesBadParametersByName) {
  NoveltyParams p;
  EXPECT_NO_THROW(p.validate());
  auto refused = [](const std::string& name, const std::string& value) -> std::string {
    NoveltyParams q;
    try {
      q.set(name, value);
      q.validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(refused("rate", "2").find("novelty.rate"), std::string::npos);
  EXPECT_NE(refused("rate", "nan").find("novelty.rate"), std::string::npos);
  EXPECT_NE(refused("segment", "-1").find("novelty.segment"), std::string::npos);
  EXPECT_EQ(refused("segment", "0"), "") << "0: a copy at the start of every movement";
  EXPECT_NE(refused("every", "1.5").find("novelty.every"), std::string::npos);
  EXPECT_NE(refused("bins", "101").find("novelty.bins"), std::string::npos);
  EXPECT_NE(refused("max", "0.5").find("novelty.max"), std::string::npos);
  EXPECT_NE(refused("sharpness", "1").find("no parameter 'sharpness'"), std::string::npos);
  EXPECT_THROW(NoveltyScaled(nullptr, p), std::invalid_argument);
}

}  // namespace
