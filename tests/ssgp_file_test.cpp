// The sparse-spectrum GP's files, threads and bad input: exact round trips, concurrent
// predictions, refused parameters and samples, corrupt files named by line.
#include <alm/ssgp.hpp>

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "ssgp_support.hpp"

namespace {

namespace fs = std::filesystem;

TEST(Ssgp, AFileRoundTripsExactlyAndTheSameSeedGivesTheSameModel) {
  const auto path = (fs::temp_directory_path() / ("alm_ssgp_test." + std::to_string(::getpid()) + ".ssgp")).string();
  alm::ssgp::Model a(small()), b(small());
  Stream s1, s2;
  for (int t = 0; t < 200; ++t) {
    const auto x = s1.x();
    a.update(x, s1.y(x));
    const auto x2 = s2.x();
    b.update(x2, s2.y(x2));
  }
  EXPECT_EQ(a.to_text(), b.to_text());
  a.save(path);
  const auto c = alm::ssgp::Model::load(path);
  fs::remove(path);
  Stream s3;
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd x = 2.0 * s3.x();
    const auto pa = a.predict(x), pc = c.predict(x);
    EXPECT_EQ(pa.y, pc.y);
    EXPECT_EQ(pa.std, pc.std);
  }
  EXPECT_EQ(c.to_text(), a.to_text());
}

// The bound's online scale (conf_rate): with a noise level set ten times too high the
// posterior's sigma is too wide; kappa learned from the residuals before each update brings the
// held-out coverage within 1 sigma to about 68 %. The model file keeps kappa (version 4); a model
// without the scale is written as version 3, as before.
TEST(Ssgp, TheOnlineScaleCalibratesTheBoundAndItsFileKeepsIt) {
  auto params = [](double rate) {
    alm::ssgp::Params p = small();
    p.noise_std = 0.5;  // the stream's noise is 0.05 on outputs of scale ~1-2: sigma far too wide
    p.conf_rate = rate;
    return p;
  };
  auto coverage = [](const alm::ssgp::Model& m) {
    Stream test;
    test.rng.seed(99);
    long within = 0, n = 0;
    for (int k = 0; k < 2000; ++k) {
      const auto x = test.x();
      const auto y = test.y(x);
      const auto p = m.predict(x);
      for (int j = 0; j < 2; ++j) within += std::abs(y[j] - p.y[j]) <= p.std[j], ++n;
    }
    return static_cast<double>(within) / static_cast<double>(n);
  };
  alm::ssgp::Model plain(params(0.0)), scaled(params(0.01));
  Stream s1, s2;
  feed(plain, s1, 6000);
  feed(scaled, s2, 6000);
  const double before = coverage(plain), after = coverage(scaled);
  std::printf("ssgp: within 1 sigma on held-out samples %.3f (posterior), %.3f (online scale, kappa %.3f %.3f)\n", before, after,
              scaled.kappa()[0], scaled.kappa()[1]);
  EXPECT_GT(before, 0.9);
  EXPECT_GT(after, 0.6);
  EXPECT_LT(after, 0.78);
  EXPECT_EQ(plain.kappa(), Eigen::VectorXd::Ones(2));
  EXPECT_EQ(plain.to_text().rfind("alm-ssgp 3\n", 0), 0u);
  const std::string text = scaled.to_text();
  EXPECT_EQ(text.rfind("alm-ssgp 4\n", 0), 0u);
  const auto loaded = alm::ssgp::Model::from_text(text, "scaled.ssgp");
  EXPECT_EQ(loaded.kappa(), scaled.kappa());
  EXPECT_EQ(loaded.predict(Eigen::Vector3d(0.1, 0.2, 0.3)).std, scaled.predict(Eigen::Vector3d(0.1, 0.2, 0.3)).std);
  EXPECT_EQ(loaded.to_text(), text);
  std::string bad = text;
  bad.replace(bad.find("\nkappa ") + 7, 1, "-");
  EXPECT_THROW(alm::ssgp::Model::from_text(bad, "bad.ssgp"), alm::ssgp::Error);
}

