// Bad input is refused with a message naming the problem, and a refused update changes nothing.
#include <alm/io/atomic_file.hpp>
#include <alm/lwpr.hpp>
#include <alm/lwpr_streams.hpp>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

namespace {

using alm::lwpr::Error;
using alm::lwpr::Model;
using alm::lwpr::Params;

using alm::test::error_of;

std::string snapshot(const Model& m) {
  const auto path = (std::filesystem::temp_directory_path() / ("alm_snap." + std::to_string(::getpid()))).string();
  m.save(path);
  std::string text = alm::io::read_file(path);
  std::filesystem::remove(path);
  return text;
}

TEST(LwprInput, NonFiniteOrWrongSizedSamplesAreRefusedAndChangeNothing) {
  Params p(2, 1);
  p.set("init_D", "50");
  Model m(p);
  for (const auto& r : alm::lwpr::streams::make("cross", 500, 1).rows) {
    m.update(std::span<const double>(r.data(), 2), std::span<const double>(r.data() + 2, 1));
  }
  const std::string before = snapshot(m);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<std::pair<std::vector<double>, std::vector<double>>> bad = {
      {{nan, 0.0}, {1.0}}, {{0.0, inf}, {1.0}},      {{0.0, 0.0}, {nan}}, {{0.0, 0.0}, {-inf}},
      {{0.0}, {1.0}},      {{0.0, 0.0, 0.0}, {1.0}}, {{0.0, 0.0}, {}},    {{0.0, 0.0}, {1.0, 2.0}}};
  for (const auto& [x, y] : bad) {
    EXPECT_THROW(m.update(x, y), Error);
  }
  EXPECT_NE(error_of([&] { m.update(std::vector<double>{nan, 0.0}, std::vector<double>{1.0}); }).find("x[0] is not finite"), std::string::npos);
  EXPECT_NE(error_of([&] { m.update(std::vector<double>{0.0}, std::vector<double>{1.0}); }).find("expected 2"), std::string::npos);
  std::vector<double> yp(3);
  EXPECT_THROW(m.update(std::vector<double>{0.0, 0.0}, std::vector<double>{1.0}, yp), Error);
  EXPECT_EQ(snapshot(m), before) << "a refused update changed the model";

  std::vector<double> y(1), conf(1);
  EXPECT_THROW(m.predict(std::vector<double>{nan, 0.0}, y), Error);
  EXPECT_THROW(m.predict(std::vector<double>{0.0}, y), Error);
  EXPECT_THROW(m.predict(std::vector<double>{0.0, 0.0}, std::span<double>()), Error);
  std::vector<double> conf_wrong(2);
  EXPECT_THROW(m.predict(std::vector<double>{0.0, 0.0}, y, conf_wrong), Error);
  EXPECT_EQ(snapshot(m), before);
}

TEST(LwprInput, InvalidParametersAreRefusedByName) {
  auto msg = [](const std::function<void(Params&)>& change) {
    Params p(2, 2);
    change(p);
    return error_of([&] { Model m(p); });
  };
  EXPECT_NE(msg([](Params& p) {
              p.init_D << 1, 2, 2, 1;
              p.diag_only = false;
            }).find("init_D"),
            std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.init_D << -1, 0, 0, 1; }).find("positive definite"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.init_D << 1, 0.5, 0.5, 1; }).find("diagonal"), std::string::npos);
  EXPECT_NE(msg([](Params& p) {
              p.init_D << 1, 0.5, 0.4, 1;
              p.diag_only = false;
            }).find("symmetric"),
            std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.init_D(0, 0) = std::nan(""); }).find("init_D"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.init_alpha(1, 1) = 0; }).find("init_alpha"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.w_gen = 1.5; }).find("w_gen"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.w_prune = 0; }).find("w_prune"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.norm_in[1] = 0; }).find("norm_in"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.norm_out.resize(3); }).find("norm_out"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.init_lambda = 1.2; }).find("init_lambda"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.tau_lambda = -0.1; }).find("tau_lambda"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.init_S2 = 0; }).find("init_S2"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.penalty = -1; }).find("penalty"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.meta_rate = 0; }).find("meta_rate"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.add_threshold = 0; }).find("add_threshold"), std::string::npos);
  // Values that passed before and only broke the arithmetic.
  EXPECT_NE(msg([](Params& p) { p.norm_in[0] = 5e-324; }).find("norm_in"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.norm_in[1] = 1e-300; }).find("norm_in"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.norm_out[0] = 1e-300; }).find("norm_out"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.norm_out[0] = 1e300; }).find("norm_out"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.init_alpha.setConstant(1e300); }).find("init_alpha"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.penalty = 1e308; }).find("penalty"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.init_lambda = 1e-300; }).find("init_lambda"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.final_lambda = 0.1; }).find("final_lambda"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.init_D *= 1e300; }).find("init_D"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.init_S2 = 1e-300; }).find("init_S2"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.meta_rate = 1e300; }).find("meta_rate"), std::string::npos);
  EXPECT_NE(msg([](Params& p) { p.norm_in[0] = 1e-31; }).find("[1e-30, 1e+30]"), std::string::npos);  // the range, readable
  EXPECT_THROW(Params(0, 1), Error);
  EXPECT_THROW(Params(1, -1), Error);
}

