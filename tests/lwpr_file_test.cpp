// Model files: ALM's format and the reference XML format round-trip exactly; a hand-written file
// to the reference DTD reads as written; missing, truncated and corrupt files are refused.
#include <alm/io/atomic_file.hpp>
#include <alm/lwpr.hpp>
#include <alm/lwpr_streams.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <sstream>

#include "test_support.hpp"

#include <cmath>
#include <filesystem>
#include <random>

namespace {

using alm::lwpr::Error;
using alm::lwpr::Model;
using alm::lwpr::Params;
namespace fs = std::filesystem;
namespace streams = alm::lwpr::streams;

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("alm_file_test." + std::to_string(::getpid()))) { fs::create_directories(path_); }
  ~TempDir() { fs::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

Model trained_model(bool meta, bool diag) {
  const auto s = streams::make("joints-2", 3000, 12);
  Params p(6, 2);
  p.set("init_D", "1");
  p.set("norm_in", "1,1,2,2,8,8");
  p.meta = meta;
  p.diag_only = diag;
  p.kernel = meta ? alm::lwpr::Kernel::bisquare : alm::lwpr::Kernel::gaussian;
  Model m(p);
  m.set_name("joints & <arm> 'two'");
  for (const auto& r : s.rows) m.update(std::span<const double>(r.data(), 6), std::span<const double>(r.data() + 6, 2));
  return m;
}

// Predictions (value, bound, activation) at many points are identical, bit for bit.
void expect_same_predictions(const Model& a, const Model& b, bool conf = true) {
  ASSERT_EQ(a.n_in(), b.n_in());
  ASSERT_EQ(a.num_fields(), b.num_fields());
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int t = 0; t < 200; ++t) {
    Eigen::VectorXd x(a.n_in());
    for (int i = 0; i < a.n_in(); ++i) x[i] = u(g);
    const auto pa = a.predict(x), pb = b.predict(x);
    for (int d = 0; d < a.n_out(); ++d) {
      EXPECT_EQ(pa.y[d], pb.y[d]);
      if (conf) {
        EXPECT_EQ(pa.conf[d], pb.conf[d]);
      }
      EXPECT_EQ(pa.max_w[d], pb.max_w[d]);
    }
  }
}

TEST(LwprFile, AlmFormatRoundTripsExactly) {
  TempDir dir;
  for (bool meta : {false, true}) {
    const Model m = trained_model(meta, !meta);
    m.save(dir.file("m.alm"));
    const Model back = Model::load(dir.file("m.alm"));
    expect_same_predictions(m, back);
    EXPECT_EQ(back.name(), m.name());
    EXPECT_EQ(back.n_data(), m.n_data());
    back.save(dir.file("again.alm"));
    EXPECT_EQ(alm::io::read_file(dir.file("m.alm")), alm::io::read_file(dir.file("again.alm")));
    // Learning continues identically from the loaded model.
    Model a = m, b = back;
    for (const auto& r : streams::make("joints-2", 500, 99).rows) {
      a.update(std::span<const double>(r.data(), 6), std::span<const double>(r.data() + 6, 2));
      b.update(std::span<const double>(r.data(), 6), std::span<const double>(r.data() + 6, 2));
    }
    expect_same_predictions(a, b);
  }
}

// save() writes the text in pieces of about a megabyte, its checksum computed as it goes: a model
// of several megabytes is written exactly as to_text() makes it, and loads.
TEST(LwprFile, ALargeModelIsSavedInPiecesExactlyAsItsText) {
  TempDir dir;
  const auto s = streams::make("joints-7", 400, 4);
  Params p(21, 7);
  p.set("init_D", "20");
  Model m(p);
  for (const auto& r : s.rows) m.update(std::span<const double>(r.data(), 21), std::span<const double>(r.data() + 21, 7));
  const std::string text = m.to_text();
  ASSERT_GT(text.size(), 3u << 20) << "the model must span several pieces: " << text.size() << " bytes";
  m.save(dir.file("big.alm"));
  EXPECT_EQ(alm::io::read_file(dir.file("big.alm")), text);
  expect_same_predictions(m, Model::load(dir.file("big.alm")));
}

