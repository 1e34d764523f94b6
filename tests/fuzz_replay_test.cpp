// Every seed and every kept crash input of the fuzz targets (tests/fuzz), replayed through the
// same readers in the regular build: a file is read or refused with alm::lwpr::Error /
// ConfigError (family_choices.csv and the novelty scale: std::runtime_error naming it), never a crash (under the asan
// preset: never a memory error or undefined behaviour either). scripts/fuzz adds what crashes to
// tests/fuzz/regressions.
#include <alm/experiment/config.hpp>
#include <alm/experiment/family_choices.hpp>
#include <alm/io/atomic_file.hpp>
#include <alm/learn/lwpr_learner.hpp>
#include <alm/learn/novelty_scale.hpp>
#include <alm/lwpr.hpp>
#include <alm/ssgp.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> inputs(const std::string& kind) {
  std::vector<fs::path> out;
  for (const char* set : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(ALM_SOURCE_DIR) / "tests/fuzz" / set / kind;
    if (!fs::exists(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

void replay_models(const std::string& kind, alm::lwpr::Model::Format format) {
  const auto files = inputs(kind);
  ASSERT_FALSE(files.empty()) << kind;
  for (const auto& f : files) {
    const std::string text = alm::io::read_file(f.string());
    try {
      const auto m = alm::lwpr::Model::from_text(text, f.filename().string(), format);
      EXPECT_GE(m.n_in(), 1) << f;
    } catch (const alm::lwpr::Error& e) {
      EXPECT_NE(std::string(e.what()).find(f.filename().string()), std::string::npos) << e.what();  // names the file
    }
  }
}

TEST(FuzzReplay, AlmModelFiles) { replay_models("model_alm", alm::lwpr::Model::Format::alm); }
TEST(FuzzReplay, XmlModelFiles) { replay_models("model_xml", alm::lwpr::Model::Format::xml); }

TEST(FuzzReplay, SsgpModelFiles) {
  const auto files = inputs("model_ssgp");
  ASSERT_FALSE(files.empty());
  int loaded = 0;
  for (const auto& f : files) {
    try {
      const auto m = alm::ssgp::Model::from_text(alm::io::read_file(f.string()), f.filename().string());
      EXPECT_EQ(alm::ssgp::Model::from_text(m.to_text(), "again").to_text(), m.to_text()) << f;
      ++loaded;
    } catch (const alm::ssgp::Error& e) {
      EXPECT_NE(std::string(e.what()).find(f.filename().string()), std::string::npos) << e.what();
    }
  }
  EXPECT_GE(loaded, 2);  // the valid seeds load
}

// The novelty scale beside an empty model file (the fuzz target's set-up): read, and written back
// to the same text, or refused naming the file.
TEST(FuzzReplay, NoveltyScaleFiles) {
  const auto files = inputs("novelty_scale");
  ASSERT_FALSE(files.empty());
  int loaded = 0;
  for (const auto& f : files) {
    try {
      const std::string text = alm::io::read_file(f.string());
      const auto m = alm::learn::NoveltyScaled::from_text(std::make_unique<alm::learn::LwprLearner>(alm::lwpr::Params(2, 2)), text,
                                                          f.filename().string(), "");
      EXPECT_GE(m->scale().minCoeff(), 1.0) << f;
      EXPECT_EQ(m->scale_text(""), text) << f;
      ++loaded;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(f.filename().string()), std::string::npos) << e.what();
    }
  }
  EXPECT_GE(loaded, 2);  // the valid seeds load
}

TEST(FuzzReplay, Configurations) {
  const auto files = inputs("config");
  ASSERT_FALSE(files.empty());
  int loaded = 0;
  for (const auto& f : files) {
    try {
      const auto c = alm::experiment::Config::from_text(alm::io::read_file(f.string()), f.string());
      EXPECT_EQ(alm::experiment::Config::from_text(c.to_toml(), f.string()).to_toml(), c.to_toml()) << f;
      ++loaded;
    } catch (const alm::experiment::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(f.filename().string()), std::string::npos) << e.what();
    }
  }
  EXPECT_GE(loaded, 5);  // the shipped configurations among the seeds load
}

TEST(FuzzReplay, FamilyChoices) {
  const auto files = inputs("family_choices");
  ASSERT_FALSE(files.empty());
  int read = 0;
  for (const auto& f : files) {
    try {
      const auto choices = alm::experiment::family_choices::parse(alm::io::read_file(f.string()), f.string());
      std::string again;
      for (const auto& [trial, c] : choices) alm::experiment::family_choices::append(again, c);
      EXPECT_EQ(alm::experiment::family_choices::parse(again, "again").size(), choices.size()) << f;
      ++read;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(f.filename().string()), std::string::npos) << e.what();
    }
  }
  EXPECT_GE(read, 2);  // the valid seeds are read
}

}  // namespace