TEST(LwprInput, SetByNameParsesEveryParameterAndRefusesUnknownKeys) {
  Params p(3, 2);
  p.set("init_D", "5");
  EXPECT_TRUE(p.init_D.isApprox(5 * Eigen::MatrixXd::Identity(3, 3)));
  p.set("init_D", "1,2,3");
  EXPECT_EQ(p.init_D.diagonal(), Eigen::Vector3d(1, 2, 3));
  p.set("init_D", "2,0,0, 0,2,1, 0,1,2");
  EXPECT_EQ(p.init_D(1, 2), 1.0);
  p.set("init_alpha", "7");
  EXPECT_EQ(p.init_alpha(0, 2), 7.0);
  p.set("norm_in", "2");
  EXPECT_EQ(p.norm_in, Eigen::Vector3d::Constant(2));
  p.set("norm_out", "1,4");
  EXPECT_EQ(p.norm_out[1], 4.0);
  p.set("meta", "true");
  p.set("diag_only", "0");
  p.set("update_D", "off");
  p.set("kernel", "bisquare");
  p.set("confidence_model", "reference");
  EXPECT_EQ(p.confidence_model, alm::lwpr::ConfidenceModel::reference);
  p.set("confidence_model", "calibrated");
  EXPECT_EQ(p.confidence_model, alm::lwpr::ConfidenceModel::calibrated);
  for (const char* k : {"w_gen", "w_prune", "penalty", "meta_rate", "init_lambda", "final_lambda", "tau_lambda", "init_S2", "add_threshold",
                        "conf_prior", "conf_lambda", "conf_rate", "conf_extrapolation"}) {
    EXPECT_NO_THROW(p.set(k, "0.5")) << k;
  }
  EXPECT_TRUE(p.meta);
  EXPECT_FALSE(p.diag_only);
  EXPECT_FALSE(p.update_D);
  EXPECT_EQ(p.kernel, alm::lwpr::Kernel::bisquare);
  EXPECT_NO_THROW(p.validate());
  EXPECT_EQ(Params::names().size(), 24u);

  EXPECT_NE(error_of([&] { p.set("init_d", "1"); }).find("unknown parameter 'init_d'"), std::string::npos);
  EXPECT_NE(error_of([&] { p.set("w_gen", "abc"); }).find("w_gen"), std::string::npos);
  EXPECT_NE(error_of([&] { p.set("w_gen", "0.1,0.2"); }).find("one number"), std::string::npos);
  EXPECT_NE(error_of([&] { p.set("meta", "maybe"); }).find("meta"), std::string::npos);
  EXPECT_NE(error_of([&] { p.set("norm_in", "1,2"); }).find("norm_in"), std::string::npos);
  EXPECT_NE(error_of([&] { p.set("init_D", "1,2,3,4"); }).find("init_D"), std::string::npos);
  EXPECT_NE(error_of([&] { p.set("kernel", "epanechnikov"); }).find("kernel"), std::string::npos);
  const std::string bad_model = error_of([&] { p.set("confidence_model", "nonsense"); });
  EXPECT_NE(bad_model.find("'confidence_model'"), std::string::npos) << bad_model;
  EXPECT_NE(bad_model.find("calibrated or reference"), std::string::npos) << bad_model;
  for (const char* k : {"conf_prior", "conf_lambda", "conf_rate"}) {
    Params q(3, 2);
    q.set(k, "-1");
    EXPECT_NE(error_of([&] { q.validate(); }).find(k), std::string::npos) << k;
  }
}

// The cutoff of a prediction is an activation in [0, 1): NaN, -1 and 2 were accepted before.
TEST(LwprInput, ACutoffOutsideZeroToOneIsRefused) {
  Model m(Params(2, 1));
  m.update(Eigen::Vector2d(0.1, 0.2), Eigen::VectorXd::Constant(1, 1.0));
  const Eigen::Vector2d x(0.1, 0.2);
  double y[1], c[1], J[2], Jc[2];
  for (double cutoff : {std::nan(""), -1.0, 2.0, 1.0}) {
    EXPECT_NE(error_of([&] { m.predict(x, cutoff); }).find("cutoff"), std::string::npos) << cutoff;
    EXPECT_NE(error_of([&] { m.predict_jacobian(std::span<const double>(x.data(), 2), y, J, c, Jc, cutoff); }).find("cutoff"), std::string::npos)
        << cutoff;
  }
  EXPECT_NO_THROW(m.predict(x, 0.0));
  EXPECT_NO_THROW(m.predict(x, 0.999));
}

TEST(LwprInput, SetParamsKeepsDimensionsAndMetricShape) {
  Params p(2, 1);
  p.diag_only = false;
  p.set("init_D", "20,5,5,20");
  Model m(p);
  for (const auto& r : alm::lwpr::streams::make("cross", 300, 2).rows) {
    m.update(std::span<const double>(r.data(), 2), std::span<const double>(r.data() + 2, 1));
  }
  Params other(3, 1);
  EXPECT_THROW(m.set_params(other), Error);
  Params diag = m.params();
  diag.diag_only = true;
  diag.init_D = 20 * Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(m.set_params(diag), Error);  // fields have full metrics
  Params fine = m.params();
  fine.w_gen = 0.3;
  EXPECT_NO_THROW(m.set_params(fine));
  EXPECT_EQ(m.params().w_gen, 0.3);
}

}  // namespace