Model with_bound(Model m, alm::lwpr::ConfidenceModel c) {
  Params p = m.params();
  p.confidence_model = c;
  m.set_params(p);
  return m;
}

// XML holds the reference's statistics: predictions and the reference bound come back bit for
// bit; the calibrated bound's statistics are estimated from them, the same way on every load.
TEST(LwprFile, XmlRoundTripsExactly) {
  using alm::lwpr::ConfidenceModel;
  TempDir dir;
  const Model m = trained_model(true, false);
  m.save_xml(dir.file("m.xml"));
  const Model back = Model::load_xml(dir.file("m.xml"));
  expect_same_predictions(m, back, false);
  expect_same_predictions(with_bound(m, ConfidenceModel::reference), with_bound(back, ConfidenceModel::reference));
  EXPECT_EQ(back.name(), m.name());
  back.save_xml(dir.file("again.xml"));
  EXPECT_EQ(alm::io::read_file(dir.file("m.xml")), alm::io::read_file(dir.file("again.xml")));
  expect_same_predictions(back, Model::load_any(dir.file("again.xml")));
  EXPECT_EQ(back.params().meta, true);
  EXPECT_EQ(back.params().kernel, alm::lwpr::Kernel::bisquare);
  // The estimated bound is finite where the saved one is, and never much narrower: the
  // reference's leave-one-out statistics remember the early, larger errors, so it errs wide.
  std::mt19937_64 g(2);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int t = 0; t < 100; ++t) {
    Eigen::VectorXd x(6);
    for (int i = 0; i < 6; ++i) x[i] = u(g);
    const auto a = m.predict(x), b = back.predict(x);
    for (int d = 0; d < 2; ++d) {
      EXPECT_EQ(std::isfinite(a.conf[d]), std::isfinite(b.conf[d]));
      if (std::isfinite(a.conf[d]) && a.conf[d] > 0) {
        EXPECT_GT(b.conf[d], a.conf[d] / 2);
      }
    }
  }
}

// ALM format 1 (before the calibrated bound) still loads; its missing statistics are estimated
// exactly as for XML.
TEST(LwprFile, FormatOneStillLoads) {
  TempDir dir;
  const Model m = trained_model(false, true);
  m.save(dir.file("m.alm"));
  m.save_xml(dir.file("m.xml"));
  // Strip what version 2 added, renumber, re-sign (FNV-1a 64 of everything before "end").
  std::istringstream in(alm::io::read_file(dir.file("m.alm")));
  std::string line, body;
  const std::set<std::string> added = {"confidence_model", "conf_prior", "conf_lambda", "conf_rate", "mean_y", "var_y",
                                       "rejected_updates", "kappa",      "err_s2",      "err_w",     "prior_w"};
  while (std::getline(in, line)) {
    const std::string key = line.substr(0, line.find(' '));
    if (key == "end") break;
    if (key == "alm-lwpr") line = "alm-lwpr 1";
    if (!added.count(key)) body += line + "\n";
  }
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : body) h = (h ^ c) * 1099511628211ull;
  char sum[32];
  std::snprintf(sum, sizeof sum, "%016llx", static_cast<unsigned long long>(h));
  alm::io::write_atomically(dir.file("v1.alm"), body + "end " + sum + "\n");
  const Model v1 = Model::load(dir.file("v1.alm"));
  expect_same_predictions(v1, Model::load_xml(dir.file("m.xml")));
  expect_same_predictions(m, v1, false);
}

