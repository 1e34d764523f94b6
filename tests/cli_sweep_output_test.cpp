// What a sweep keeps of its runs (keep_steps) and that its tables do not depend on it.
#include <alm/io/atomic_file.hpp>
#include <alm/io/gzip.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "cli_fixture.hpp"

namespace {

std::string read(const std::string& path) { return alm::io::read_file(path); }

// keep_steps = "needed" (the default): a finished run's steps.csv, but for each group's first seed,
// is replaced by visited.csv.gz (the states nmse_pooled reads) and trusted.csv.gz (the calibration's
// trusted steps, where the strategy consults the bound), and the tables are the same as
// with every steps.csv kept, byte for byte, now and when tabulated again.
TEST_F(Cli, ASweepKeepsTheStepsOnlyWhereAFigureOrTableReadsThemAndTabulatesTheSame) {
  const std::string configs = std::string(ALM_SOURCE_DIR) + "/configs/";
  auto sweep_file = [&](const std::string& name, const std::string& keep) {
    write(name, "seeds = 2\n" + keep + "[[group]]\nname = \"active\"\nconfig = \"" + configs + "arm2.toml\"\n[[group]]\nname = \"random\"\nconfig = \"" +
                    configs + "arm2-random.toml\"\nset = [\"arm.flail_budget=3000\"]\n[[group]]\nname = \"always\"\nconfig = \"" + configs +
                    "arm2.toml\"\nset = [\"strategy=pid_always\", \"max_trials=2\"]\n");
    return file(name);
  };
  auto r = run("sweep " + sweep_file("needed.toml", "") + " --jobs 2 --out " + file("needed"));
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("sweep " + sweep_file("all.toml", "keep_steps = \"all\"\n") + " --jobs 2 --out " + file("all"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(untimed_table(file("needed/table.csv")), untimed_table(file("all/table.csv")));
  EXPECT_EQ(untimed_table(file("needed/table.md")), untimed_table(file("all/table.md")));
  EXPECT_NE(untimed_table(file("needed/table.csv")).find("nmse_pooled"), std::string::npos);
  // first seeds keep their steps; the others what the tables and figures read of them
  for (const char* kept : {"active/seed1", "random/seed1", "always/seed1"}) {
    EXPECT_TRUE(fs::exists(file(std::string("needed/") + kept + "/steps.csv"))) << kept;
    EXPECT_TRUE(fs::exists(file(std::string("all/") + kept + "/steps.csv"))) << kept;
  }
  for (const char* compacted : {"active/seed2", "random/seed2", "always/seed2"}) {
    const std::string c = std::string("needed/") + compacted;
    EXPECT_FALSE(fs::exists(file(c + "/steps.csv"))) << compacted;
    EXPECT_TRUE(fs::exists(file(c + "/visited.csv.gz"))) << compacted;
    EXPECT_FALSE(fs::exists(file(c + "/learning.csv.gz"))) << compacted;  // the particle's learning curves only
    EXPECT_TRUE(fs::exists(file(std::string("all/") + compacted + "/steps.csv"))) << compacted;
    const auto kept = fs::file_size(file(c + "/visited.csv.gz")) + (fs::exists(file(c + "/trusted.csv.gz")) ? fs::file_size(file(c + "/trusted.csv.gz")) : 0);
    EXPECT_LT(kept * 6, fs::file_size(file(std::string("all/") + compacted + "/steps.csv"))) << compacted;
  }
  // the trusted steps of the one that consults the bound, every one with its numbers (the
  // calibration figures' and tables'); none for the random baseline, which never asks
  EXPECT_FALSE(fs::exists(file("needed/random/seed2/trusted.csv.gz")));
  {
    std::istringstream steps(read(file("all/active/seed2/steps.csv"))), digest(alm::io::read_text(file("needed/active/seed2/trusted.csv.gz")));
    std::string line;
    std::getline(steps, line);
    std::vector<std::string> cols;
    for (std::istringstream h(line); std::getline(h, line, ',');) cols.push_back(line);
    auto at = [&](const std::string& name) { return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin()); };
    const std::size_t trusted = at("trusted");
    ASSERT_LT(trusted, cols.size());
    std::getline(digest, line);
    EXPECT_EQ(line, "tau_true0,tau_true1,tau_predicted0,tau_predicted1,conf0,conf1");
    long rows = 0;
    for (std::string row; std::getline(steps, row);) {
      std::vector<std::string> v;
      for (std::istringstream r(row); std::getline(r, line, ',');) v.push_back(line);
      if (v.size() <= trusted || v[trusted] != "1") continue;
      ++rows;
      std::string d;
      ASSERT_TRUE(static_cast<bool>(std::getline(digest, d))) << "trusted.csv.gz ends before trusted step " << rows;
      std::vector<double> got;
      for (std::istringstream r(d); std::getline(r, line, ',');) got.push_back(std::stod(line));
      ASSERT_EQ(got.size(), 6u) << d;
      const char* names[] = {"tau_true0", "tau_true1", "tau_predicted0", "tau_predicted1", "conf0", "conf1"};
      for (std::size_t k = 0; k < 6; ++k) ASSERT_EQ(got[k], std::stod(v[at(names[k])])) << names[k] << " of trusted step " << rows;
    }
    EXPECT_GT(rows, 100);
    std::string extra;
    EXPECT_FALSE(static_cast<bool>(std::getline(digest, extra))) << "more rows than trusted steps: " << extra;
  }
  const std::string untimed_before = untimed_table(file("needed/table.csv"));
  // a compacted run's manifest lists visited.csv.gz, not the steps it no longer has
  const auto manifest = nlohmann::json::parse(read(file("needed/random/seed2/manifest.json")));
  EXPECT_TRUE(manifest["files"].contains("visited.csv.gz"));
  EXPECT_FALSE(manifest["files"].contains("steps.csv"));

  r = run("sweep " + file("needed.toml") + " --out " + file("needed") + " --tabulate");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("sweep: 6 finished runs verified against their manifests"), std::string::npos) << r.err;
  EXPECT_EQ(untimed_table(file("needed/table.csv")), untimed_before);  // scored again from visited.csv.gz
  const std::string visited = alm::io::read_text(file("needed/random/seed2/visited.csv.gz"));
  // a damaged visited.csv.gz is named, with its line
  alm::io::write_atomically(file("needed/random/seed2/visited.csv.gz"), alm::io::gzip("q0,q1,qd0,qd1,qdd_observed0,qdd_observed1\n1,2,3,x,5,6\n"));
  r = run("sweep " + file("needed.toml") + " --out " + file("needed") + " --tabulate");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("random/seed2: visited.csv.gz: "), std::string::npos) << r.err;  // its manifest no longer matches
  fs::remove(file("needed/random/seed2/manifest.json"));  // without one (a run made before manifests), the reader names the line
  r = run("sweep " + file("needed.toml") + " --out " + file("needed") + " --tabulate");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("random/seed2/visited.csv.gz:2: column 4 is not a finite number"), std::string::npos) << r.err;
  // one from before the digests were compressed (visited.csv, its text) is read to the same table
  fs::remove(file("needed/random/seed2/visited.csv.gz"));
  alm::io::write_atomically(file("needed/random/seed2/visited.csv"), visited);
  r = run("sweep " + file("needed.toml") + " --out " + file("needed") + " --tabulate");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(untimed_table(file("needed/table.csv")), untimed_before);
  r = run("sweep " + file("needed.toml") + " --out " + file("needed") + " --force");  // a compacted run is still a run directory
  ASSERT_EQ(r.code, 0) << r.err;
  write("bad.toml", "keep_steps = \"some\"\nseeds = 1\n[[group]]\nname = \"a\"\nconfig = \"" + configs + "arm2.toml\"\n");
  r = run("sweep " + file("bad.toml") + " --out " + file("bad"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("key 'keep_steps' is \"needed\" or \"all\""), std::string::npos) << r.err;
}

}  // namespace