// The fit's floors (noise_std_min, length_scale_min) travel with the model, since the refits
// after a load use them: a model with either is written as version 5 and read back exactly;
// set() takes them by name (none: ""), and a damaged floor in a file is refused with its line.
TEST(Ssgp, TheFitsFloorsAreKeptInTheFile) {
  alm::ssgp::Params p = small();
  p.fit_hyper = true;
  p.refit_until = 400;  // refits are still due after the save
  p.set("noise_std_min", "0.05");
  p.set("length_scale_min", "0.2, 0.3 0.4");
  EXPECT_EQ(p.length_scale_min, (std::vector<double>{0.2, 0.3, 0.4}));
  alm::ssgp::Model m(p);
  Stream s;
  feed(m, s, 150);
  const std::string text = m.to_text();
  EXPECT_EQ(text.rfind("alm-ssgp 5\n", 0), 0u);
  auto loaded = alm::ssgp::Model::from_text(text, "floored.ssgp");
  EXPECT_EQ(loaded.params().length_scale_min, p.length_scale_min);
  EXPECT_EQ(loaded.params().noise_std_min, 0.05);
  EXPECT_EQ(loaded.to_text(), text);
  Stream s2 = s;  // the same samples to both: the refit at 200 uses the floors alike
  feed(m, s, 100);
  feed(loaded, s2, 100);
  EXPECT_EQ(loaded.to_text(), m.to_text());
  for (double l : m.length_scales()) EXPECT_GE(l, 0.2);
  EXPECT_GE(m.noise_std(), 0.05);

  alm::ssgp::Params q = p;
  q.set("length_scale_min", "");  // none, and noise_std_min only: version 5 with '-'
  const std::string only_noise = alm::ssgp::Model(q).to_text();
  EXPECT_NE(only_noise.find("\nlength_scale_min -\n"), std::string::npos);
  EXPECT_TRUE(alm::ssgp::Model::from_text(only_noise, "n.ssgp").params().length_scale_min.empty());

  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"noise_std_min 0.05", "noise_std_min 3"}, {"length_scale_min 0.2 0.3 0.4", "length_scale_min 0.2 0.3"},
           {"length_scale_min 0.2 0.3 0.4", "length_scale_min 0.2 nan 0.4"}}) {
    std::string bad = text;
    bad.replace(bad.find(from), from.size(), to);
    const auto line = std::count(bad.begin(), bad.begin() + static_cast<std::ptrdiff_t>(bad.find(to)), '\n') + 1;
    try {
      (void)alm::ssgp::Model::from_text(bad, "bad.ssgp");
      ADD_FAILURE() << "no error for '" << to << "'";
    } catch (const alm::ssgp::Error& e) {
      EXPECT_NE(std::string(e.what()).find("bad.ssgp:" + std::to_string(line)), std::string::npos) << e.what();
    }
  }
}

TEST(Ssgp, ConcurrentPredictionsAreThoseOfOneThread) {
  alm::ssgp::Model m(small());
  Stream s;
  feed(m, s, 300);
  std::vector<Eigen::VectorXd> xs;
  for (int k = 0; k < 400; ++k) xs.push_back(s.x());
  std::vector<Eigen::VectorXd> serial, a(xs.size()), b(xs.size());
  for (const auto& x : xs) serial.push_back(m.predict(x).std);
  std::thread t1([&] {
    for (std::size_t k = 0; k < xs.size(); ++k) a[k] = m.predict(xs[k]).std;
  });
  std::thread t2([&] {
    for (std::size_t k = 0; k < xs.size(); ++k) b[k] = m.predict(xs[k]).std;
  });
  t1.join();
  t2.join();
  EXPECT_EQ(a, serial);
  EXPECT_EQ(b, serial);
}

TEST(Ssgp, BadParametersAndSamplesAreRefusedAndTheModelIsUnchanged) {
  auto expect_error = [](const std::function<void()>& f, const std::string& says) {
    try {
      f();
      ADD_FAILURE() << "no error; expected one saying " << says;
    } catch (const alm::ssgp::Error& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  auto with = [](auto change) {
    auto p = small();
    change(p);
    return [p] { alm::ssgp::Model m(p); };
  };
  expect_error(with([](auto& p) { p.features = 0; }), "'features' must be even");
  expect_error(with([](auto& p) { p.features = 7; }), "'features' must be even");
  expect_error(with([](auto& p) { p.features = 1 << 20; }), "'features'");
  expect_error(with([](auto& p) { p.noise_std = 0; }), "'noise_std' must be positive");
  expect_error(with([](auto& p) { p.signal_std = NAN; }), "'signal_std'");
  expect_error(with([](auto& p) { p.length_scales = {1.0, -1.0, 1.0}; }), "'length_scales' entry 1 must be positive");
  expect_error(with([](auto& p) { p.length_scales = {1.0}; }), "'length_scales' needs n_in = 3 numbers");
  expect_error(with([](auto& p) { p.lambda = 0; }), "'lambda' must be in (0, 1]");
  expect_error(with([](auto& p) { p.init_samples = 0; }), "'init_samples'");
  expect_error(with([](auto& p) { p.refit_until = -1; }), "'refit_until' must be in [0, 2^40]");
  expect_error(with([](auto& p) { p.noise_std_min = 0; }), "'noise_std_min' must be in (0, 2)");
  expect_error(with([](auto& p) { p.noise_std_min = 2; }), "'noise_std_min' must be in (0, 2)");
  expect_error(with([](auto& p) { p.length_scale_min = {0.1, 0.1}; }), "'length_scale_min' needs n_in = 3 numbers");
  expect_error(with([](auto& p) { p.length_scale_min = {0.1, -1, 0.1}; }), "'length_scale_min' entry 1 must be zero or positive");
  expect_error(with([](auto& p) { p.length_scales = {1, 1, 1}, p.length_scale_min = {0.1, 2, 0.1}; }), "'length_scale_min' entry 1 is above length_scales'");
  auto p = small();
  expect_error([&] { p.set("features", "-4"); }, "'features'");
  expect_error([&] { p.set("length_scales", "1, x, 2"); }, "takes a number, not 'x'");
  expect_error([&] { p.set("bandwidth", "1"); }, "no parameter 'bandwidth' (there are: features, ");
  expect_error([&] { p.set("length_scale_min", "0.1 0.2"); }, "'length_scale_min' takes n_in = 3 numbers, or none, not 2");
  EXPECT_EQ(p.features, small().features);  // a refused set() changes nothing

  alm::ssgp::Model m(small());
  Stream s;
  feed(m, s, 100);
  const std::string before = m.to_text();
  expect_error([&] { m.update(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2)); }, "input has 2 entries, the model takes 3");
  expect_error([&] { m.update(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3)); }, "output has 3 entries, the model gives 2");
  expect_error([&] { m.update(Eigen::Vector3d(0, NAN, 0), Eigen::VectorXd::Zero(2)); }, "input entry 1 is not finite");
  expect_error([&] { m.update(Eigen::VectorXd::Zero(3), Eigen::Vector2d(0, INFINITY)); }, "output entry 1 is not finite");
  expect_error([&] { (void)m.predict(Eigen::VectorXd::Zero(4)); }, "input has 4 entries");
  // finite but so large that the features are not: refused and counted, nothing changed
  m.update(Eigen::Vector3d(1e308, 1e308, 1e308), Eigen::VectorXd::Zero(2));
  EXPECT_EQ(m.rejected_updates(), 1);
  std::string after = m.to_text();
  const auto strip = [](std::string t) {  // n_data and rejected count the refused sample
    for (const char* key : {"n_data ", "rejected "}) {
      const auto a = t.find(std::string("\n") + key);
      t.erase(a + 1, t.find('\n', a + 1) - a);
    }
    return t;
  };
  EXPECT_EQ(strip(after), strip(before));
}