TEST(LwprFile, HandWrittenReferenceXmlReadsAsWritten) {
  const Model m = Model::load_xml(std::string(ALM_TEST_DATA) + "/hand_written.xml");
  EXPECT_EQ(m.name(), "hand written");
  ASSERT_EQ(m.n_in(), 1);
  ASSERT_EQ(m.num_fields(0), 1);
  EXPECT_EQ(m.n_data(), 100);
  EXPECT_DOUBLE_EQ(m.params().init_D(0, 0), 4.0);
  EXPECT_DOUBLE_EQ(m.params().w_gen, 0.1);
  const auto f = m.field(0, 0);
  EXPECT_DOUBLE_EQ(f.centre[0], 0.5);
  EXPECT_EQ(f.pls_dim, 1);
  EXPECT_TRUE(f.trustworthy);

  // y = beta0 + beta (x - mean_x); one field, so sigma^2 = sigma_k^2 / w with
  // sigma_k^2 = sum_e_cv2 / (sum_w - SSp) (1 + w s^2 / SSs2), s = x - mean_x.
  const double x = 0.6, w = std::exp(-0.5 * 4.0 * 0.1 * 0.1), s = x - 0.4;
  const double var_k = 1.0 / (100.0 - 0.1) * (1.0 + w * s * s / 10.0);
  const auto p = with_bound(m, alm::lwpr::ConfidenceModel::reference).predict(Eigen::VectorXd::Constant(1, x));
  EXPECT_NEAR(p.y[0], 1.5 + 2.0 * s, 1e-12);
  EXPECT_NEAR(p.conf[0], std::sqrt(var_k / w), 1e-12);
  EXPECT_NEAR(p.max_w[0], w, 1e-15);
  // The calibrated bound from the estimated statistics (docs/confidence.md, "Files"): the
  // field's leave-one-out MSE cv = 1/100 over W = 100 samples, E = W cv; the prior forgotten
  // over n_data = 100 samples; s_0^2 = the field's cv (one field: no spread of beta0); S = w < 1.
  const double cv = 0.01, W = 100, E = W * cv, prior = std::pow(0.999, 100.0), s0 = cv;
  const double u = 1.0 / (prior + W), t = 1.0 + u * (0.5 + u * (0.25 + 0.0625 * u));
  const double var_cal = t * t * (prior * s0 + E) * u * (1.0 + w * s * s / 10.0);
  EXPECT_NEAR(m.predict(Eigen::VectorXd::Constant(1, x)).conf[0], std::sqrt(var_cal / w), 1e-12);
  EXPECT_NEAR(m.diagnostics().var_y[0], s0, 1e-15);

  // ...and writes back to the same numbers.
  TempDir dir;
  m.save_xml(dir.file("h.xml"));
  expect_same_predictions(m, Model::load_xml(dir.file("h.xml")));
}

using alm::test::error_of;

