// Files that last: a model of every format version ALM has written (tests/data/formats, each made
// by the release that wrote that version) loads in this one and predicts what its writer
// measured: the nMSE on the same queries, to the last digits.
#include <alm/io/atomic_file.hpp>
#include <alm/io/gzip.hpp>
#include <alm/learn/learner.hpp>
#include <alm/learn/nmse.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

namespace {

namespace fs = std::filesystem;
const std::string kDir = std::string(ALM_TEST_DATA) + "/formats/";

std::vector<std::vector<double>> queries() {
  std::istringstream in(alm::io::read_file(kDir + "queries.csv"));
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) row.push_back(std::stod(c));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json expected() {
  nlohmann::json all = nlohmann::json::array();
  std::istringstream in(alm::io::read_file(kDir + "expected.jsonl"));
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) all.push_back(nlohmann::json::parse(line));
  return all;
}

// "alm-lwpr 2" -> ("alm-lwpr", 2); the reference's XML -> ("xml", 0)
std::pair<std::string, int> format_of(const std::string& file) {
  std::istringstream in(alm::io::read_text(kDir + file));  // a compressed sample: the format inside
  std::string magic;
  int version = 0;
  in >> magic;
  if (magic.rfind("<?xml", 0) == 0) return {"xml", 0};
  in >> version;
  return {magic, version};
}

TEST(Formats, EveryVersionEverWrittenLoadsAndPredictsWhatItsWriterMeasured) {
  const auto rows = queries();
  ASSERT_GE(rows.size(), 40u);
  std::map<std::string, std::set<int>> versions;
  for (const auto& e : expected()) {
    const std::string file = e["file"];
    SCOPED_TRACE(file + " (written by " + e["written_by"].get<std::string>() + ")");
    const auto [magic, version] = format_of(file);
    versions[magic].insert(version);
    const auto model = alm::learn::load(kDir + file);
    ASSERT_EQ(model->n_in(), 2);
    ASSERT_EQ(model->n_out(), 1);
    alm::learn::Nmse nmse;
    for (const auto& r : rows) {
      const auto p = model->predict(Eigen::Vector2d(r[0], r[1]));
      nmse.add(Eigen::VectorXd::Constant(1, r[2]), p.y);
      EXPECT_TRUE(std::isfinite(p.y[0]));
      EXPECT_TRUE(p.conf[0] > 0) << "a bound at (" << r[0] << ", " << r[1] << "): " << p.conf[0];
    }
    const double want = e["nmse"];
    EXPECT_NEAR(nmse.value(), want, 1e-12 * want) << "nMSE " << nmse.value() << " where its writer measured " << want;
    // and it is written again by this release, and loads again, predicting the same
    const std::string again = testing::TempDir() + "again-" + file;
    model->save(again);
    const auto reloaded = alm::learn::load(again);
    for (std::size_t i = 0; i < rows.size(); i += 7) {
      const Eigen::Vector2d x(rows[i][0], rows[i][1]);
      EXPECT_EQ(reloaded->predict(x).y[0], model->predict(x).y[0]);
    }
  }
  // every version from 1 to the newest sample of each format: a new version adds its sample
  // (scripts/format-samples) before the last one is gone from the writers
  for (const char* magic : {"alm-lwpr", "alm-ssgp"}) {
    ASSERT_FALSE(versions[magic].empty()) << magic;
    for (int v = 1; v <= *versions[magic].rbegin(); ++v) EXPECT_TRUE(versions[magic].count(v)) << magic << " version " << v << " has no sample";
  }
  EXPECT_TRUE(versions.count("xml"));
}

TEST(Formats, AVersionNewerThanThisReleaseIsRefusedNamingIt) {
  std::string text = alm::io::read_file(kDir + "lwpr-alm-v2.alm");
  text.replace(0, text.find('\n'), "alm-lwpr 99");
  const std::string path = testing::TempDir() + "future.alm";
  alm::io::write_atomically(path, text);
  try {
    (void)alm::learn::load(path);
    FAIL() << "a version-99 file loaded";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("unsupported format version 99"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("future.alm"), std::string::npos) << e.what();
  }
}

}  // namespace