TEST(Ssgp, CorruptFilesAreRefusedNamingTheLine) {
  alm::ssgp::Model m(small());
  Stream s;
  feed(m, s, 100);
  const std::string good = m.to_text();
  auto expect_refused = [](const std::string& text, const std::string& says) {
    try {
      (void)alm::ssgp::Model::from_text(text, "f.ssgp");
      ADD_FAILURE() << "accepted; expected an error saying " << says;
    } catch (const alm::ssgp::Error& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  expect_refused("", "f.ssgp:1: the file ends where the header belongs");
  expect_refused("lwpr model\n", "f.ssgp:1: not an ALM SSGP model");
  expect_refused(replaced("alm-ssgp 3", "alm-ssgp 9"), "f.ssgp:1: SSGP format version 9");
  expect_refused(replaced("fit_region -", "fit_region 1 2"), "'fit_region' needs 2 n_in numbers or '-'");
  expect_refused(replaced("fit_region -", "fit_region 1 1 1 0 0 0"), "input 0: the lower bound must be at most the upper");
  expect_refused(replaced("fit_region -", "fit_region 0 0 0 1 1 nan"), "f.ssgp:11: a number that is not finite");
  {
    // a version-2 file (no fit_region) is read as a model without one
    std::string v2 = replaced("alm-ssgp 3", "alm-ssgp 2");
    v2.erase(v2.find("fit_region -\n"), 13);
    EXPECT_EQ(alm::ssgp::Model::from_text(v2, "v2.ssgp").to_text(), good);
  }
  expect_refused(replaced("buffer 0\nend", "buffer 1\n1 2 3 4 5\nend"), "a buffer of 1 samples after the start, but no refit is due");
  {
    // a version-1 file (no refit_until, no buffer after the start) is read as a model that does not refit
    std::string v1 = replaced("alm-ssgp 3", "alm-ssgp 1");
    for (const char* gone : {"refit_until 25600\n", "fit_region -\n", "buffer 0\n"}) v1.erase(v1.find(gone), std::string(gone).size());
    const auto old = alm::ssgp::Model::from_text(v1, "v1.ssgp");
    EXPECT_EQ(old.params().refit_until, 0);
    std::string expect = good;
    expect.replace(expect.find("refit_until 25600"), 17, "refit_until 0");
    EXPECT_EQ(old.to_text(), expect);
  }
  expect_refused(replaced("features 60", "features 61"), "f.ssgp:4: 'features' must be even");
  expect_refused(replaced("features 60", "features 8000"), "too short for 8000 features");
  expect_refused(replaced("noise_std 0.2", "noise_std nan"), "f.ssgp:6: ");
  expect_refused(replaced("noise_std 0.2", "noise_std -0.2"), "'noise_std' must be positive");
  expect_refused(good.substr(0, good.size() / 2), "f.ssgp:");
  expect_refused(good.substr(0, good.size() - 4), "the file ends where end belongs");
  const auto r = good.find("\nR\n") + 3;
  std::string t = good;
  t.replace(r, t.find(' ', r) - r, "-1");
  expect_refused(t, "R's diagonal must be positive (row 0)");
  t = good;
  const auto om = good.find("\nomega\n") + 7;
  t.insert(t.find('\n', om), " 5");
  expect_refused(t, "a row of omega: needs 3 numbers, the line has 4");
}

}  // namespace