TEST(LwprFile, MissingTruncatedAndCorruptFilesAreRefused) {
  TempDir dir;
  const Model m = trained_model(false, true);
  m.save(dir.file("m.alm"));
  m.save_xml(dir.file("m.xml"));
  const std::string alm_text = alm::io::read_file(dir.file("m.alm"));
  const std::string xml_text = alm::io::read_file(dir.file("m.xml"));

  EXPECT_NE(error_of([&] { Model::load(dir.file("nope.alm")); }).find("cannot open"), std::string::npos);
  EXPECT_NE(error_of([&] { Model::load_xml(dir.file("nope.xml")); }).find("cannot open"), std::string::npos);

  auto write = [&](const std::string& name, const std::string& text) {
    alm::io::write_atomically(dir.file(name), text);
    return dir.file(name);
  };
  // Truncated anywhere: refused, never loaded half.
  for (double frac : {0.0, 0.1, 0.5, 0.99}) {
    const auto cut = static_cast<std::size_t>(frac * static_cast<double>(alm_text.size()));
    const std::string p = write("cut.alm", alm_text.substr(0, cut));
    EXPECT_THROW(Model::load(p), Error) << "cut at " << cut;
    const std::string px = write("cut.xml", xml_text.substr(0, static_cast<std::size_t>(frac * static_cast<double>(xml_text.size()))));
    EXPECT_THROW(Model::load_xml(px), Error) << "xml cut at " << frac;
  }
  // One digit changed: the checksum catches it.
  std::string altered = alm_text;
  const auto pos = altered.find("beta0 ");
  ASSERT_NE(pos, std::string::npos);
  altered[pos + 7] = altered[pos + 7] == '1' ? '2' : '1';
  EXPECT_NE(error_of([&] { Model::load(write("alt.alm", altered)); }).find("checksum"), std::string::npos);
  // Garbage where a number belongs: the message names file, line and field.
  std::string garbage = alm_text;
  garbage.replace(garbage.find("w_gen ") + 6, 3, "x.y");
  const std::string msg = error_of([&] { Model::load(write("bad.alm", garbage)); });
  EXPECT_NE(msg.find("bad.alm:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("w_gen"), std::string::npos) << msg;
  // Not a model at all.
  EXPECT_THROW(Model::load(write("junk.alm", "hello\n")), Error);
  EXPECT_THROW(Model::load_xml(write("junk.xml", "<html><body/></html>")), Error);
  EXPECT_THROW(Model::load_xml(write("broken.xml", "<LWPR nIn='1' nOut='1'><scalar")), Error);

  // XML with inconsistent declarations.
  std::string wrong_len = xml_text;
  wrong_len.replace(wrong_len.find("<vector name='norm_in' length='6'>"), 34, "<vector name='norm_in' length='5'>");
  EXPECT_NE(error_of([&] { Model::load_xml(write("len.xml", wrong_len)); }).find("norm_in"), std::string::npos);
  std::string missing = xml_text;
  const auto a = missing.find("\t<scalar name='w_gen'>");
  missing.erase(a, missing.find('\n', a) - a + 1);
  EXPECT_NE(error_of([&] { Model::load_xml(write("miss.xml", missing)); }).find("w_gen"), std::string::npos);
  std::string nan = xml_text;
  const auto b = nan.find("<scalar name='beta0'>");
  nan.replace(nan.find('>', b) + 1, 0, " nan ");
  EXPECT_THROW(Model::load_xml(write("nan.xml", nan)), Error);
  // An integer that no 64-bit integer can hold (the conversion was undefined).
  for (const char* v : {" nan ", " 1e30 ", " -1e300 "}) {
    std::string big = xml_text;
    const auto i = big.find("<integer name='n_data'>");
    ASSERT_NE(i, std::string::npos);
    big.replace(i, big.find("</integer>", i) - i, std::string("<integer name='n_data'>") + v);
    EXPECT_NE(error_of([&] { Model::load_xml(write("int.xml", big)); }).find("n_data"), std::string::npos) << v;
  }
  std::string bad_param = xml_text;
  const auto c = bad_param.find("<scalar name='w_gen'>");
  bad_param.replace(c, bad_param.find("</scalar>", c) - c, "<scalar name='w_gen'> 7 ");
  EXPECT_NE(error_of([&] { Model::load_xml(write("param.xml", bad_param)); }).find("w_gen"), std::string::npos);
}

// A few bytes that declare a huge model are refused before anything is
// allocated (they used to cost two 10000 x 10000 factorisations and gigabytes first).
TEST(LwprFile, TinyFilesDeclaringHugeModelsAreRefusedAtOnce) {
  TempDir dir;
  auto write = [&](const std::string& name, const std::string& text) {
    alm::io::write_atomically(dir.file(name), text);
    return dir.file(name);
  };
  for (const char* version : {"1", "2"}) {
    const std::string p = write("big.alm", std::string("alm-lwpr ") + version + "\nname -\nn_in 10000\nn_out 1\nkernel gaussian\n");
    const std::string msg = error_of([&] { Model::load(p); });
    EXPECT_NE(msg.find("10000 inputs"), std::string::npos) << msg;
    EXPECT_NE(msg.find("bytes"), std::string::npos) << msg;
  }
  const std::string x = write("big.xml", "<LWPR nIn='10000' nOut='10000'/>");
  const std::string msg = error_of([&] { Model::load_xml(x); });
  EXPECT_NE(msg.find("10000 inputs and 10000 outputs"), std::string::npos) << msg;
  EXPECT_NE(error_of([&] { Model::load_any(x); }).find("bytes"), std::string::npos);
}

TEST(LwprFile, SavingNeverLeavesAHalfWrittenFile) {
  TempDir dir;
  const Model m = trained_model(false, true);
  EXPECT_THROW(m.save(dir.file("no/such/dir/m.alm")), Error);
  for (const auto& e : fs::directory_iterator(dir.file(""))) ADD_FAILURE() << "left behind: " << e.path();
}

}  // namespace
