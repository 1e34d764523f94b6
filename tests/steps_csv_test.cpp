// steps.csv has one schema and one reader (alm/experiment/steps_csv.hpp): what a run writes reads
// back to the records it wrote, byte for byte; the recorders see every step once; a damaged file
// is an error naming steps.csv and its line.
#include <alm/experiment/config.hpp>
#include <alm/experiment/run.hpp>
#include <alm/experiment/steps_csv.hpp>
#include <alm/io/atomic_file.hpp>

#include <gtest/gtest.h>

#include "temp_dir.hpp"

#include "test_support.hpp"

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace {

using namespace alm::experiment;
namespace fs = std::filesystem;

class StepsCsv : public alm::test::TempDirTest {
 protected:

  // A short arm run (two joints) whose steps reached the observer are kept.
  std::vector<StepRecord> run_arm(const std::string& out) {
    std::vector<StepRecord> seen;
    RunOptions o;
    o.out_dir = out;
    o.on_step = [&](const StepRecord& r) {
      seen.push_back(r);
      EXPECT_NE(r.model, nullptr);
      EXPECT_NE(r.plant, nullptr);
      seen.back().model = nullptr;
      seen.back().plant = nullptr;
    };
    const auto c = Config::load(std::string(ALM_SOURCE_DIR) + "/configs/arm2.toml", {"max_trials=2", "seed=3"});
    EXPECT_TRUE(run(c, o).complete);
    return seen;
  }
};

std::string error_of(const std::function<void()>& f) { return alm::test::error_of<std::runtime_error>(f); }

TEST_F(StepsCsv, WhatARunWritesReadsBackToTheRecordsTheObserverSaw) {
  const auto seen = run_arm(path("run"));
  ASSERT_GT(seen.size(), 1000u);
  const std::string file = path("run/steps.csv");
  StepsReader in(file);
  EXPECT_EQ(in.dof(), 2);
  EXPECT_EQ(in.columns().size(), 3u + 9u * 2u + 4u);
  std::string again = steps_csv::header(2);
  StepRecord r;
  std::size_t k = 0;
  long high_gain = 0;
  for (; in.next(r); ++k) {
    ASSERT_LT(k, seen.size());
    const StepRecord& s = seen[k];
    EXPECT_EQ(r.step, s.step);
    EXPECT_EQ(r.trial, s.trial);
    EXPECT_STREQ(r.mode, s.mode);
    EXPECT_EQ(r.trusted, s.trusted);
    EXPECT_EQ(r.setpoint, s.setpoint);
    EXPECT_EQ(r.rfs, s.rfs);
    // every number exactly (NaN where a step has none, in the same places)
    const auto same = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
      return a.size() == b.size() && ((a.array() == b.array()) || (a.array().isNaN() && b.array().isNaN())).all();
    };
    EXPECT_TRUE(same(r.q, s.q) && same(r.tau, s.tau) && same(r.tau_predicted, s.tau_predicted) && same(r.conf, s.conf) &&
                same(r.tau_true, s.tau_true) && same(r.qdd_desired, s.qdd_desired))
        << "row " << k;
    high_gain += s.high_gain;
    steps_csv::append_row(r, again);
  }
  EXPECT_EQ(k, seen.size());
  EXPECT_EQ(again, alm::io::read_file(file));  // the writer of what the reader read: the same bytes
  // the summary's counts are the scorer's, over the same records
  const auto summary = nlohmann::json::parse(alm::io::read_file(path("run/summary.json")));
  EXPECT_EQ(summary["samples_total"].get<std::size_t>(), seen.size());
  EXPECT_EQ(summary["samples_high_gain"].get<long>(), high_gain);
  long trusted = 0;
  for (const auto& s : seen) trusted += s.trusted;
  EXPECT_EQ(summary["trusted_steps"].get<long>(), trusted);
}

TEST_F(StepsCsv, ADamagedFileIsAnErrorNamingItsLine) {
  run_arm(path("run"));
  const std::string text = alm::io::read_file(path("run/steps.csv"));
  std::vector<std::string> lines;
  for (std::size_t a = 0, b; (b = text.find('\n', a)) != std::string::npos; a = b + 1) lines.push_back(text.substr(a, b - a));
  auto damaged = [&](std::size_t line, const std::string& row) {  // line: 1-based, the header is 1
    std::string out;
    for (std::size_t i = 0; i < lines.size(); ++i) out += (i + 1 == line ? row : lines[i]) + "\n";
    const std::string f = path("bad.csv");
    alm::io::write_atomically(f, out);
    return error_of([&] {
      StepsReader in(f);
      StepRecord r;
      while (in.next(r)) {
      }
    });
  };
  EXPECT_NE(damaged(7, lines[6].substr(0, lines[6].size() / 2)).find("bad.csv:7: "), std::string::npos);
  std::string row = lines[9];
  row.replace(row.find(','), 1, ",x");  // the trial column: "x2"
  std::string m = damaged(10, row);
  EXPECT_NE(m.find("bad.csv:10: column trial: "), std::string::npos) << m;
  EXPECT_NE(m.find("is not an integer"), std::string::npos) << m;
  row = lines[12];
  for (const char* mode : {",initial,", ",controlled,", ",exploring,"})
    if (const auto p = row.find(mode); p != std::string::npos) row.replace(p, std::string(mode).size(), ",flying,");
  m = damaged(13, row);
  EXPECT_NE(m.find("bad.csv:13: column mode: 'flying' is not a mode"), std::string::npos) << m;
  m = damaged(1, "step,trial,time,q0");
  EXPECT_NE(m.find("bad.csv:1: not the columns of a steps.csv this ALM writes for 1 joint(s): it lacks qd0, qdd_desired0"), std::string::npos) << m;
  m = damaged(1, "a,b,c");
  EXPECT_NE(m.find("bad.csv:1: not the header of a steps.csv (no q0 column"), std::string::npos) << m;
  // a number that parses only in part is not a number
  row = lines[20];
  const auto q0 = row.find(',', row.find(',', row.find(',') + 1) + 1);  // after step, trial, time
  row.insert(q0 + 2, "e");
  m = damaged(21, row);
  EXPECT_NE(m.find("bad.csv:21: column q0: "), std::string::npos) << m;
}

}  // namespace
